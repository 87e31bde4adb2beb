#pragma once
// The data line of one SSE `replan` event, the same for a run planned in
// this process (RunManager) and for plans received on a DDS domain
// (`dtmpc serve --dds`): the run-log record (`step_to_json`, or its wire
// counterpart) with two keys in front of it,
//   emitted_unix_ms  wall clock when the event was framed [ms since the Unix
//                    epoch, 3 decimals]: the page subtracts it from its own
//                    arrival time to measure replan-to-browser latency
//                    (target p95 <= 5 ms), which whole milliseconds would
//                    quantise by up to 1 ms;
//   run_id           the dashboard's run the record belongs to.

#include <string>

#include <nlohmann/json.hpp>

namespace dtmpc::server {

/// Compact one-line JSON object; `record` must be a JSON object.
std::string replan_event_data(int run_id, const nlohmann::json& record);

}  // namespace dtmpc::server
