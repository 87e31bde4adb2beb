#include "dtmpc/server/replan_event.h"

#include <chrono>
#include <cstdio>

namespace dtmpc::server {

std::string replan_event_data(int run_id, const nlohmann::json& record) {
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(
                      std::chrono::system_clock::now().time_since_epoch())
                      .count();
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%lld.%03lld", static_cast<long long>(us / 1000),
                static_cast<long long>(us % 1000));
  const std::string body = record.dump();  // "{...}"
  std::string data = "{\"emitted_unix_ms\":";
  data += stamp;
  data += ",\"run_id\":" + std::to_string(run_id);
  if (body.size() > 2) data += ',';
  data.append(body, 1, std::string::npos);
  return data;
}

}  // namespace dtmpc::server
