#include "dtmpc/commonroad/solution.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "dtmpc/commonroad/document.h"
#include "dtmpc/commonroad/vehicle_parameters.h"

#include <tinyxml2.h>

namespace dtmpc::commonroad {
namespace {

// The ST state of one dtmpc ego state with the steering executed into it.
SolutionState st_state(const std::vector<double>& x, double delta, const VehicleParams& v) {
  SolutionState s;
  s.x_m = x[0];
  s.y_m = x[1];
  s.orientation_rad = x[2];
  s.steering_angle_rad = delta;
  if (x.size() >= 6) {  // dynamic bicycle: [.., v_x, v_y, r]
    s.velocity_mps = std::hypot(x[3], x[4]);
    s.slip_angle_rad = std::atan2(x[4], x[3]);
    s.yaw_rate_radps = x[5];
  } else {  // kinematic bicycle (and the point mass, beta = 0 there too at delta = 0)
    s.velocity_mps = x[3];
    s.slip_angle_rad = std::atan(v.lr_m / v.wheelbase_m() * std::tan(delta));
    s.yaw_rate_radps = x[3] * std::sin(s.slip_angle_rad) / v.lr_m;
  }
  return s;
}

std::string text_of(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

Solution make_solution(const Scenario& scenario, const RunResult& run,
                       const std::string& cost_function, const std::string& vehicle_model) {
  if (vehicle_model != "KS" && vehicle_model != "ST") {
    throw std::invalid_argument("unknown CommonRoad vehicle model '" + vehicle_model +
                                "' (KS or ST)");
  }
  if (!scenario.commonroad) {
    throw std::invalid_argument("scenario '" + scenario.name +
                                "' was not imported from CommonRoad: no solution can be written");
  }
  if (std::find(kCostFunctions.begin(), kCostFunctions.end(), cost_function) ==
      kCostFunctions.end()) {
    throw std::invalid_argument("unknown CommonRoad cost function '" + cost_function + "'");
  }
  const CommonRoadOrigin& o = *scenario.commonroad;
  const double dt = run.config.ocp.sample_time_s;
  if (std::abs(dt - o.time_step_s) > 1e-9) {
    throw std::invalid_argument("the run's sample time " + text_of(dt) +
                                " s differs from the CommonRoad time step " +
                                text_of(o.time_step_s) + " s");
  }
  Solution s;
  s.vehicle_model = vehicle_model;
  s.vehicle_type = kEgoVehicle.type;
  s.cost_function = cost_function;
  s.scenario_id = o.benchmark_id;
  s.version = o.version;
  s.planning_problem_id = o.planning_problem_id;
  s.benchmark_id = s.vehicle_model + std::to_string(s.vehicle_type) + ":" + cost_function + ":" +
                   o.benchmark_id + ":" + o.version;
  for (const PlannerStep& p : run.steps) s.computation_time_s += p.summary.wall_time_s;
  const VehicleParams& v = run.config.ocp.vehicle;
  const bool ks = vehicle_model == "KS";
  // KS: the steering of the step starting at a state; ST: of the step ending there.
  auto steering = [&](std::size_t k) {  // k: state index (0 = the initial state)
    if (ks) {
      if (k < run.ticks.size()) return run.ticks[k].delta_rad;
      return run.ticks.empty() ? 0.0 : run.ticks.back().delta_rad;
    }
    return k == 0 ? 0.0 : run.ticks[k - 1].delta_rad;
  };
  auto add = [&](const std::vector<double>& x, std::size_t k, double t_s) {
    SolutionState st = st_state(x, steering(k), v);
    if (ks) st.velocity_mps = x.size() >= 6 ? x[3] : x[3] * std::cos(st.slip_angle_rad);
    st.time_step = o.initial_time_step + static_cast<int>(std::lround(t_s / o.time_step_s));
    s.states.push_back(st);
  };
  if (!run.initial_ego.empty()) add(run.initial_ego, 0, 0.0);
  for (std::size_t i = 0; i < run.ticks.size(); ++i) {
    add(run.ticks[i].ego, i + (run.initial_ego.empty() ? 0 : 1), run.ticks[i].time_s);
  }
  return s;
}

std::string solution_xml(const Solution& solution) {
  tinyxml2::XMLDocument doc;
  doc.InsertEndChild(doc.NewDeclaration());
  tinyxml2::XMLElement* root = doc.NewElement("CommonRoadSolution");
  doc.InsertEndChild(root);
  root->SetAttribute("benchmark_id", solution.benchmark_id.c_str());
  // The schema types computation_time as a float; CommonRoad requires it > 0.
  root->SetAttribute("computation_time",
                     text_of(std::max(solution.computation_time_s, 1e-6)).c_str());
  const bool ks = solution.vehicle_model == "KS";
  tinyxml2::XMLElement* traj = root->InsertNewChildElement(ks ? "ksTrajectory" : "stTrajectory");
  traj->SetAttribute("planningProblem", solution.planning_problem_id.c_str());
  for (const SolutionState& s : solution.states) {
    tinyxml2::XMLElement* e = traj->InsertNewChildElement(ks ? "ksState" : "stState");
    auto add = [&](const char* name, double value) {
      e->InsertNewChildElement(name)->SetText(text_of(value).c_str());
    };
    add("x", s.x_m);
    add("y", s.y_m);
    add("orientation", s.orientation_rad);
    if (!ks) add("yawRate", s.yaw_rate_radps);
    add("velocity", s.velocity_mps);
    add("steeringAngle", s.steering_angle_rad);
    if (!ks) add("slipAngle", s.slip_angle_rad);
    e->InsertNewChildElement("time")->SetText(s.time_step);
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

Solution read_solution_text(const std::string& text, const std::string& file) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw ImportError(file, doc.ErrorLineNum(),
                      std::string("not well-formed XML: ") + doc.ErrorStr());
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "CommonRoadSolution") {
    throw ImportError(file, root ? root->GetLineNum() : 0, "expected <CommonRoadSolution>");
  }
  Solution s;
  const char* id = root->Attribute("benchmark_id");
  if (!id) throw ImportError(file, root->GetLineNum(), "no benchmark_id");
  s.benchmark_id = id;
  // "<model><type>:<cost>:<scenario>:<version>"
  std::vector<std::string> parts;
  for (std::size_t b = 0, e; b <= s.benchmark_id.size(); b = e + 1) {
    e = std::min(s.benchmark_id.find(':', b), s.benchmark_id.size());
    parts.push_back(s.benchmark_id.substr(b, e - b));
  }
  if (parts.size() != 4 || parts[0].size() != 3) {
    throw ImportError(file, root->GetLineNum(), "malformed benchmark_id " + s.benchmark_id);
  }
  s.vehicle_model = parts[0].substr(0, 2);
  s.vehicle_type = parts[0][2] - '0';
  s.cost_function = parts[1];
  s.scenario_id = parts[2];
  s.version = parts[3];
  s.computation_time_s = root->DoubleAttribute("computation_time", 0.0);
  const bool ks = root->FirstChildElement("ksTrajectory") != nullptr;
  const char* traj_name = ks ? "ksTrajectory" : "stTrajectory";
  const char* state_name = ks ? "ksState" : "stState";
  const tinyxml2::XMLElement* traj = root->FirstChildElement(traj_name);
  if (!traj) throw ImportError(file, root->GetLineNum(), "no <ksTrajectory> or <stTrajectory>");
  const char* pp = traj->Attribute("planningProblem");
  if (!pp) throw ImportError(file, traj->GetLineNum(), "no planningProblem attribute");
  s.planning_problem_id = pp;
  for (const tinyxml2::XMLElement* e = traj->FirstChildElement(state_name); e;
       e = e->NextSiblingElement(state_name)) {
    auto num = [&](const char* name) {
      const tinyxml2::XMLElement* c = e->FirstChildElement(name);
      double v = 0.0;
      if (!c || c->QueryDoubleText(&v) != tinyxml2::XML_SUCCESS) {
        throw ImportError(file, e->GetLineNum(),
                          std::string("<") + state_name + "> needs a numeric <" + name + ">");
      }
      return v;
    };
    SolutionState st;
    st.x_m = num("x");
    st.y_m = num("y");
    st.orientation_rad = num("orientation");
    if (!ks) st.yaw_rate_radps = num("yawRate");
    st.velocity_mps = num("velocity");
    st.steering_angle_rad = num("steeringAngle");
    if (!ks) st.slip_angle_rad = num("slipAngle");
    const tinyxml2::XMLElement* t = e->FirstChildElement("time");
    if (!t || t->QueryIntText(&st.time_step) != tinyxml2::XML_SUCCESS) {
      throw ImportError(file, e->GetLineNum(),
                        std::string("<") + state_name + "> needs an integer <time>");
    }
    s.states.push_back(st);
  }
  return s;
}

}  // namespace dtmpc::commonroad
