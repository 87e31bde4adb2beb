// The iteration loop of riccati_ipm allocates nothing: a counting global
// operator new around InteriorPoint::run() on a warm-started replan (the
// tree view and the loop's memory are built before, as the backend does).

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/ocp/multiple_shooting.h"
#include "dtmpc/solvers/riccati_ipm/interior_point.h"
#include "dtmpc/solvers/riccati_ipm/ocp_tree_view.h"
#include "dtmpc/solvers/solver.h"

#include "ocp/ocp_test_util.h"

// The replacements below pair malloc with free by construction; GCC's
// -Wmismatched-new-delete cannot see that through inlined library code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t al) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t al) { return operator new(size, al); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace dtmpc {
namespace {

/// Two branches on a straight road with an obstacle beside the lane, a yield
/// branch and a visibility limit (the shared DT-MPC instance of
/// tests/solvers/backend_test.cc) at the default horizon N = 60. The problem
/// refers to the scene.
struct Instance {
  OcpOptions options;
  OcpScene scene;
  OcpProblem problem;
  explicit Instance(double speed) {
    scene.route = testing::straight_route();
    scene.speed_limit_mps = 13.89;
    scene.maneuvers = {{"a", 0.6, {}, std::nullopt}, {"b", 0.4, {}, std::nullopt}};
    scene.objects.push_back(
        testing::static_object(*scene.route, "obs", 30.0, 2.5, options.num_steps));
    scene.maneuvers[0].cost_objects = {0};
    scene.safety_objects = {0};
    scene.maneuvers[1].stop_before_s_m = 45.0;
    scene.visible_until_s = 12.0;
    OcpInitialState init;
    init.x0 = {0, 0, 0, speed, 0};
    init.pinned = {0, 0, speed, 0, 0, speed};
    problem = build_ocp_problem(VehicleModelKind::kKinematic, options, scene, init,
                                testing::straight_guess(options, 2, speed));
  }
};

TEST(RiccatiIpmAllocation, AWarmSolvesIterationLoopAllocatesNothing) {
  const Instance inst(8.0);
  const OcpProblem& problem = inst.problem;
  // A first solve gives the multipliers of the warm start.
  MultipleShootingNlp first(problem);
  std::vector<double> x;
  SolverOptions options;
  options.time_budget_s = 10.0;
  options.budget_mode = BudgetMode::kIterations;
  const SolveSummary s = make_riccati_ipm_solver()->solve(first, options, &x);
  ASSERT_TRUE(s.usable()) << s.message;
  // The warm start: the same problem from its initial guess with those duals.
  MultipleShootingNlp warm(problem);
  std::vector<double> lam = first.solution_multipliers();
  warm.set_initial_multipliers(lam, first.solution_bound_multipliers_lower(),
                               first.solution_bound_multipliers_upper());
  riccati::OcpTreeView<3, 5> view(warm);
  riccati::IpmOptions o;
  o.warm_start = true;
  o.mu_init = 1e-3;
  o.bound_push = o.bound_frac = o.warm_mult_bound_push = 1e-6;
  o.max_iterations = 200;
  riccati::InteriorPoint<3, 5> ipm(view, o);
  g_allocations = 0;
  g_counting = true;
  const riccati::IpmResult r = ipm.run();
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0) << "allocations inside InteriorPoint::run()";
  EXPECT_TRUE(r.status == riccati::IpmStatus::kSuccess ||
              r.status == riccati::IpmStatus::kAcceptable)
      << riccati::to_string(r.status);
  EXPECT_GE(r.iterations, 1);
  EXPECT_GE(r.factorizations, r.iterations);
  // The counter counts: the same loop with a fresh view does allocate in its setup.
  g_allocations = 0;
  g_counting = true;
  riccati::OcpTreeView<3, 5> again(warm);
  g_counting = false;
  EXPECT_GT(g_allocations.load(), 0);
}

}  // namespace
}  // namespace dtmpc
