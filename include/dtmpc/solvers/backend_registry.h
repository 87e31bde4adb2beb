#pragma once
// The solver backends dtmpc ships, by name: the one list that the closed loop
// (config loop.solver), `dtmpc compare`, the scenario loader, the dashboard's
// backend picker and the DDS node read. In Drake's pattern every backend has
// an entry whether or not it can run in this binary: `available` says so
// and, when not, why; make_solver() refuses it with that reason.
//
// Listing needs only this header (plain data and option structs); using a
// made solver needs the Solver interface, solvers/solver.h.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "dtmpc/solver_options/backend_options.h"

namespace dtmpc {

class Solver;

/// One registered backend, as listings show it.
struct BackendInfo {
  std::string name;             ///< "ipopt": the value of loop.solver and of `compare --backends`
  std::string description;      ///< one line: method, derivatives, transcription
  std::string options_section;  ///< key of its settings in a run configuration ("ipopt", ...)
  bool available = false;       ///< it can solve in this binary
  std::string unavailable_reason;  ///< why not, when !available; "" otherwise
};

/// Every registered backend, available or not, in a fixed order: ipopt,
/// slsqp, ceres (the first is the default of loop.solver).
const std::vector<BackendInfo>& solver_backends();
/// Their names, in the same order: solver_backend_names()
/// (solver_options/backend_options.h).
/// The entry named `name`, or nullptr when there is none.
const BackendInfo* find_solver_backend(std::string_view name);

/// The registry for listings (the dashboard's backend picker, the DDS node,
/// `dtmpc version`): an array in registry order of
///   {"name", "description", "options_section", "available", "unavailable_reason"}
/// with the fields of BackendInfo.
nlohmann::json solver_backends_json();

/// Creates backend `name` with its section of `options` (the sections of
/// other backends are ignored). Throws std::invalid_argument naming an
/// unknown backend together with the registered ones, or an unavailable
/// backend together with the reason.
std::unique_ptr<Solver> make_solver(std::string_view name, const BackendOptions& options = {});

}  // namespace dtmpc
