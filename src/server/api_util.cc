#include "dtmpc/io/strict_json.h"

#include "api.h"

namespace dtmpc::server::internal {

void send_json(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  // An error message may quote bytes of the request that are not UTF-8 (a JSON syntax error
  // shows the token it stopped at): they go out as U+FFFD rather than make dump() throw.
  res.set_content(body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace),
                  "application/json");
}

void send_error(httplib::Response& res, const ApiError& error) {
  nlohmann::json body = {{"error", error.message}};
  if (!error.errors.empty()) body["errors"] = error.errors;
  send_json(res, error.status, body);
}

ApiError scenario_error(const ScenarioError& e) {
  ApiError out{422, e.what(), nlohmann::json::array()};
  out.errors.push_back({{"pointer", e.path}, {"message", e.reason}});
  return out;
}

ApiError field_error(const std::string& pointer, const std::string& message) {
  ApiError out{422, "request body: " + pointer + ": " + message, nlohmann::json::array()};
  out.errors.push_back({{"pointer", pointer}, {"message", message}});
  return out;
}

void check_body_keys(const nlohmann::json& body, const std::vector<std::string>& accepted) {
  try {
    dtmpc::internal::check_keys(body, "request body", "", accepted);
  } catch (const JsonError& e) {
    throw field_error(e.path, e.reason);
  }
}

nlohmann::json parse_body(const httplib::Request& req) {
  if (req.body.empty()) throw ApiError{400, "empty request body (expected JSON)"};
  try {
    return parse_json_text(req.body, "request body");
  } catch (const ScenarioError& e) {
    ApiError err{400, e.what(), nlohmann::json::array()};
    err.errors.push_back({{"pointer", e.path}, {"message", e.reason}});
    throw err;
  }
}

httplib::Server::Handler guarded(
    std::function<void(const httplib::Request&, httplib::Response&)> handler) {
  return [handler = std::move(handler)](const httplib::Request& req, httplib::Response& res) {
    try {
      handler(req, res);
    } catch (const ApiError& e) {
      send_error(res, e);
    } catch (const ScenarioError& e) {
      send_error(res, scenario_error(e));
    } catch (const CapacityError& e) {
      res.set_header("Retry-After", "5");
      send_error(res, {429, e.what()});
    } catch (const std::exception& e) {
      send_error(res, {500, std::string("internal error: ") + e.what()});
    }
  };
}

}  // namespace dtmpc::server::internal
