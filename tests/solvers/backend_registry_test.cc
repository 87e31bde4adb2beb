// The backend registry: the one list of solver backends (names, descriptions,
// options sections, availability) and the factory that hands each backend
// its own options section.

#include "dtmpc/solvers/backend_registry.h"

#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/solvers/solver.h"

#include "solvers/test_problems.h"

namespace dtmpc {
namespace {

// The one place the tests spell the list out: everything else iterates it.
TEST(BackendRegistry, ListsTheShippedBackendsInOrder) {
  EXPECT_EQ(solver_backend_names(), (std::vector<std::string>{"ipopt", "slsqp", "ceres"}));
  ASSERT_EQ(solver_backends().size(), 3u);
  std::vector<std::string> registered;
  for (const BackendInfo& b : solver_backends()) registered.push_back(b.name);
  EXPECT_EQ(registered, solver_backend_names()) << "the registry registers the named backends";
  EXPECT_EQ(solver_backends().front().name, RunConfig{}.loop.solver) << "the default comes first";
}

TEST(BackendRegistry, EveryEntryIsDescribedAvailableHereAndHasItsConfigSection) {
  const nlohmann::json config = config_to_json(RunConfig{});
  for (const BackendInfo& b : solver_backends()) {
    SCOPED_TRACE(b.name);
    EXPECT_FALSE(b.description.empty());
    EXPECT_TRUE(b.available) << b.unavailable_reason;
    EXPECT_EQ(b.unavailable_reason, "");
    EXPECT_TRUE(config.contains(b.options_section));
    EXPECT_EQ(find_solver_backend(b.name), &b);
    EXPECT_EQ(make_solver(b.name)->name(), b.name);
  }
  EXPECT_EQ(find_solver_backend("osqp"), nullptr);
}

// The listing the dashboard and the DDS node read: every entry, its fields.
TEST(BackendRegistry, JsonListingHasEveryEntryWithItsFields) {
  const nlohmann::json list = solver_backends_json();
  ASSERT_TRUE(list.is_array());
  ASSERT_EQ(list.size(), solver_backends().size());
  for (size_t i = 0; i < list.size(); ++i) {
    const BackendInfo& b = solver_backends()[i];
    EXPECT_EQ(list[i].at("name"), b.name);
    EXPECT_EQ(list[i].at("description"), b.description);
    EXPECT_EQ(list[i].at("options_section"), b.options_section);
    EXPECT_EQ(list[i].at("available"), b.available);
    EXPECT_EQ(list[i].at("unavailable_reason"), b.unavailable_reason);
    EXPECT_EQ(list[i].size(), 5u);
  }
}

TEST(BackendRegistry, UnknownBackendIsAnErrorListingTheRegisteredOnes) {
  try {
    make_solver("osqp");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unknown solver backend 'osqp' (registered: ipopt, slsqp, ceres)");
  }
}

SolveSummary solve_hs071(const std::string& backend, const BackendOptions& options,
                         int max_iterations = 1000) {
  testing::Hs071 nlp;
  SolverOptions so;
  so.time_budget_s = 20.0;
  so.max_iterations = max_iterations;
  so.constraint_tolerance = 1e-6;
  std::vector<double> x;
  return make_solver(backend, options)->solve(nlp, so, &x);
}

// Each backend reads its own section: a setting that stops it early there
// changes the outcome, the same setting in another backend's section does not.
TEST(BackendRegistry, HandsEachBackendItsOwnOptionsSection) {
  BackendOptions plain;
  BackendOptions ipopt_file;
  ipopt_file.ipopt.options_file = ::testing::TempDir() + "dtmpc_no_such_dir/ipopt.opt";
  EXPECT_TRUE(solve_hs071("ipopt", plain).usable());
  EXPECT_EQ(solve_hs071("ipopt", ipopt_file).status, SolveStatus::kInvalidProblem);
  EXPECT_TRUE(solve_hs071("slsqp", ipopt_file).usable());

  // SLSQP's evaluation limit is evaluations_per_iteration * max_iterations:
  // HS071 converges within 15 evaluations, not within 5.
  BackendOptions few_evaluations;
  few_evaluations.slsqp.evaluations_per_iteration = 1;
  EXPECT_TRUE(solve_hs071("slsqp", plain, 5).usable());
  EXPECT_EQ(solve_hs071("slsqp", few_evaluations, 5).status, SolveStatus::kMaxIterations);
  EXPECT_TRUE(solve_hs071("ceres", few_evaluations).usable());

  // Ceres' outer loop: one augmented-Lagrangian iteration at a weak penalty
  // cannot satisfy HS071's equality to 1e-6.
  BackendOptions one_outer;
  one_outer.ceres.max_outer_iterations = 1;
  one_outer.ceres.initial_penalty = 1.0;
  EXPECT_TRUE(solve_hs071("ceres", plain).usable());
  EXPECT_FALSE(solve_hs071("ceres", one_outer).usable());
  EXPECT_TRUE(solve_hs071("ipopt", one_outer).usable());
}

}  // namespace
}  // namespace dtmpc
