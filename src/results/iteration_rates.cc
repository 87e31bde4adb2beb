// Iteration rates from bench rows (dtmpc/results/iteration_rates.h).

#include "dtmpc/results/iteration_rates.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

namespace dtmpc {
namespace {

bool same_case(const BenchRow& a, const BenchRow& b) {
  return std::tie(a.bench.scenario, a.bench.model, a.bench.num_steps, a.bench.maneuvers,
                  a.bench.objects) == std::tie(b.bench.scenario, b.bench.model, b.bench.num_steps,
                                               b.bench.maneuvers, b.bench.objects);
}

// t_b,c [ms per iteration], or -1 when the row has no usable time.
double ms_per_iteration(const BenchRow& r) {
  if (!(r.iterations_median > 0.0) || !(r.median_ms > 0.0)) return -1.0;
  return r.median_ms / r.iterations_median;
}

}  // namespace

std::vector<IterationRate> iteration_rates(const std::vector<BenchRow>& rows,
                                           double reference_iterations_per_s,
                                           const std::string& reference, const std::string& label) {
  if (!(reference_iterations_per_s > 0.0) || !std::isfinite(reference_iterations_per_s)) {
    throw std::invalid_argument("iteration_rates: the reference rate must be finite and > 0");
  }
  std::vector<const BenchRow*> ref;
  std::vector<std::string> backends;
  for (const BenchRow& r : rows) {
    if (r.bench.label != label) continue;
    if (r.bench.solver == reference) ref.push_back(&r);
    bool known = false;
    for (const std::string& b : backends) known = known || b == r.bench.solver;
    if (!known) backends.push_back(r.bench.solver);
  }
  if (ref.empty()) {
    throw std::invalid_argument("iteration_rates: no " + label + " row of the reference backend " +
                                reference);
  }
  std::vector<IterationRate> out;
  for (const std::string& b : backends) {
    IterationRate rate;
    rate.backend = b;
    double log_ms = 0.0, log_speed = 0.0;
    for (const BenchRow& r : rows) {
      if (r.bench.label != label || r.bench.solver != b) continue;
      for (const BenchRow* f : ref) {
        const double t = ms_per_iteration(r), t_ref = ms_per_iteration(*f);
        if (!same_case(r, *f) || t <= 0.0 || t_ref <= 0.0) continue;
        ++rate.cases;
        log_ms += std::log(t);
        log_speed += std::log(t_ref / t);
        break;
      }
    }
    if (rate.cases == 0) {
      throw std::invalid_argument("iteration_rates: backend " + b + " shares no " + label +
                                  " case with " + reference);
    }
    rate.ms_per_iteration = std::exp(log_ms / rate.cases);
    rate.speed = std::exp(log_speed / rate.cases);
    rate.iterations_per_s = reference_iterations_per_s * rate.speed;
    out.push_back(rate);
  }
  return out;
}

nlohmann::json iteration_rates_json(const std::vector<IterationRate>& rates,
                                    double reference_iterations_per_s, const std::string& reference,
                                    const std::string& label) {
  nlohmann::json list = nlohmann::json::array();
  for (const IterationRate& r : rates) {
    list.push_back({{"backend", r.backend},
                    {"cases", r.cases},
                    {"ms_per_iteration", r.ms_per_iteration},
                    {"speed", r.speed},
                    {"iterations_per_s", r.iterations_per_s}});
  }
  return {{"reference", reference},
          {"reference_iterations_per_s", reference_iterations_per_s},
          {"label", label},
          {"rates", list}};
}

std::string iteration_rates_markdown(const std::vector<IterationRate>& rates) {
  std::string out =
      "| backend     | cases | ms per iteration | speed vs reference | iterations/s | iterations "
      "in 0.2 s |\n"
      "| :---------- | ----: | ---------------: | -----------------: | -----------: | "
      "-----------------: |\n";
  for (const IterationRate& r : rates) {
    char line[200];
    std::snprintf(line, sizeof line, "| %-11s | %5d | %16.2f | %18.2f | %12.0f | %18d |\n",
                  r.backend.c_str(), r.cases, r.ms_per_iteration, r.speed, r.iterations_per_s,
                  static_cast<int>(std::floor(0.2 * r.iterations_per_s)));
    out += line;
  }
  return out;
}

}  // namespace dtmpc
