// libFuzzer target: the DDS sample decoders of src/dds (adapter.h decode(), the checks the node
// applies to every incoming EgoState, Odometry, ObjectList, Visibility, RouteArray and
// ManeuverWeights sample, and the simulator's and the dashboard's checks of a Plan).
//
// Input: byte 0 picks the message type (byte 0 % 7) and the receiver's scenario (byte 0 / 7, modulo
// the number of built-in scenarios, in list_scenarios() order: its routes, intersections, k and
// configuration are what the node checks against), the rest is the sample as it arrives on the
// wire (XCDR1 with its 4-byte encapsulation header). Cyclone DDS's normalizer refuses malformed
// CDR as it does on receipt; what it passes reaches decode(). The target aborts when a decoder
// crashes or trips a sanitizer, refuses a sample without a reason, or accepts one with a
// non-finite number in what the planner would then use. Seeds: tests/fuzz/make_seeds.cc.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "dtmpc/dds/adapter.h"
#include "dtmpc/dds/types.h"
#include "dtmpc/scenario/scenario_loader.h"

#include "cdr.h"

namespace {

using namespace dtmpc;
using namespace dtmpc::dds;

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz_dds_samples: %s\n", what.c_str());
  std::abort();
}

void require_finite(double v, const char* what) {
  if (!std::isfinite(v)) finding(std::string("accepted a non-finite ") + what);
}

/// A receiver's view of one built-in scenario: its input schema and configuration (for the Plan).
struct Receiver {
  explicit Receiver(const std::string& name)
      : scenario(load_scenario(name)), schema(InputSchema::of(scenario)) {}
  Scenario scenario;
  InputSchema schema;
};

const std::vector<Receiver>& receivers() {
  static const std::vector<Receiver> r = [] {
    std::vector<Receiver> out;
    for (const std::string& name : list_scenarios(scenario_directory())) out.emplace_back(name);
    return out;
  }();
  return r;
}

/// Reads the sample; a refusal by the normalizer is fine (Cyclone drops such a sample).
template <class T, class Check>
void run(const std::uint8_t* data, std::size_t size, Check check) {
  OwnedSample<T> sample;
  std::string error;
  if (!fuzz::read_cdr(TypeDescriptor<T>::get(), data, size, sample.get(), &error)) return;
  check(*sample);
}

void check_refusal(bool ok, const std::string& error, const char* type) {
  if (!ok && error.empty()) finding(std::string("refused a ") + type + " without a reason");
}

void check_ego(const EgoMeasurement& m) {
  require_finite(m.time_s, "ego time");
  for (double v : m.state) require_finite(v, "ego state");
  for (double v : m.covariance) require_finite(v, "ego covariance");
  for (double v : m.pinned) require_finite(v, "pinned input");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const Receiver& r = receivers()[(data[0] / 7) % receivers().size()];
  const std::uint8_t* wire = data + 1;
  const std::size_t n = size - 1;
  switch (data[0] % 7) {
    case 0:
      run<msg::EgoState>(wire, n, [&](const msg::EgoState& s) {
        EgoMeasurement m;
        std::string error;
        const bool ok = decode(s, r.schema, &m, &error);
        check_refusal(ok, error, "EgoState");
        if (ok) check_ego(m);
      });
      break;
    case 1:
      run<msg::Odometry>(wire, n, [&](const msg::Odometry& s) {
        EgoMeasurement m;
        std::string error;
        const bool ok = decode(s, &m, &error);
        check_refusal(ok, error, "Odometry");
        if (ok) check_ego(m);
      });
      break;
    case 2:
      run<msg::ObjectList>(wire, n, [&](const msg::ObjectList& s) {
        ObjectsMeasurement m;
        std::string error;
        const bool ok = decode(s, r.schema, &m, &error);
        check_refusal(ok, error, "ObjectList");
        if (!ok) return;
        for (const PerceivedObject& o : m.objects) {
          for (double v : {o.x_m, o.y_m, o.heading_rad, o.speed_mps, o.s_on_route_m,
                           o.sigma_speed_mps, o.existence_probability, o.length_m, o.width_m}) {
            require_finite(v, "object field");
          }
          if (!o.covariance.allFinite()) finding("accepted a non-finite object covariance");
          if (!r.schema.route_ids.contains(o.route)) finding("accepted an unknown route");
        }
      });
      break;
    case 3:
      run<msg::Visibility>(wire, n, [&](const msg::Visibility& s) {
        VisibilityMeasurement m;
        std::string error;
        const bool ok = decode(s, r.schema, &m, &error);
        check_refusal(ok, error, "Visibility");
        if (!ok) return;
        require_finite(m.ego_visible_m, "visible distance");
        if (m.crossing_visible_m.size() != r.schema.intersection_ids.size()) {
          finding("accepted a Visibility with the wrong number of intersections");
        }
        for (double v : m.crossing_visible_m) require_finite(v, "crossing visible distance");
      });
      break;
    case 4:
      run<msg::RouteArray>(wire, n, [&](const msg::RouteArray& s) {
        std::vector<RouteSpec> routes;
        std::string error;
        check_refusal(decode(s, &routes, &error), error, "RouteArray");
      });
      break;
    case 5:
      run<msg::ManeuverWeights>(wire, n, [&](const msg::ManeuverWeights& s) {
        std::map<std::string, double> weights;
        std::string error;
        const bool ok = decode(s, &weights, &error);
        check_refusal(ok, error, "ManeuverWeights");
        if (!ok) return;
        for (const auto& [name, w] : weights) {
          require_finite(w, "weight");
          if (w < 0.0 || name.empty()) finding("accepted a negative weight or an empty name");
        }
      });
      break;
    default:
      run<msg::Plan>(wire, n, [&](const msg::Plan& s) {
        PlannerStep step;
        ReplanRecord record;
        std::string error;
        check_refusal(decode(s, r.scenario.config, &step, &record, &error), error, "Plan");
      });
      break;
  }
  return 0;
}
