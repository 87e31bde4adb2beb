// GET /api/events: the SSE stream (docs/dashboard.md, "Event schema").
//
// Each stream holds one connection thread for its life (cpp-httplib 0.11
// has no asynchronous writes), which is why the broadcaster caps the number
// of streams and the pool is sized for the cap. The content provider waits
// for events up to one heartbeat interval and writes a comment line when
// there were none: a closed tab makes a write fail within two heartbeats
// (the first write after the peer closed draws a reset, the next fails), and
// the stream ends, freeing its thread and its slot. Every write is checked.

#include <chrono>

#include "api.h"

namespace dtmpc::server::internal {
namespace {

/// Parses a Last-Event-ID value; false when it is not a decimal id.
bool parse_event_id(const std::string& text, std::uint64_t* id) {
  if (text.empty() || text.size() > 19) return false;
  std::uint64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return false;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  *id = v;
  return true;
}

struct StreamState {
  std::shared_ptr<SseClient> client;
  std::shared_ptr<SseBroadcaster> events;
  std::chrono::milliseconds heartbeat{1000};
  std::string greeting;  ///< written first, then cleared
};

bool write_all(httplib::DataSink& sink, const std::string& text) {
  return sink.write(text.data(), text.size());
}

}  // namespace

void register_event_stream(httplib::Server& http, ApiContext& ctx) {
  http.Get(
      "/api/events", guarded([&ctx](const httplib::Request& req, httplib::Response& res) {
        std::uint64_t after = 0;
        std::string resume = req.get_header_value("Last-Event-ID");
        if (resume.empty() && req.has_param("last_event_id"))
          resume = req.get_param_value("last_event_id");
        if (!resume.empty() && !parse_event_id(resume, &after)) {
          throw ApiError{400, "Last-Event-ID must be a decimal event id, got '" + resume + "'"};
        }
        auto state = std::make_shared<StreamState>();
        state->client = ctx.events->subscribe(after);
        if (!state->client) {
          res.set_header("Retry-After", "2");
          throw ApiError{503, "too many event streams (at most " +
                                  std::to_string(ctx.options->max_sse_clients) +
                                  "); close another tab or retry later"};
        }
        state->events = ctx.events;
        state->heartbeat = ctx.options->heartbeat;
        const nlohmann::json hello = {{"server_started_unix_ms", ctx.started_unix_ms},
                                      {"last_event_id", ctx.events->last_id()},
                                      {"replay_from", state->client->first_id()},
                                      {"heartbeat_ms", ctx.options->heartbeat.count()}};
        // No id: line, so the page's Last-Event-ID is not changed by it.
        state->greeting = "retry: 1000\nevent: hello\ndata: " + hello.dump() + "\n\n";
        res.status = 200;
        res.set_header("Cache-Control", "no-store");
        res.set_header("X-Accel-Buffering", "no");
        res.set_chunked_content_provider(
            "text/event-stream",
            [state](size_t, httplib::DataSink& sink) {
              auto fail = [&] {
                state->events->note_disconnect();
                state->client->close("client gone");
                return false;
              };
              if (!state->greeting.empty()) {
                const bool ok = write_all(sink, state->greeting);
                state->greeting.clear();
                return ok ? true : fail();
              }
              const std::vector<SseDelivery> batch = state->client->wait(state->heartbeat);
              if (state->client->closed()) return false;  // shutdown or lagging
              if (batch.empty()) return write_all(sink, ": heartbeat\n\n") ? true : fail();
              for (const SseDelivery& d : batch) {
                if (!write_all(sink, d.event->frame)) return fail();
                if (!d.replay) state->events->note_delivery(*d.event, SteadyClock::now());
              }
              return true;
            },
            [state](bool) { state->client->close("stream ended"); });
      }));
}

}  // namespace dtmpc::server::internal
