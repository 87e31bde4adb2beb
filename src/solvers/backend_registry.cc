#include "dtmpc/solvers/backend_registry.h"

#include <stdexcept>

#include <nlohmann/json.hpp>

#include "dtmpc/solvers/solver.h"

#include "mumps_interposer.h"

namespace dtmpc {
namespace {

struct Entry {
  BackendInfo info;
  std::unique_ptr<Solver> (*make)(const BackendOptions&);
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> kEntries = [] {
    std::vector<Entry> e;
    // Ipopt forwards its linear algebra through dtmpc's dmumps_c interposer,
    // which must find MUMPS behind it.
    const std::string mumps = internal::mumps_entry_point_error();
    e.push_back({{"ipopt",
                  "interior point (Ipopt, MUMPS), exact sparse Hessian, on the sparse "
                  "multiple-shooting NLP",
                  "ipopt", mumps.empty(), mumps},
                 [](const BackendOptions& o) { return make_ipopt_solver(o.ipopt); }});
    e.push_back({{"slsqp",
                  "sequential quadratic programming (NLopt LD_SLSQP), dense BFGS, on the "
                  "condensed single-shooting NLP",
                  "slsqp", true, ""},
                 [](const BackendOptions& o) { return make_slsqp_solver(o.slsqp); }});
    e.push_back({{"ceres",
                  "Levenberg-Marquardt (Ceres) on the least-squares form, constraints by an "
                  "augmented-Lagrangian outer loop",
                  "ceres", true, ""},
                 [](const BackendOptions& o) { return make_ceres_solver(o.ceres); }});
    return e;
  }();
  return kEntries;
}

std::string joined_names() {
  std::string out;
  for (const Entry& e : entries()) out += (out.empty() ? "" : ", ") + e.info.name;
  return out;
}

}  // namespace

const std::vector<BackendInfo>& solver_backends() {
  static const std::vector<BackendInfo> kInfos = [] {
    std::vector<BackendInfo> infos;
    for (const Entry& e : entries()) infos.push_back(e.info);
    return infos;
  }();
  return kInfos;
}

const BackendInfo* find_solver_backend(std::string_view name) {
  for (const BackendInfo& info : solver_backends()) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

nlohmann::json solver_backends_json() {
  nlohmann::json list = nlohmann::json::array();
  for (const BackendInfo& b : solver_backends()) {
    list.push_back({{"name", b.name},
                    {"description", b.description},
                    {"options_section", b.options_section},
                    {"available", b.available},
                    {"unavailable_reason", b.unavailable_reason}});
  }
  return list;
}

std::unique_ptr<Solver> make_solver(std::string_view name, const BackendOptions& options) {
  for (const Entry& e : entries()) {
    if (e.info.name != name) continue;
    if (!e.info.available) {
      throw std::invalid_argument("solver backend '" + std::string(name) +
                                  "' is not available in this build: " + e.info.unavailable_reason);
    }
    return e.make(options);
  }
  throw std::invalid_argument("unknown solver backend '" + std::string(name) +
                              "' (registered: " + joined_names() + ")");
}

}  // namespace dtmpc
