// The OCP view of riccati_ipm (ocp_tree_view.h) against the sparse
// multiple-shooting transcription it is built from: the tree has the shape
// of the horizon layout, and at a random point the view's objective,
// gradient, row values, Jacobian products and Hessian products equal the
// transcription's (which evaluates the same blocks through the sparse Nlp
// interface).

#include "dtmpc/solvers/riccati_ipm/ocp_tree_view.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/ocp/multiple_shooting.h"

#include "ocp/ocp_test_util.h"

namespace dtmpc {
namespace {

/// Every kind of term (tests/ocp/ocp_test_util.h rich_scene): obstacles in
/// J_coll and g_crc, a lead in g_chn, a yield stop, a visibility limit and a
/// branch's own stop row, on a curved route. The problem refers to the scene.
struct Instance {
  OcpOptions options;
  OcpScene scene;
  OcpProblem problem;
  Instance(VehicleModelKind model, int N, int M, double speed = 8.0) {
    options.num_steps = N;
    scene = testing::rich_scene(options, M, 5.0);
    const Plan guess = testing::route_guess(model, options, *scene.route, M, 5.0, 0.3, speed);
    problem = build_ocp_problem(model, options, scene, testing::initial_state_of(guess), guess);
  }
};

template <int NU, int NX>
void expect_view_evaluates_the_transcription(VehicleModelKind model, int N, int M) {
  SCOPED_TRACE("N = " + std::to_string(N) + ", M = " + std::to_string(M));
  const Instance inst(model, N, M);
  const OcpProblem& p = inst.problem;
  MultipleShootingNlp nlp(p);
  riccati::OcpTreeView<NU, NX> view(nlp);
  const riccati::OcpTree& tree = view.tree();
  const int k = p.layout.pinned_steps;
  // Shape: k shared nodes (support points k+1..2k), M branch chains of N - 2k.
  EXPECT_EQ(tree.num_nodes(), k + M * (N - 2 * k));
  int roots = 0, splits = 0;
  for (const riccati::OcpTree::Node& node : tree.nodes()) {
    roots += node.parent < 0;
    splits += node.children.size() > 1;
    EXPECT_EQ(node.nu, p.nu);
    EXPECT_EQ(node.nx, p.nx);
  }
  EXPECT_EQ(roots, 1);
  EXPECT_EQ(splits, M > 1 ? 1 : 0);
  EXPECT_EQ(tree.num_vars() + view.num_attached(), nlp.num_variables());
  EXPECT_EQ(tree.num_dyn() + tree.num_rows(), nlp.num_constraints());

  std::mt19937 rng(42);
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  std::vector<double> x(n);
  nlp.get_initial_guess(x.data());
  for (int i = 0; i < p.num_variables; ++i) x[i] += 0.02 * normal(rng);
  for (int i = p.num_variables; i < n; ++i) x[i] = 1e-3 * (1.0 + std::abs(normal(rng)));
  std::vector<double> lambda(m);
  for (double& l : lambda) l = normal(rng);
  const double sigma = 0.7;

  // The transcription's numbers.
  double f_ms = 0.0;
  std::vector<double> grad_ms(n), g_ms(m), jac(nlp.jacobian_pattern().nnz()),
      hess(nlp.hessian_pattern().nnz());
  ASSERT_TRUE(nlp.eval_f(x.data(), &f_ms)) << f_ms;
  ASSERT_TRUE(nlp.eval_grad_f(x.data(), grad_ms.data()));
  ASSERT_TRUE(nlp.eval_g(x.data(), g_ms.data()));
  ASSERT_TRUE(nlp.eval_jacobian(x.data(), jac.data()));
  ASSERT_TRUE(nlp.eval_hessian(x.data(), sigma, lambda.data(), hess.data()));

  // The view's, at the same point in tree order.
  const int nv = tree.num_vars(), na = view.num_attached();
  std::vector<double> xt(nv + na);
  for (int i = 0; i < nv + na; ++i) xt[i] = x[view.nlp_variable(i)];
  std::vector<double> y_dyn(tree.num_dyn()), y_rows(tree.num_rows());
  for (int r = 0; r < m; ++r) {
    (view.nlp_row_is_dynamics(r) ? y_dyn : y_rows)[view.nlp_row_index(r)] = lambda[r];
  }
  riccati::TreeQp<NU, NX> qp(tree);
  double f_view = 0.0;
  std::vector<double> grad_view(nv + na), dyn(tree.num_dyn()), rows(tree.num_rows());
  ASSERT_TRUE(view.eval_all(xt.data(), sigma, y_dyn.data(), y_rows.data(), &f_view,
                            grad_view.data(), dyn.data(), rows.data(), &qp));
  EXPECT_NEAR(f_view, f_ms, 1e-10 * std::max(1.0, std::abs(f_ms)));
  for (int i = 0; i < nv + na; ++i) {
    const double g = grad_ms[view.nlp_variable(i)];
    EXPECT_NEAR(grad_view[i], g, 1e-10 * std::max(1.0, std::abs(g))) << "gradient " << i;
  }
  // Row values (the transcription's include the slacks).
  std::vector<double> rows_att = rows;
  for (int a = 0; a < na; ++a) rows_att[view.attached_row(a)] += view.attached_sign(a) * xt[nv + a];
  auto tree_value = [&](const std::vector<double>& d, const std::vector<double>& g, int r) {
    return view.nlp_row_is_dynamics(r) ? d[view.nlp_row_index(r)] : g[view.nlp_row_index(r)];
  };
  for (int r = 0; r < m; ++r) {
    EXPECT_NEAR(tree_value(dyn, rows_att, r), g_ms[r], 1e-10 * std::max(1.0, std::abs(g_ms[r])))
        << "row " << r;
  }
  // J v and J^T y, H v for random v, y.
  std::vector<double> v(n), vt(nv + na);
  for (double& e : v) e = normal(rng);
  for (int i = 0; i < nv + na; ++i) vt[i] = v[view.nlp_variable(i)];
  std::vector<double> jv_ms(m, 0.0);
  const SparsityPattern& jp = nlp.jacobian_pattern();
  for (int e = 0; e < jp.nnz(); ++e) jv_ms[jp.rows[e]] += jac[e] * v[jp.cols[e]];
  std::vector<double> jv_dyn(tree.num_dyn()), jv_rows(tree.num_rows());
  qp.jacobian_product(vt.data(), jv_dyn.data(), jv_rows.data());
  for (int a = 0; a < na; ++a) jv_rows[view.attached_row(a)] += view.attached_sign(a) * vt[nv + a];
  // J^T lambda in both orders (the view's y are lambda mapped by the view).
  std::vector<double> jty_ms(n, 0.0), jty_view(nv + na, 0.0);
  for (int e = 0; e < jp.nnz(); ++e) jty_ms[jp.cols[e]] += jac[e] * lambda[jp.rows[e]];
  qp.add_jacobian_transpose(y_dyn.data(), y_rows.data(), jty_view.data());
  for (int a = 0; a < na; ++a)
    jty_view[nv + a] += view.attached_sign(a) * y_rows[view.attached_row(a)];
  for (int i = 0; i < nv + na; ++i) {
    const double e = jty_ms[view.nlp_variable(i)];
    EXPECT_NEAR(jty_view[i], e, 1e-9 * std::max(1.0, std::abs(e))) << "J^T y " << i;
  }
  for (int r = 0; r < m; ++r) {
    EXPECT_NEAR(tree_value(jv_dyn, jv_rows, r), jv_ms[r], 1e-9 * std::max(1.0, std::abs(jv_ms[r])))
        << "J v, row " << r;
  }
  std::vector<double> hv_ms(n, 0.0), hv_view(nv + na, 0.0);
  const SparsityPattern& hp = nlp.hessian_pattern();
  for (int e = 0; e < hp.nnz(); ++e) {
    hv_ms[hp.rows[e]] += hess[e] * v[hp.cols[e]];
    if (hp.rows[e] != hp.cols[e]) hv_ms[hp.cols[e]] += hess[e] * v[hp.rows[e]];
  }
  qp.add_hessian_product(vt.data(), hv_view.data());
  for (int i = 0; i < nv + na; ++i) {
    const double e = hv_ms[view.nlp_variable(i)];
    EXPECT_NEAR(hv_view[i], e, 1e-9 * std::max(1.0, std::abs(e))) << "H v " << i;
  }
}

TEST(OcpTreeView, KinematicOneToFourBranches) {
  for (int M = 1; M <= 4; ++M) {
    expect_view_evaluates_the_transcription<3, 5>(VehicleModelKind::kKinematic, 20, M);
  }
  expect_view_evaluates_the_transcription<Eigen::Dynamic, Eigen::Dynamic>(
      VehicleModelKind::kKinematic, 16, 2);
}

TEST(OcpTreeView, OtherModels) {
  expect_view_evaluates_the_transcription<3, 7>(VehicleModelKind::kDynamic, 16, 2);
  expect_view_evaluates_the_transcription<3, 5>(VehicleModelKind::kPointMass, 16, 2);
  expect_view_evaluates_the_transcription<3, 5>(VehicleModelKind::kLinearKinematic, 16, 3);
}

/// A view rebound to a problem of the same structure evaluates what a view
/// built for that problem evaluates; one of another structure is refused.
TEST(OcpTreeView, RebindToTheSameStructureEqualsAFreshView) {
  auto first = std::make_unique<Instance>(VehicleModelKind::kKinematic, 20, 2, 8.0);
  MultipleShootingNlp nlp_a(first->problem);
  riccati::OcpTreeView<3, 5> view(nlp_a);
  first.reset();  // the first problem is gone, as at the next replan
  const Instance second(VehicleModelKind::kKinematic, 20, 2, 9.5);
  MultipleShootingNlp nlp_b(second.problem);
  ASSERT_TRUE(view.rebind(nlp_b));
  riccati::OcpTreeView<3, 5> fresh(nlp_b);
  const riccati::OcpTree& t = fresh.tree();
  const int n = t.num_vars() + fresh.num_attached();
  std::vector<double> x0(n), x1(n);
  view.initial_point(x0.data());
  fresh.initial_point(x1.data());
  EXPECT_EQ(x0, x1);
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> y_dyn(t.num_dyn()), y_rows(t.num_rows());
  for (double& v : y_dyn) v = normal(rng);
  for (double& v : y_rows) v = normal(rng);
  riccati::TreeQp<3, 5> qa(t), qb(t);
  double fa = 0.0, fb = 0.0;
  std::vector<double> ga(n), gb(n), da(t.num_dyn()), db(t.num_dyn()), ra(t.num_rows()),
      rb(t.num_rows());
  ASSERT_TRUE(view.eval_all(x0.data(), 0.5, y_dyn.data(), y_rows.data(), &fa, ga.data(), da.data(),
                            ra.data(), &qa));
  ASSERT_TRUE(fresh.eval_all(x0.data(), 0.5, y_dyn.data(), y_rows.data(), &fb, gb.data(), db.data(),
                             rb.data(), &qb));
  EXPECT_EQ(fa, fb);
  EXPECT_EQ(ga, gb);
  EXPECT_EQ(da, db);
  EXPECT_EQ(ra, rb);
  for (int k = 0; k < t.num_nodes(); ++k) {
    EXPECT_EQ(qa.block(k).H_cc, qb.block(k).H_cc) << k;
    EXPECT_EQ(qa.block(k).H_cp, qb.block(k).H_cp) << k;
    EXPECT_EQ(qa.block(k).A, qb.block(k).A) << k;
    EXPECT_EQ(qa.block(k).B, qb.block(k).B) << k;
  }
  for (int e = 0; e < t.num_entries(); ++e) EXPECT_EQ(qa.entries()[e], qb.entries()[e]) << e;
  // Another structure: more branches, or a longer horizon.
  const Instance three(VehicleModelKind::kKinematic, 20, 3);
  MultipleShootingNlp nlp_c(three.problem);
  EXPECT_FALSE(view.rebind(nlp_c));
  const Instance longer(VehicleModelKind::kKinematic, 24, 2);
  MultipleShootingNlp nlp_d(longer.problem);
  EXPECT_FALSE(view.rebind(nlp_d));
}

TEST(OcpTreeView, FixedSizesOfAnotherModelAreRefused) {
  const Instance inst(VehicleModelKind::kDynamic, 12, 2);
  MultipleShootingNlp nlp(inst.problem);
  EXPECT_THROW((riccati::OcpTreeView<3, 5>(nlp)), std::invalid_argument);
}

}  // namespace
}  // namespace dtmpc
