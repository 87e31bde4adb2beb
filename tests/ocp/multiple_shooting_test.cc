// MultipleShootingNlp (dtmpc/ocp/multiple_shooting.h) on OcpProblems from
// build_ocp_problem() for every vehicle model and M = 1, 2, 3 branches, on a
// curved route with objects in the costs of single branches, all objects as
// safety objects (one a followed lead vehicle), a visibility limit, a yield
// stop for the shared prefix and one for the last branch
// (ManeuverBranch::stop_before_s_m; testing::rich_scene). At a perturbed
// initial guess:
//   (a) eval_grad_f equals central differences of eval_f,
//   (b) eval_jacobian equals central differences of eval_g, and those vanish
//       outside jacobian_pattern,
//   (c) eval_hessian (lower triangle, random sigma and lambda) equals central
//       differences of the Lagrangian gradient sigma grad f + J^T lambda, and
//       those vanish outside hessian_pattern;
// and structurally:
//   (d) no duplicate pattern entries, a lower-triangular Hessian, every
//       decision variable behind at least one storage entry, one variable per
//       shared-prefix entry for all branches, pinned entries not variables,
//   (e) to_plan / storage_from_plan round trips exactly,
//   (f) the layout of horizon.h: k (nx + nu) + M (N - 2k) (nx + nu) plan
//       variables plus one slack per finite bound of a soft row,
//       (k + M (N - 2k)) nx dynamics rows, and the row count of every family.
//
// Tolerances (as in block_test.cc): steps h_j = cbrt(eps) max(|x_j|, 1) of
// tests/test_util/finite_difference.h; an entry passes when
//   |D - D_fd| <= 1e-6 |D_fd| + 1e-8 (1 + S).
// S is the magnitude the differenced quantity is computed from, so that the
// floor is ~100x its round-off error (a few eps S per evaluation, divided by
// the step width 2h >= 1.2e-5): for f, S = |f| (every cost term and the slack
// penalty are >= 0, so |f| is the sum of the magnitudes of its terms); for a
// constraint row, S = max(|g_r|, |x|_inf) (rows are computed from positions
// and arc lengths of up to |x|_inf); for a row of the Lagrangian gradient,
// S = max(|dL/dx_r|, |x|_inf) (1 + |sigma| + max |lambda|).

#include "dtmpc/ocp/multiple_shooting.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/ocp/ocp_problem.h"
#include "dtmpc/vehicle/integrators.h"
#include "dtmpc/vehicle/models.h"

#include "ocp/ocp_test_util.h"
#include "test_util/finite_difference.h"

namespace dtmpc {
namespace {

constexpr double kRelTol = 1e-6;
constexpr double kAbsFloor = 1e-8;

double fd_step(double x) { return test::fd_step(x, test::FdOptions{}); }

bool within(double actual, double expected, double scale) {
  return std::isfinite(actual) &&
         std::abs(actual - expected) <= kRelTol * std::abs(expected) + kAbsFloor * (1.0 + scale);
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// ---------------------------------------------------------------------------
// Instances.

constexpr double kStartS = 5.0;  ///< arc length of x0 [m]

struct Case {
  VehicleModelKind model;
  int branches;
  int num_steps = 20;
  int pinned_steps = 2;
};

std::string case_name(const Case& c) {
  return std::string(to_string(c.model)) + "_M" + std::to_string(c.branches) + "_N" +
         std::to_string(c.num_steps) + "_k" + std::to_string(c.pinned_steps);
}

OcpOptions case_options(const Case& c) {
  OcpOptions o;
  o.num_steps = c.num_steps;
  o.pinned_steps = c.pinned_steps;
  // The dynamic bicycle is stiff at low speed: integrate it in the substeps
  // that keep RK4 stable for its lateral mode, as the planner does.
  if (c.model == VehicleModelKind::kDynamic) {
    o.substeps = stable_substeps(o.integrator, o.sample_time_s,
                                 DynamicBicycle{o.vehicle}.stiffest_lateral_rate_per_s());
  }
  return o;
}

struct Instance {
  OcpOptions options;
  OcpScene scene;
  OcpInitialState initial;
  OcpProblem problem;
};

Instance make_instance(const Case& c) {
  Instance in;
  in.options = case_options(c);
  in.scene = testing::rich_scene(in.options, c.branches, kStartS);
  const Plan guess =
      testing::route_guess(c.model, in.options, *in.scene.route, c.branches, kStartS, 0.3, 11.0);
  in.initial = testing::initial_state_of(guess);
  in.problem = build_ocp_problem(c.model, in.options, in.scene, in.initial, guess);
  return in;
}

/// What a plan-storage entry holds.
struct EntryInfo {
  int branch;
  bool state;
  int stage;
  int component;
};

EntryInfo entry_info(const OcpProblem& p, int offset) {
  const int stride = p.branch_stride();
  const int N = p.layout.num_steps;
  EntryInfo e;
  e.branch = offset / stride;
  const int local = offset % stride;
  e.state = local < (N + 1) * p.nx;
  if (e.state) {
    e.stage = local / p.nx;
    e.component = local % p.nx;
  } else {
    e.stage = (local - (N + 1) * p.nx) / p.nu;
    e.component = (local - (N + 1) * p.nx) % p.nu;
  }
  return e;
}

/// The initial guess moved by a random, physically sized perturbation
/// (positions 0.1 m, heading 0.02 rad, speeds 0.2 m/s, steering 0.01 rad,
/// acceleration and progress 0.2), with s kept away from the spline knots and
/// every slack set to a small positive value.
std::vector<double> perturbed_point(MultipleShootingNlp& nlp, const OcpProblem& p,
                                    const Route& route, unsigned seed) {
  std::vector<double> x(nlp.num_variables());
  nlp.get_initial_guess(x.data());
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<int> first_offset(p.num_variables, -1);
  for (int off = 0; off < p.storage_size(); ++off) {
    const int v = p.variable_id[off];
    if (v >= 0 && first_offset[v] < 0) first_offset[v] = off;
  }
  const double state_sigma_kin[5] = {0.1, 0.1, 0.02, 0.2, 0.1};
  const double state_sigma_dyn[7] = {0.1, 0.1, 0.02, 0.2, 0.05, 0.02, 0.1};
  const double input_sigma[3] = {0.01, 0.2, 0.2};
  for (int v = 0; v < p.num_variables; ++v) {
    const EntryInfo e = entry_info(p, first_offset[v]);
    const double sigma = e.state ? (p.nx == 7 ? state_sigma_dyn : state_sigma_kin)[e.component]
                                 : input_sigma[e.component];
    x[v] += sigma * normal(rng);
    if (e.state && e.component == StateIndex::s(p.nx)) x[v] = testing::away_from_knots(route, x[v]);
  }
  for (int v = p.num_variables; v < nlp.num_variables(); ++v) x[v] = 1e-4 * (1.0 + unit(rng));
  return x;
}

class MultipleShootingTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    instance_ = make_instance(GetParam());
    nlp_ = std::make_unique<MultipleShootingNlp>(instance_.problem);
    x_ = perturbed_point(*nlp_, instance_.problem, *instance_.scene.route, 1234);
    x_scale_ = max_abs(x_);
  }
  const OcpProblem& problem() const { return instance_.problem; }
  MultipleShootingNlp& nlp() { return *nlp_; }

  double f(const std::vector<double>& x) {
    double v = 0.0;
    EXPECT_TRUE(nlp().eval_f(x.data(), &v));
    return v;
  }
  std::vector<double> g(const std::vector<double>& x) {
    std::vector<double> out(nlp().num_constraints());
    EXPECT_TRUE(nlp().eval_g(x.data(), out.data()));
    return out;
  }
  /// sigma grad f + J^T lambda, dense.
  std::vector<double> lagrangian_gradient(const std::vector<double>& x, double sigma,
                                          const std::vector<double>& lambda) {
    const int n = nlp().num_variables();
    std::vector<double> grad(n), jac(nlp().jacobian_pattern().nnz());
    EXPECT_TRUE(nlp().eval_grad_f(x.data(), grad.data()));
    EXPECT_TRUE(nlp().eval_jacobian(x.data(), jac.data()));
    for (double& gi : grad) gi *= sigma;
    const SparsityPattern& jp = nlp().jacobian_pattern();
    for (int e = 0; e < jp.nnz(); ++e) grad[jp.cols[e]] += jac[e] * lambda[jp.rows[e]];
    return grad;
  }

  Instance instance_;
  std::unique_ptr<MultipleShootingNlp> nlp_;
  std::vector<double> x_;
  double x_scale_ = 0.0;
};

// (a)
TEST_P(MultipleShootingTest, GradientMatchesFiniteDifferencesOfObjective) {
  const int n = nlp().num_variables();
  std::vector<double> grad(n);
  ASSERT_TRUE(nlp().eval_grad_f(x_.data(), grad.data()));
  const double f0 = f(x_);
  ASSERT_TRUE(std::isfinite(f0));
  for (int j = 0; j < n; ++j) {
    std::vector<double> xp = x_, xm = x_;
    const double h = fd_step(x_[j]);
    xp[j] += h;
    xm[j] -= h;
    const double fd = (f(xp) - f(xm)) / (xp[j] - xm[j]);
    EXPECT_PRED3(within, grad[j], fd, std::abs(f0)) << "d f / d x_" << j;
  }
}

// (b)
TEST_P(MultipleShootingTest, JacobianMatchesFiniteDifferencesOfConstraints) {
  const int n = nlp().num_variables();
  const int m = nlp().num_constraints();
  const SparsityPattern& jp = nlp().jacobian_pattern();
  std::vector<double> values(jp.nnz());
  ASSERT_TRUE(nlp().eval_jacobian(x_.data(), values.data()));
  std::vector<std::map<int, double>> columns(n);  // column -> row -> value
  for (int e = 0; e < jp.nnz(); ++e) columns[jp.cols[e]][jp.rows[e]] = values[e];
  const std::vector<double> g0 = g(x_);
  for (int j = 0; j < n; ++j) {
    std::vector<double> xp = x_, xm = x_;
    const double h = fd_step(x_[j]);
    xp[j] += h;
    xm[j] -= h;
    const std::vector<double> gp = g(xp), gm = g(xm);
    for (int r = 0; r < m; ++r) {
      const double fd = (gp[r] - gm[r]) / (xp[j] - xm[j]);
      const auto it = columns[j].find(r);
      const double jac = it == columns[j].end() ? 0.0 : it->second;
      EXPECT_PRED3(within, jac, fd, std::max(std::abs(g0[r]), x_scale_))
          << "d g_" << r << " / d x_" << j << (it == columns[j].end() ? " (not in pattern)" : "");
    }
  }
}

// (c)
TEST_P(MultipleShootingTest, HessianMatchesFiniteDifferencesOfLagrangianGradient) {
  const int n = nlp().num_variables();
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const double sigma = 1.0 + 0.5 * uniform(rng);
  std::vector<double> lambda(nlp().num_constraints());
  for (double& l : lambda) l = uniform(rng);
  const SparsityPattern& hp = nlp().hessian_pattern();
  std::vector<double> values(hp.nnz());
  ASSERT_TRUE(nlp().eval_hessian(x_.data(), sigma, lambda.data(), values.data()));
  std::vector<std::map<int, double>> columns(n);  // symmetric: both triangles
  for (int e = 0; e < hp.nnz(); ++e) {
    columns[hp.cols[e]][hp.rows[e]] = values[e];
    columns[hp.rows[e]][hp.cols[e]] = values[e];
  }
  const std::vector<double> dl0 = lagrangian_gradient(x_, sigma, lambda);
  const double multiplier_scale = 1.0 + std::abs(sigma) + max_abs(lambda);
  for (int j = 0; j < n; ++j) {
    std::vector<double> xp = x_, xm = x_;
    const double h = fd_step(x_[j]);
    xp[j] += h;
    xm[j] -= h;
    const std::vector<double> lp = lagrangian_gradient(xp, sigma, lambda);
    const std::vector<double> lm = lagrangian_gradient(xm, sigma, lambda);
    for (int r = 0; r < n; ++r) {
      const double fd = (lp[r] - lm[r]) / (xp[j] - xm[j]);
      const auto it = columns[j].find(r);
      const double hess = it == columns[j].end() ? 0.0 : it->second;
      EXPECT_PRED3(within, hess, fd, std::max(std::abs(dl0[r]), x_scale_) * multiplier_scale)
          << "d^2 L / d x_" << r << " d x_" << j
          << (it == columns[j].end() ? " (not in pattern)" : "");
    }
  }
}

// (d)
TEST_P(MultipleShootingTest, PatternsHaveNoDuplicatesAndTheHessianIsLowerTriangular) {
  const int n = nlp().num_variables();
  const int m = nlp().num_constraints();
  const SparsityPattern& jp = nlp().jacobian_pattern();
  std::set<std::pair<int, int>> seen;
  for (int e = 0; e < jp.nnz(); ++e) {
    ASSERT_GE(jp.rows[e], 0);
    ASSERT_LT(jp.rows[e], m);
    ASSERT_GE(jp.cols[e], 0);
    ASSERT_LT(jp.cols[e], n);
    EXPECT_TRUE(seen.insert({jp.rows[e], jp.cols[e]}).second)
        << "duplicate Jacobian entry (" << jp.rows[e] << ", " << jp.cols[e] << ")";
  }
  // Every row has an entry: a row without a variable would be a constant.
  std::vector<int> row_count(m, 0);
  for (int r : jp.rows) ++row_count[r];
  for (int r = 0; r < m; ++r) EXPECT_GT(row_count[r], 0) << "row " << r;
  const SparsityPattern& hp = nlp().hessian_pattern();
  seen.clear();
  for (int e = 0; e < hp.nnz(); ++e) {
    ASSERT_GE(hp.cols[e], 0);
    ASSERT_LT(hp.rows[e], n);
    EXPECT_GE(hp.rows[e], hp.cols[e]) << "Hessian entry above the diagonal";
    EXPECT_TRUE(seen.insert({hp.rows[e], hp.cols[e]}).second)
        << "duplicate Hessian entry (" << hp.rows[e] << ", " << hp.cols[e] << ")";
  }
  // Slacks enter linearly: no Hessian entry, one Jacobian entry of value
  // -1 (slack of an upper bound) or +1 (of a lower bound).
  std::vector<double> jac(jp.nnz());
  ASSERT_TRUE(nlp().eval_jacobian(x_.data(), jac.data()));
  std::vector<int> slack_entries(n, 0);
  for (int e = 0; e < jp.nnz(); ++e) {
    if (jp.cols[e] < nlp().first_slack()) continue;
    ++slack_entries[jp.cols[e]];
    EXPECT_EQ(std::abs(jac[e]), 1.0);
  }
  for (int v = nlp().first_slack(); v < n; ++v) EXPECT_EQ(slack_entries[v], 1) << "slack " << v;
  for (int e = 0; e < hp.nnz(); ++e) EXPECT_LT(hp.rows[e], nlp().first_slack());
}

TEST_P(MultipleShootingTest, VariablesMapToStorageSharedOncePinnedNever) {
  const OcpProblem& p = problem();
  const int N = p.layout.num_steps;
  const int k = p.layout.pinned_steps;
  const int M = p.layout.num_branches;
  ASSERT_EQ(static_cast<int>(p.variable_id.size()), p.storage_size());
  std::vector<std::vector<int>> offsets(p.num_variables);
  for (int off = 0; off < p.storage_size(); ++off) {
    const int v = p.variable_id[off];
    ASSERT_GE(v, -1);
    ASSERT_LT(v, p.num_variables);
    EXPECT_EQ(nlp().variable_of_storage(off), v);
    if (v >= 0) offsets[v].push_back(off);
  }
  for (int v = 0; v < p.num_variables; ++v) {
    EXPECT_FALSE(offsets[v].empty()) << "variable " << v << " has no storage entry";
  }
  // Segments of horizon.h, entry by entry.
  for (int m = 0; m < M; ++m) {
    for (int i = 0; i <= N; ++i) {
      for (int c = 0; c < p.nx; ++c) {
        const int v = p.variable_id[p.state_offset(m, i) + c];
        switch (p.layout.state_segment(i)) {
          case Segment::kPinned:
            EXPECT_EQ(v, -1) << "pinned state x_" << i;
            break;
          case Segment::kShared:
            EXPECT_EQ(v, p.variable_id[p.state_offset(0, i) + c]) << "shared state x_" << i;
            EXPECT_EQ(static_cast<int>(offsets[v].size()), M);
            break;
          case Segment::kBranch:
            ASSERT_GE(v, 0);
            EXPECT_EQ(offsets[v].size(), 1u) << "branch state x_" << i << " of branch " << m;
            break;
        }
      }
    }
    for (int i = 0; i < N; ++i) {
      for (int c = 0; c < p.nu; ++c) {
        const int v = p.variable_id[p.input_offset(m, i) + c];
        switch (p.layout.input_segment(i)) {
          case Segment::kPinned:
            EXPECT_EQ(v, -1) << "pinned input u_" << i;
            break;
          case Segment::kShared:
            EXPECT_EQ(v, p.variable_id[p.input_offset(0, i) + c]) << "shared input u_" << i;
            EXPECT_EQ(static_cast<int>(offsets[v].size()), M);
            break;
          case Segment::kBranch:
            ASSERT_GE(v, 0);
            EXPECT_EQ(offsets[v].size(), 1u) << "branch input u_" << i << " of branch " << m;
            break;
        }
      }
    }
  }
  // Pinned values: x0, the pinned inputs and x_1..x_k rolled out from them.
  for (int m = 0; m < M; ++m) {
    for (int c = 0; c < p.nx; ++c) {
      EXPECT_EQ(p.storage[p.state_offset(m, 0) + c], instance_.initial.x0[c]);
    }
    for (int i = 0; i < k; ++i) {
      for (int c = 0; c < p.nu; ++c) {
        EXPECT_EQ(p.storage[p.input_offset(m, i) + c], instance_.initial.pinned[i * p.nu + c]);
      }
      if (p.model == VehicleModelKind::kLinearKinematic) continue;  // linearised, not Phi
      std::vector<double> next(p.nx);
      step_vehicle(p.model, p.options, p.storage.data() + p.state_offset(m, i),
                   p.storage.data() + p.input_offset(m, i), next.data());
      for (int c = 0; c < p.nx; ++c) {
        EXPECT_NEAR(p.storage[p.state_offset(m, i + 1) + c], next[c], 1e-12) << "x_" << i + 1;
      }
    }
  }
  // The initial guess reads the storage.
  std::vector<double> x0(nlp().num_variables());
  nlp().get_initial_guess(x0.data());
  for (int v = 0; v < p.num_variables; ++v) EXPECT_EQ(x0[v], p.storage[offsets[v][0]]);
  // Moving one variable moves exactly its storage entries (every branch for
  // the shared prefix) and nothing else; pinned entries never move.
  double f0;
  ASSERT_TRUE(nlp().eval_f(x_.data(), &f0));
  const std::vector<double> base = nlp().storage();
  for (int off = 0; off < p.storage_size(); ++off) {
    if (p.variable_id[off] < 0) {
      EXPECT_EQ(base[off], p.storage[off]) << "pinned entry " << off;
    }
  }
  for (int v = 0; v < p.num_variables; ++v) {
    std::vector<double> xv = x_;
    xv[v] += 0.125;
    ASSERT_TRUE(nlp().eval_f(xv.data(), &f0));
    const std::vector<double>& moved = nlp().storage();
    std::vector<int> changed;
    for (int off = 0; off < p.storage_size(); ++off) {
      if (moved[off] != base[off]) {
        changed.push_back(off);
        EXPECT_EQ(moved[off], xv[v]);
      }
    }
    EXPECT_EQ(changed, offsets[v]) << "variable " << v;
  }
}

TEST_P(MultipleShootingTest, BoundsFollowTheOptions) {
  const OcpProblem& p = problem();
  const OcpOptions& o = p.options;
  const int n = nlp().num_variables();
  const int m = nlp().num_constraints();
  std::vector<double> xl(n), xu(n), gl(m), gu(m);
  nlp().get_bounds(xl.data(), xu.data(), gl.data(), gu.data());
  for (int off = 0; off < p.storage_size(); ++off) {
    const int v = p.variable_id[off];
    if (v < 0) continue;
    const EntryInfo e = entry_info(p, off);
    double lo = -kInfinity, hi = kInfinity;
    if (e.state && e.component == StateIndex::kV) lo = 0.0;
    if (!e.state && e.component == InputIndex::kDelta) {
      lo = -o.vehicle.max_steer_rad;
      hi = o.vehicle.max_steer_rad;
    }
    if (!e.state && e.component == InputIndex::kAccel) {
      lo = o.accel_min_mps2;
      hi = o.accel_max_mps2;
    }
    if (!e.state && e.component == InputIndex::kSDot) {
      lo = 0.0;
      hi = o.max_progress_mps;
    }
    EXPECT_EQ(xl[v], lo) << "variable " << v;
    EXPECT_EQ(xu[v], hi) << "variable " << v;
  }
  for (int v = nlp().first_slack(); v < n; ++v) {
    EXPECT_EQ(xl[v], 0.0);
    EXPECT_EQ(xu[v], kInfinity);
  }
  for (int t = 0; t < static_cast<int>(p.constraints.size()); ++t) {
    const ConstraintTerm& term = p.constraints[t];
    if (nlp().row_of(t, 0) < 0) continue;
    for (int r = 0; r < term.block->num_outputs(); ++r) {
      EXPECT_EQ(gl[nlp().row_of(t, r)], term.lower[r]);
      EXPECT_EQ(gu[nlp().row_of(t, r)], term.upper[r]);
      if (term.family == ConstraintFamily::kDynamics) {
        EXPECT_EQ(term.lower[r], 0.0);
        EXPECT_EQ(term.upper[r], 0.0);
      }
      if (term.family == ConstraintFamily::kChance || term.family == ConstraintFamily::kCollision ||
          term.family == ConstraintFamily::kManeuver) {
        EXPECT_EQ(term.lower[r], -kInfinity);  // g <= 0
        EXPECT_EQ(term.upper[r], 0.0);
      }
    }
  }
}

// (e)
TEST_P(MultipleShootingTest, PlanRoundTripIsExact) {
  const OcpProblem& p = problem();
  double f0;
  ASSERT_TRUE(nlp().eval_f(x_.data(), &f0));
  const std::vector<double> storage = nlp().storage();
  const Plan plan = p.to_plan(storage);
  ASSERT_EQ(plan.num_branches(), p.layout.num_branches);
  EXPECT_EQ(plan.maneuver_names, p.maneuver_names);
  EXPECT_EQ(plan.weights, p.weights);
  EXPECT_EQ(plan.layout.num_steps, p.layout.num_steps);
  EXPECT_EQ(plan.layout.pinned_steps, p.layout.pinned_steps);
  EXPECT_EQ(plan.sample_time_s, p.options.sample_time_s);
  for (int m = 0; m < plan.num_branches(); ++m) {
    for (int i = 0; i <= p.layout.num_steps; ++i) {
      for (int c = 0; c < p.nx; ++c) {
        EXPECT_EQ(plan.state(m, i)[c], storage[p.state_offset(m, i) + c]);
      }
    }
  }
  EXPECT_EQ(p.storage_from_plan(plan), storage);
  const Plan from_nlp = nlp().solution_plan();
  EXPECT_EQ(p.storage_from_plan(from_nlp), storage);
  // The shared prefix of the plan is identical in every branch.
  for (int m = 1; m < plan.num_branches(); ++m) {
    EXPECT_TRUE(std::equal(plan.branches[m].states.begin(),
                           plan.branches[m].states.begin() + (2 * p.layout.pinned_steps + 1) * p.nx,
                           plan.branches[0].states.begin()));
    EXPECT_TRUE(std::equal(plan.branches[m].inputs.begin(),
                           plan.branches[m].inputs.begin() + 2 * p.layout.pinned_steps * p.nu,
                           plan.branches[0].inputs.begin()));
  }
}

// (f)
TEST_P(MultipleShootingTest, LayoutMatchesHorizon) {
  const OcpProblem& p = problem();
  const OcpScene& scene = instance_.scene;
  const int N = p.layout.num_steps;
  const int k = p.layout.pinned_steps;
  const int M = p.layout.num_branches;
  const int nx = p.nx;
  const int nu = p.nu;
  EXPECT_EQ(nx, mpcc_state_dim(GetParam().model));
  EXPECT_EQ(nu, kMpccInputDim);
  EXPECT_EQ(p.num_variables, k * (nx + nu) + M * (N - 2 * k) * (nx + nu));

  std::array<int, kNumConstraintFamilies> rows{};
  int slacks = 0;
  for (int t = 0; t < static_cast<int>(p.constraints.size()); ++t) {
    const ConstraintTerm& term = p.constraints[t];
    bool any_variable = false;
    for (int src : term.sources) any_variable = any_variable || p.variable_id[src] >= 0;
    EXPECT_EQ(nlp().row_of(t, 0) >= 0, any_variable) << term.label << " at stage " << term.stage;
    if (!any_variable) continue;
    rows[static_cast<int>(term.family)] += term.block->num_outputs();
    if (term.soft) {  // one slack per finite bound of a soft row
      for (int r = 0; r < term.block->num_outputs(); ++r) {
        slacks += std::isfinite(term.lower[r]) + std::isfinite(term.upper[r]);
      }
    }
    const bool safety =
        term.family == ConstraintFamily::kChance || term.family == ConstraintFamily::kCollision;
    if (safety) {
      EXPECT_GT(term.stage, k);
      EXPECT_LE(term.stage, p.layout.safety_end());
      EXPECT_TRUE(term.soft);
    }
    if (term.family == ConstraintFamily::kManeuver) {
      EXPECT_EQ(p.layout.state_segment(term.stage), Segment::kBranch);
      EXPECT_TRUE(term.soft);
    }
  }
  EXPECT_EQ(nlp().num_variables(), p.num_variables + slacks);
  EXPECT_EQ(nlp().first_slack(), p.num_variables);
  auto family_rows = [&](ConstraintFamily f) { return rows[static_cast<int>(f)]; };
  const int free_input_stages = k + M * (N - 2 * k);  // u_k..u_{2k-1} once, u_{2k}.. per branch
  EXPECT_EQ(family_rows(ConstraintFamily::kDynamics), free_input_stages * nx);
  EXPECT_EQ(family_rows(ConstraintFamily::kAcceleration), free_input_stages);
  EXPECT_EQ(family_rows(ConstraintFamily::kContouring), 2 * free_input_stages);
  // Safety rows on the controlled stages k+1..2k: three circles per safety
  // object, one follow row per followed object, visibility and yield.
  int follow = 0;
  for (int idx : scene.safety_objects) follow += scene.objects[idx].samples.front().follow;
  EXPECT_EQ(family_rows(ConstraintFamily::kCollision),
            k * 3 * static_cast<int>(scene.safety_objects.size()));
  EXPECT_EQ(family_rows(ConstraintFamily::kChance),
            k * (follow + (scene.visible_until_s ? 1 : 0) + (scene.yield_stop_s ? 1 : 0)));
  // Maneuver rows on the branch stages 2k+1..N: the branch's yield stop,
  // and a follow row for every followed object in the branch's costs.
  int maneuver = 0;
  for (const ManeuverBranch& b : scene.maneuvers) {
    for (int i = 2 * k + 1; i <= N; ++i) {
      maneuver += b.stop_before_s_m ? 1 : 0;
      for (int idx : b.cost_objects) maneuver += scene.objects[idx].samples.front().follow;
    }
  }
  EXPECT_EQ(family_rows(ConstraintFamily::kManeuver), maneuver);
  int total = 0;
  for (int r : rows) total += r;
  EXPECT_EQ(nlp().num_constraints(), total);
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (VehicleModelKind model : {VehicleModelKind::kPointMass, VehicleModelKind::kKinematic,
                                 VehicleModelKind::kLinearKinematic, VehicleModelKind::kDynamic}) {
    for (int branches : {1, 2, 3}) cases.push_back({model, branches});
  }
  cases.push_back({VehicleModelKind::kKinematic, 2, 15, 3});  // another k
  return cases;
}

INSTANTIATE_TEST_SUITE_P(AllModels, MultipleShootingTest, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return case_name(info.param);
                         });

}  // namespace
}  // namespace dtmpc
