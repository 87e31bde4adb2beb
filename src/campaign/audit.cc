#include "dtmpc/campaign/audit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "dtmpc/core/geometry.h"
#include "dtmpc/safety/chance_constraints.h"
#include "dtmpc/sim/world.h"

namespace dtmpc {

namespace {

using nlohmann::json;

constexpr const char* kKinds[] = {"visibility", "yield", "follow", "follow_phantom"};
constexpr double kMovingMps = 0.1;

struct ReplayedAgent {
  Eigen::Vector2d position;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
};

void add_check(EpisodeAudit* a, const std::string& kind, double excess_m) {
  for (auto& [name, count] : a->stop_checks) {
    if (name != kind) continue;
    ++count.checks;
    if (excess_m > 0.0) ++count.violations;
    count.worst_excess_m = std::max(count.worst_excess_m, excess_m);
    return;
  }
}

}  // namespace

int EpisodeAudit::total_checks() const {
  int n = 0;
  for (const auto& [kind, c] : stop_checks) n += c.checks;
  return n;
}

int EpisodeAudit::total_violations() const {
  int n = 0;
  for (const auto& [kind, c] : stop_checks) n += c.violations;
  return n;
}

EpisodeAudit audit_run(const Scenario& scenario, const RunResult& run) {
  const RunConfig& cfg = run.config;
  const OcpOptions& o = cfg.ocp;
  const double dt = o.sample_time_s;
  const int k = o.pinned_steps;
  const Route& route = *scenario.route(scenario.ego.route).route;
  EpisodeAudit a;
  for (const char* kind : kKinds) {
    a.stop_checks.push_back({kind, {0, 0, -std::numeric_limits<double>::infinity()}});
  }
  a.ticks = static_cast<int>(run.ticks.size());

  // Replay the world; snapshot the agents at every replan tick.
  std::map<int, int> replan_at_tick;  // tick -> step index
  for (int j = 0; j < static_cast<int>(run.steps.size()); ++j) {
    replan_at_tick[static_cast<int>(std::llround(run.steps[j].time_s / dt))] = j;
  }
  World world(scenario);
  std::map<int, std::vector<ReplayedAgent>> snapshots;  // step index -> agents
  auto snapshot = [&] {
    std::vector<ReplayedAgent> s;
    for (int i = 0; i < world.num_agents(); ++i) {
      s.push_back({world.agent_position(i), world.agent_heading(i), world.agent(i).speed_mps});
    }
    return s;
  };
  std::vector<bool> in_contact(world.num_agents(), false);
  for (int t = 0; t < a.ticks; ++t) {
    if (auto it = replan_at_tick.find(t); it != replan_at_tick.end()) {
      snapshots[it->second] = snapshot();
    }
    const Tick& tk = run.ticks[t];
    world.step(dt, tk.s_m);
    const Eigen::Vector2d ego_pos(tk.ego[0], tk.ego[1]);
    const OrientedBox ego_box{ego_pos, tk.ego[2], o.vehicle.length_m, o.vehicle.width_m};
    double min_gap = std::numeric_limits<double>::infinity();
    for (int i = 0; i < world.num_agents(); ++i) {
      const AgentSpec& spec = world.spec(i);
      const bool reported =
          spec.real || !spec.resolved_at_s || world.time_s() < *spec.resolved_at_s - 1e-9;
      const OrientedBox box = world.agent_box(i);
      if (spec.real) min_gap = std::min(min_gap, box_distance(ego_box, box));
      const bool overlap = reported && boxes_overlap(ego_box, box);
      if (overlap && !in_contact[i]) {
        const Eigen::Vector2d d = box.centre - ego_pos;
        const double ahead = std::cos(tk.ego[2]) * d.x() + std::sin(tk.ego[2]) * d.y();
        a.contacts.push_back(
            {spec.id, spec.real, tk.ego[3] > kMovingMps && ahead > 0.0, tk.time_s, tk.ego[3]});
      }
      in_contact[i] = overlap;
    }
    if (std::isfinite(min_gap) || std::isfinite(tk.min_gap_m)) {
      const double diff = std::abs(min_gap - tk.min_gap_m);
      a.replay_gap_mismatch_m = std::max(a.replay_gap_mismatch_m, std::isfinite(diff) ? diff : 1e9);
    }
    if (tk.fallback) ++a.fallback_ticks;
    if (t > 0) {
      const Tick& prev = run.ticks[t - 1];
      a.distance_m += std::hypot(tk.ego[0] - prev.ego[0], tk.ego[1] - prev.ego[1]);
    }
  }

  // Comfort.
  double decel2 = 0.0, jerk2 = 0.0;
  for (int t = 0; t < a.ticks; ++t) {
    const double decel = std::max(0.0, -run.ticks[t].accel_mps2);
    a.max_decel_mps2 = std::max(a.max_decel_mps2, decel);
    decel2 += decel * decel;
    if (t > 0) {
      const double j = (run.ticks[t].accel_mps2 - run.ticks[t - 1].accel_mps2) / dt;
      a.max_abs_jerk_mps3 = std::max(a.max_abs_jerk_mps3, std::abs(j));
      jerk2 += j * j;
    }
  }
  if (a.ticks > 0) a.rms_decel_mps2 = std::sqrt(decel2 / a.ticks);
  if (a.ticks > 1) a.rms_jerk_mps3 = std::sqrt(jerk2 / (a.ticks - 1));

  // Replans and the stop checks at the truth.
  for (int j = 0; j < static_cast<int>(run.steps.size()); ++j) {
    const PlannerStep& step = run.steps[j];
    ++a.replans;
    if (step.summary.ran()) a.solve_ms.push_back(step.summary.wall_time_s * 1e3);
    if (!step.solved) {
      ++a.solver_failures;
      continue;
    }
    if (step.evaluation.z_plan_margin_m < -1e-6) ++a.accepted_with_z_plan_slack;
    const int t0 = static_cast<int>(std::llround(step.time_s / dt));
    if (t0 + 2 * k > a.ticks || step.x0.empty()) continue;
    const Tick& at_2k = run.ticks[t0 + 2 * k - 1];
    const double stop = stop_position(at_2k.s_m + 0.5 * o.vehicle.length_m,
                                      std::max(0.0, at_2k.ego[3]), o.ego_stop);
    const double gap = o.standstill_gap_m;
    const OcpScene& scene = step.scene;
    if (scene.visible_until_s) {
      const double true_s = t0 == 0 ? scenario.ego.s_m : run.ticks[t0 - 1].s_m;
      const double limit = *scene.visible_until_s - step.x0.back() + true_s;
      add_check(&a, "visibility", stop + gap - limit);
    }
    if (scene.yield_stop_s) add_check(&a, "yield", stop + gap - *scene.yield_stop_s);
    for (const ObjectPrediction& ob : scene.objects) {
      if (ob.samples.empty() || !ob.samples.front().follow) continue;
      const ObjectPrediction::Sample& now = ob.samples.front();
      int agent = -1;
      for (int i = 0; i < static_cast<int>(scenario.agents.size()); ++i) {
        if (scenario.agents[i].id == ob.id) agent = i;
      }
      const auto snap = snapshots.find(j);
      if (agent >= 0 && scenario.agents[agent].real && snap != snapshots.end()) {
        const ReplayedAgent& s = snap->second[agent];
        const FrenetPoint fp = route.cartesian_to_frenet(s.position.x(), s.position.y(), now.s_m);
        const double rear = fp.s - 0.5 * scenario.agents[agent].length_m;
        const double v = std::max(0.0, s.speed_mps * std::cos(s.heading_rad - route.heading(fp.s)));
        add_check(&a, "follow", stop - stop_position(rear, v, ob.stop) + gap);
      } else {
        const double rear = now.s_m - 0.5 * ob.length_m;
        add_check(&a, "follow_phantom",
                  stop - stop_position(rear, std::max(0.0, now.speed_along_mps), ob.stop) + gap);
      }
    }
  }
  return a;
}

json audit_to_json(const EpisodeAudit& a) {
  json contacts = json::array();
  for (const ContactEvent& c : a.contacts) {
    contacts.push_back({{"agent", c.agent},
                        {"real", c.real},
                        {"ego_at_fault", c.ego_at_fault},
                        {"time_s", c.time_s},
                        {"ego_speed_mps", c.ego_speed_mps}});
  }
  json checks = json::object();
  for (const auto& [kind, c] : a.stop_checks) {
    checks[kind] = {{"checks", c.checks},
                    {"violations", c.violations},
                    {"worst_excess_m", c.checks > 0 ? json(c.worst_excess_m) : json(nullptr)}};
  }
  return {{"ticks", a.ticks},
          {"replans", a.replans},
          {"solver_failures", a.solver_failures},
          {"fallback_ticks", a.fallback_ticks},
          {"accepted_with_z_plan_slack", a.accepted_with_z_plan_slack},
          {"contacts", contacts},
          {"stop_checks", checks},
          {"max_decel_mps2", a.max_decel_mps2},
          {"rms_decel_mps2", a.rms_decel_mps2},
          {"max_abs_jerk_mps3", a.max_abs_jerk_mps3},
          {"rms_jerk_mps3", a.rms_jerk_mps3},
          {"distance_m", a.distance_m},
          {"replay_gap_mismatch_m", a.replay_gap_mismatch_m},
          {"solve_ms", a.solve_ms}};
}

EpisodeAudit audit_from_json(const json& j, const std::string& label) {
  try {
    EpisodeAudit a;
    a.ticks = j.at("ticks").get<int>();
    a.replans = j.at("replans").get<int>();
    a.solver_failures = j.at("solver_failures").get<int>();
    a.fallback_ticks = j.at("fallback_ticks").get<int>();
    a.accepted_with_z_plan_slack = j.at("accepted_with_z_plan_slack").get<int>();
    for (const json& c : j.at("contacts")) {
      a.contacts.push_back({c.at("agent").get<std::string>(), c.at("real").get<bool>(),
                            c.at("ego_at_fault").get<bool>(), c.at("time_s").get<double>(),
                            c.at("ego_speed_mps").get<double>()});
    }
    for (const char* kind : kKinds) {
      const json& c = j.at("stop_checks").at(kind);
      const json& w = c.at("worst_excess_m");
      a.stop_checks.push_back(
          {kind,
           {c.at("checks").get<int>(), c.at("violations").get<int>(),
            w.is_null() ? -std::numeric_limits<double>::infinity() : w.get<double>()}});
    }
    a.max_decel_mps2 = j.at("max_decel_mps2").get<double>();
    a.rms_decel_mps2 = j.at("rms_decel_mps2").get<double>();
    a.max_abs_jerk_mps3 = j.at("max_abs_jerk_mps3").get<double>();
    a.rms_jerk_mps3 = j.at("rms_jerk_mps3").get<double>();
    a.distance_m = j.at("distance_m").get<double>();
    a.replay_gap_mismatch_m = j.at("replay_gap_mismatch_m").get<double>();
    a.solve_ms = j.at("solve_ms").get<std::vector<double>>();
    return a;
  } catch (const json::exception& e) {
    throw std::runtime_error(label + ": malformed episode audit: " + e.what());
  }
}

}  // namespace dtmpc
