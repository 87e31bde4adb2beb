#include "dtmpc/sim/scenario_edit.h"

#include <algorithm>
#include <set>

#include "dtmpc/scenario/scenario_loader.h"

namespace dtmpc {
namespace {

using nlohmann::json;

/// "key before -> after" of every leaf that differs between two flattened configuration
/// documents (config_to_json(...).flatten()) under one of `prefixes`, dotted
/// ("/horizon/num_steps" -> "horizon.num_steps").
std::string changed_keys(const json& a, const json& b, const std::vector<std::string>& prefixes) {
  std::set<std::string> keys;
  for (const auto& [k, v] : a.items()) keys.insert(k);
  for (const auto& [k, v] : b.items()) keys.insert(k);
  std::string out;
  for (const std::string& k : keys) {
    if (k.find("$comment") != std::string::npos) continue;
    const bool relevant = std::any_of(prefixes.begin(), prefixes.end(), [&](const std::string& p) {
      return k == p || k.rfind(p + "/", 0) == 0;
    });
    if (!relevant) continue;
    const json va = a.contains(k) ? a[k] : json(), vb = b.contains(k) ? b[k] : json();
    if (va == vb) continue;
    std::string dotted = k.substr(1);
    std::replace(dotted.begin(), dotted.end(), '/', '.');
    out += (out.empty() ? "" : ", ") + dotted + " " + va.dump() + " -> " + vb.dump();
  }
  return out;
}

bool is_pointer_prefix(const std::string& prefix, const std::string& pointer) {
  return pointer == prefix || pointer.rfind(prefix + "/", 0) == 0;
}

[[noreturn]] void patch_error(const std::string& label, const json& patch, const ScenarioError& e) {
  throw ScenarioError(label, e.path.empty() ? "/patch" : patch_pointer_of(patch, e.path),
                      (e.path.empty() ? "" : e.path + ": ") + e.reason);
}

/// Checks the form of every operation (RFC 6902 section 4) before any is applied.
void check_patch_form(const json& patch, const std::string& label) {
  if (!patch.is_array()) throw ScenarioError(label, "/patch", "expected an array of operations");
  static const std::set<std::string> kOps = {"add", "remove", "replace", "move", "copy", "test"};
  for (size_t i = 0; i < patch.size(); ++i) {
    const std::string at = "/patch/" + std::to_string(i);
    const json& op = patch[i];
    if (!op.is_object()) throw ScenarioError(label, at, "expected an operation object");
    if (!op.contains("op") || !op["op"].is_string()) {
      throw ScenarioError(label, at + "/op", "missing or not a string");
    }
    const std::string name = op["op"].get<std::string>();
    if (!kOps.count(name)) {
      throw ScenarioError(
          label, at + "/op",
          "unknown operation '" + name + "' (add, remove, replace, move, copy, test)");
    }
    const bool needs_value = name == "add" || name == "replace" || name == "test";
    const bool needs_from = name == "move" || name == "copy";
    for (const auto& [key, value] : op.items()) {
      const bool known = key == "op" || key == "path" || (key == "value" && needs_value) ||
                         (key == "from" && needs_from);
      if (!known) throw ScenarioError(label, at + "/" + key, "not a member of a '" + name + "'");
    }
    for (const char* key : {"path", "from"}) {
      if (key == std::string("from") && !needs_from) continue;
      if (!op.contains(key) || !op[key].is_string()) {
        throw ScenarioError(label, at + "/" + key, "missing or not a string (a JSON pointer)");
      }
      const std::string p = op[key].get<std::string>();
      if (!p.empty() && p[0] != '/') {
        throw ScenarioError(label, at + "/" + key,
                            "'" + p + "' is not a JSON pointer (it must start with '/')");
      }
    }
    if (needs_value && !op.contains("value")) {
      throw ScenarioError(label, at + "/value", "missing (a '" + name + "' needs a value)");
    }
    if (op["path"].get<std::string>().empty() && name != "test") {
      throw ScenarioError(label, at + "/path", "the whole document cannot be replaced by an edit");
    }
  }
}

/// Applies the operations one by one, so a failure names its operation.
json apply_patch(const json& document, const json& patch, const std::string& label) {
  json doc = document;
  for (size_t i = 0; i < patch.size(); ++i) {
    try {
      doc = doc.patch(json::array({patch[i]}));
    } catch (const json::exception& e) {
      const std::string at = "/patch/" + std::to_string(i);
      const std::string path = patch[i]["path"].get<std::string>();
      const std::string name = patch[i]["op"].get<std::string>();
      std::string why = e.what();
      // nlohmann's "[json.exception.out_of_range.403] key 'x' not found": keep the reason only
      if (const size_t close = why.find("] "); close != std::string::npos) {
        why = why.substr(close + 2);
      }
      if (name == "test") throw ScenarioError(label, at + "/value", path + ": test failed: " + why);
      // a move or copy fails at its "from" or its "path": the operation is named
      const bool moves = name == "move" || name == "copy";
      throw ScenarioError(label, moves ? at : at + "/path", path + ": cannot " + name + ": " + why);
    }
  }
  return doc;
}

}  // namespace

std::string patch_pointer_of(const nlohmann::json& patch, const std::string& pointer) {
  int found = -1;
  for (size_t i = 0; patch.is_array() && i < patch.size(); ++i) {
    if (!patch[i].is_object() || !patch[i].contains("path") || !patch[i]["path"].is_string()) {
      continue;
    }
    const std::string path = patch[i]["path"].get<std::string>();
    if (is_pointer_prefix(path, pointer) || is_pointer_prefix(pointer, path)) {
      found = static_cast<int>(i);
    }
  }
  if (found < 0) return "/patch";
  const std::string op = "/patch/" + std::to_string(found);
  return patch[found].contains("value") ? op + "/value" : op;
}

ReplanContinuity replan_continuity(const RunConfig& before, const RunConfig& after) {
  const json a = config_to_json(before).flatten(), b = config_to_json(after).flatten();
  ReplanContinuity c;
  const std::string shape = changed_keys(
      a, b,
      {"/horizon", "/integrator", "/vehicle", "/loop/planner_model", "/loop/dynamic_substeps"});
  const std::string backend = changed_keys(a, b, {"/loop/solver"});
  const std::string pinned =
      changed_keys(a, b, {"/horizon/sample_time_s", "/horizon/pinned_steps"});
  if (!shape.empty()) {
    c.warm_start_kept = c.multipliers_kept = false;
    c.warm_start_reason = shape +
                          ": the previous plan has another layout or dynamics; the next solve "
                          "starts cold, with the first solve's budget";
  } else if (!backend.empty()) {
    c.multipliers_kept = false;
    c.warm_start_reason = "kept (" + backend +
                          ": the previous plan is the initial guess; the multipliers, the "
                          "previous backend's, are dropped)";
  } else {
    c.warm_start_reason =
        "kept: the horizon, the model and the backend are unchanged (the previous plan, shifted "
        "by k, starts the next solve)";
  }
  if (!pinned.empty()) {
    c.pinned_inputs_kept = false;
    c.pinned_inputs_reason = pinned +
                             ": the committed inputs are replaced by k steady inputs holding the "
                             "current speed along the route";
  } else {
    c.pinned_inputs_reason = "kept: t_s and k are unchanged";
  }
  return c;
}

void check_mid_run_edit(const Scenario& before, const Scenario& after, const std::string& label) {
  const std::string why =
      "cannot change from the current instant (the map and the ego's start, which its current "
      "state is measured against): restart from t = 0";
  if (before.routes.size() != after.routes.size()) throw ScenarioError(label, "/routes", why);
  for (size_t i = 0; i < before.routes.size(); ++i) {
    if (!(before.routes[i] == after.routes[i])) {
      throw ScenarioError(label, "/routes/" + std::to_string(i), why);
    }
  }
  if (!(before.ego == after.ego)) {
    const EgoSpec &e = before.ego, &f = after.ego;
    const char* member = e.route != f.route           ? "/ego/route"
                         : e.s_m != f.s_m             ? "/ego/s_m"
                         : e.d_m != f.d_m             ? "/ego/d_m"
                         : e.speed_mps != f.speed_mps ? "/ego/speed_mps"
                                                      : "/ego/heading_rad";
    throw ScenarioError(label, member, why);
  }
  if (before.intersections.size() != after.intersections.size()) {
    throw ScenarioError(label, "/intersections", why);
  }
  for (size_t i = 0; i < before.intersections.size(); ++i) {
    if (!(before.intersections[i] == after.intersections[i])) {
      throw ScenarioError(label, "/intersections/" + std::to_string(i), why);
    }
  }
  if (!(before.commonroad == after.commonroad)) throw ScenarioError(label, "/commonroad", why);
}

PreparedEdit prepare_edit(const Scenario& current, const nlohmann::json& document,
                          const nlohmann::json& patch, const std::string& label) {
  check_patch_form(patch, label);
  PreparedEdit edit;
  edit.patch = patch;
  const json patched = apply_patch(document, patch, label);
  auto scenario = std::make_shared<Scenario>();
  try {
    *scenario = scenario_from_json(patched, builtin_defaults(), label, kBuiltInDefaults);
    check_mid_run_edit(current, *scenario, label);
  } catch (const ScenarioError& e) {
    patch_error(label, patch, e);
  }
  scenario->source = current.source;
  if (current.commonroad) scenario->commonroad = current.commonroad;
  edit.document = scenario_to_json(*scenario);
  edit.continuity = replan_continuity(current.config, scenario->config);
  edit.scenario = std::move(scenario);
  return edit;
}

PreparedEdit prepare_edit_to(const Scenario& current, const nlohmann::json& document,
                             const Scenario& edited, const std::string& label) {
  check_mid_run_edit(current, edited, label);
  return prepare_edit(current, document, json::diff(document, scenario_to_json(edited)), label);
}

}  // namespace dtmpc
