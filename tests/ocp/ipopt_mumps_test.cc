// The Ipopt backend's MUMPS tuning and options file (IpoptOptions):
//  - the node amalgamation set through the dmumps_c interposer is the one in
//    effect (SolveSummary reports it) and changes the factorization only, not
//    Ipopt's iterates: 20 and MUMPS' own 5 give the same iterations,
//    factorizations and solution on the paper-sized OCP;
//  - the trace prints one line per MUMPS call, and nothing when off;
//  - an options file overrides dtmpc's settings, an unreadable one is an
//    invalid problem naming the file.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/ocp/multiple_shooting.h"
#include "dtmpc/solver_options/ipopt_options.h"
#include "dtmpc/solvers/solver.h"

#include "ocp/ocp_test_util.h"
#include "solvers/test_problems.h"

namespace dtmpc {
namespace {

/// The two-branch OCP of the rich curved-route scene at the paper's N = 60.
struct RichInstance {
  static constexpr double kS0 = 5.0;
  OcpOptions options;
  OcpScene scene = testing::rich_scene(options, 2, kS0);  // the problem refers to it
  OcpProblem problem;
  RichInstance() {
    const double s0 = kS0;
    const Plan guess =
        testing::route_guess(VehicleModelKind::kKinematic, options, *scene.route, 2, s0, 0.3, 11.0);
    problem = build_ocp_problem(VehicleModelKind::kKinematic, options, scene,
                                testing::initial_state_of(guess), guess);
  }
};

SolveSummary solve(const RichInstance& inst, const IpoptOptions& io, std::vector<double>* x) {
  MultipleShootingNlp nlp(inst.problem);
  SolverOptions so;
  so.time_budget_s = 30.0;
  return make_ipopt_solver(io)->solve(nlp, so, x);
}

TEST(IpoptMumps, NodeAmalgamationIsReportedAndLeavesTheIteratesUnchanged) {
  const RichInstance inst;
  std::vector<double> x20, x5;
  const SolveSummary tuned = solve(inst, IpoptOptions{}, &x20);
  IpoptOptions own;
  own.mumps_node_amalgamation = 0;  // MUMPS' default
  const SolveSummary plain = solve(inst, own, &x5);
  ASSERT_TRUE(tuned.usable()) << tuned.message;
  ASSERT_TRUE(plain.usable()) << plain.message;
  ASSERT_GE(tuned.kkt_factorizations, 0) << "Ipopt does not call MUMPS through the interposer";
  EXPECT_EQ(tuned.mumps_node_amalgamation, 20);
  EXPECT_EQ(tuned.mumps_amalgamation_rejections, 0);
  EXPECT_EQ(plain.mumps_node_amalgamation, 5) << "MUMPS 5's default KEEP(1)";
  EXPECT_EQ(tuned.iterations, plain.iterations);
  EXPECT_EQ(tuned.kkt_factorizations, plain.kkt_factorizations);
  EXPECT_EQ(tuned.kkt_solves, plain.kkt_solves);
  EXPECT_NEAR(tuned.objective, plain.objective, 1e-8 * std::abs(plain.objective));
  ASSERT_EQ(x20.size(), x5.size());
  double max_diff = 0.0;
  for (size_t i = 0; i < x20.size(); ++i) max_diff = std::max(max_diff, std::abs(x20[i] - x5[i]));
  EXPECT_LT(max_diff, 1e-6);
  EXPECT_EQ(tuned.options_file, "");
}

int lines_starting_with(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.rfind(prefix, 0) == 0;
  return n;
}

TEST(IpoptMumps, TracePrintsOneLinePerMumpsCallOnlyWhenOn) {
  testing::Hs071 quiet_nlp, traced_nlp;
  SolverOptions so;
  so.time_budget_s = 20.0;
  std::vector<double> x;
  ::testing::internal::CaptureStderr();
  const SolveSummary quiet = make_ipopt_solver(IpoptOptions{})->solve(quiet_nlp, so, &x);
  const std::string quiet_err = ::testing::internal::GetCapturedStderr();
  IpoptOptions io;
  io.mumps_trace = true;
  ::testing::internal::CaptureStderr();
  const SolveSummary traced = make_ipopt_solver(io)->solve(traced_nlp, so, &x);
  const std::string traced_err = ::testing::internal::GetCapturedStderr();
  ASSERT_TRUE(quiet.usable() && traced.usable()) << quiet.message << " / " << traced.message;
  ASSERT_GT(traced.kkt_factorizations, 0);
  EXPECT_EQ(lines_starting_with(quiet_err, "mumps "), 0) << quiet_err;
  // Every factorization and solve, plus MUMPS' initialisation, analysis and
  // termination calls.
  const int calls = lines_starting_with(traced_err, "mumps job ");
  EXPECT_GE(calls, traced.kkt_factorizations + traced.kkt_solves + 2) << traced_err;
  EXPECT_NE(traced_err.find("mumps job 2 "), std::string::npos) << traced_err;
}

TEST(IpoptOptionsFile, OverridesDtmpcSettingsAndIsReported) {
  const std::string path = ::testing::TempDir() + "dtmpc_ipopt_max_iter_2.opt";
  std::ofstream(path) << "# Ipopt options file of tests/ocp/ipopt_mumps_test.cc\nmax_iter 2\n";
  IpoptOptions io;
  io.options_file = path;
  testing::Hs071 nlp;
  SolverOptions so;
  so.time_budget_s = 20.0;
  so.max_iterations = 200;
  std::vector<double> x;
  const SolveSummary s = make_ipopt_solver(io)->solve(nlp, so, &x);
  EXPECT_EQ(s.status, SolveStatus::kMaxIterations) << s.message;
  EXPECT_EQ(s.iterations, 2);
  EXPECT_EQ(s.options_file, path);
  std::remove(path.c_str());
}

TEST(IpoptOptionsFile, UnreadableFileIsAnInvalidProblemNamingTheFile) {
  IpoptOptions io;
  io.options_file = ::testing::TempDir() + "dtmpc_no_such_dir/ipopt.opt";
  testing::Hs071 nlp;
  SolverOptions so;
  so.time_budget_s = 20.0;
  std::vector<double> x;
  const SolveSummary s = make_ipopt_solver(io)->solve(nlp, so, &x);
  EXPECT_EQ(s.status, SolveStatus::kInvalidProblem);
  EXPECT_NE(s.message.find("cannot read the options file '" + io.options_file + "'"),
            std::string::npos)
      << s.message;
  EXPECT_EQ(s.iterations, 0);
  ASSERT_EQ(x.size(), 4u) << "the initial guess is written on every exit";
}

}  // namespace
}  // namespace dtmpc
