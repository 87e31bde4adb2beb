#include "dtmpc/sim/faults.h"

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace dtmpc {

namespace {

struct Schedule {
  std::vector<FaultInjection> faults;
  bool fires(Fault f, int replan) const {
    for (const FaultInjection& i : faults) {
      if (i.fault == f && replan >= i.first && (replan - i.first) % std::max(1, i.every) == 0) {
        return true;
      }
    }
    return false;
  }
};

/// A car on the ego route at (x, y), moving with the ego route.
PerceivedObject injected_object(const Scenario& scenario, const std::string& id, double x,
                                double y) {
  const RouteSpec& route = scenario.route(scenario.ego.route);
  PerceivedObject o;
  o.id = id;
  o.route = route.id;
  o.group = id;
  o.x_m = x;
  o.y_m = y;
  o.s_on_route_m = route.route->cartesian_to_frenet(x, y).s;
  o.heading_rad = route.route->heading(o.s_on_route_m);
  o.existence_probability = 1.0;
  return o;
}

/// A backend that misbehaves on the scheduled solves and otherwise forwards.
class FaultySolver : public Solver {
 public:
  FaultySolver(std::unique_ptr<Solver> inner, std::shared_ptr<const Schedule> schedule)
      : inner_(std::move(inner)), schedule_(std::move(schedule)) {}

  std::string name() const override { return inner_->name(); }
  std::unique_ptr<OcpTranscription> transcribe(const OcpProblem& problem) const override {
    return inner_->transcribe(problem);
  }
  SolveSummary solve(Nlp& nlp, const SolverOptions& options, std::vector<double>* x) override {
    const int n = solves_++;
    if (schedule_->fires(Fault::kBackendThrows, n)) {
      throw std::runtime_error("injected fault: the backend threw");
    }
    SolverOptions o = options;
    if (schedule_->fires(Fault::kBudgetExhausted, n)) o.time_budget_s = 0.0;
    SolveSummary s = inner_->solve(nlp, o, x);
    const bool nan = schedule_->fires(Fault::kBackendGarbage, n);
    if (nan || schedule_->fires(Fault::kBackendWildPoint, n)) {
      x->assign(nlp.num_variables(), std::numeric_limits<double>::quiet_NaN());
      if (!nan) {
        for (int i = 0; i < nlp.num_variables(); ++i) (*x)[i] = 1e3 * ((i % 7) - 3);
      }
      double f = 0.0;
      nlp.eval_f(x->data(), &f);  // the transcription's plan is now this point
      s.status = SolveStatus::kSuccess;
      s.message = nan ? "injected fault: success at a point of NaNs"
                      : "injected fault: success at a wild point";
    }
    return s;
  }

 private:
  std::unique_ptr<Solver> inner_;
  std::shared_ptr<const Schedule> schedule_;
  int solves_ = 0;
};

}  // namespace

std::string_view to_string(Fault f) {
  switch (f) {
    case Fault::kNanMeasurement:
      return "nan_measurement";
    case Fault::kInfMeasurement:
      return "inf_measurement";
    case Fault::kObjectInsideEgo:
      return "object_inside_ego";
    case Fault::kIndefiniteCovariance:
      return "indefinite_covariance";
    case Fault::kDroppedFrame:
      return "dropped_frame";
    case Fault::kBudgetExhausted:
      return "budget_exhausted";
    case Fault::kBackendThrows:
      return "backend_throws";
    case Fault::kBackendGarbage:
      return "backend_garbage";
    case Fault::kBackendWildPoint:
      return "backend_wild_point";
  }
  return "unknown";
}

std::vector<Fault> all_faults() {
  return {Fault::kNanMeasurement,       Fault::kInfMeasurement, Fault::kObjectInsideEgo,
          Fault::kIndefiniteCovariance, Fault::kDroppedFrame,   Fault::kBudgetExhausted,
          Fault::kBackendThrows,        Fault::kBackendGarbage, Fault::kBackendWildPoint};
}

Fault parse_fault(std::string_view name) {
  std::string names;
  for (Fault f : all_faults()) {
    if (to_string(f) == name) return f;
    names += (names.empty() ? "" : ", ") + std::string(to_string(f));
  }
  throw std::invalid_argument("unknown fault '" + std::string(name) + "' (expected one of " +
                              names + ")");
}

LoopHooks fault_hooks(const Scenario& scenario, const std::vector<FaultInjection>& faults) {
  auto schedule = std::make_shared<Schedule>(Schedule{faults});
  auto replan = std::make_shared<int>(0);
  LoopHooks hooks;
  hooks.perception_filter = [&scenario, schedule, replan](Perception* p) {
    const int n = (*replan)++;
    if (schedule->fires(Fault::kDroppedFrame, n)) return false;
    const double ex = p->ego_state.size() > 1 ? p->ego_state[0] : 0.0;
    const double ey = p->ego_state.size() > 1 ? p->ego_state[1] : 0.0;
    if (schedule->fires(Fault::kNanMeasurement, n) && p->ego_state.size() > 3) {
      p->ego_state[3] = std::numeric_limits<double>::quiet_NaN();
    }
    const bool inf = schedule->fires(Fault::kInfMeasurement, n);
    const bool indefinite = schedule->fires(Fault::kIndefiniteCovariance, n);
    if ((inf || indefinite) && p->objects.empty()) {
      p->objects.push_back(injected_object(scenario, "injected_ahead", ex + 30.0, ey));
    }
    if (inf) p->objects.front().x_m = std::numeric_limits<double>::infinity();
    if (indefinite) p->objects.front().covariance << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3, -1
    if (schedule->fires(Fault::kObjectInsideEgo, n)) {
      p->objects.push_back(injected_object(scenario, "injected_inside_ego", ex, ey));
    }
    return true;
  };
  hooks.solver_decorator = [schedule](std::unique_ptr<Solver> inner) -> std::unique_ptr<Solver> {
    return std::make_unique<FaultySolver>(std::move(inner), schedule);
  };
  return hooks;
}

}  // namespace dtmpc
