// The Riccati recursion of tree_riccati.h against dense linear algebra on
// random trees shaped like the OCP's (a shared chain that splits into M = 1..4
// branch chains): the solution satisfies the dense KKT system to 1e-10 and
// equals its dense solution; the inertia of the reduced Hessian that the
// recursion reports equals the eigenvalue signs of the dense reduced
// Hessian; factorize() succeeds exactly when that Hessian is positive
// definite.

#include "dtmpc/solvers/riccati_ipm/tree_riccati.h"

#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "solvers/riccati_ipm/tree_test_util.h"

namespace dtmpc::riccati {
namespace {

constexpr int kDyn = Eigen::Dynamic;

struct Shifts {
  std::vector<double> diag, row_d;
};

Shifts random_shifts(std::mt19937& rng, const OcpTree& t, double diag_lo) {
  std::uniform_real_distribution<double> d(diag_lo, 2.0), rd(0.05, 2.0);
  Shifts s;
  for (int i = 0; i < t.num_vars(); ++i) s.diag.push_back(d(rng));
  for (int r = 0; r < t.num_rows(); ++r) s.row_d.push_back(t.row(r).equality ? 0.0 : rd(rng));
  return s;
}

KktVector random_rhs(std::mt19937& rng, const OcpTree& t) {
  std::normal_distribution<double> normal(0.0, 1.0);
  KktVector v(t);
  for (int i = 0; i < v.w.size(); ++i) v.w[i] = normal(rng);
  for (int i = 0; i < v.dyn.size(); ++i) v.dyn[i] = normal(rng);
  for (int i = 0; i < v.rows.size(); ++i) v.rows[i] = normal(rng);
  return v;
}

/// Solves one random positive definite system with the recursion and
/// compares it with the dense solve.
template <int NU, int NX>
void expect_solve_matches_dense(const OcpTree& tree, std::mt19937& rng) {
  TreeQp<NU, NX> qp(tree);
  testing::fill_random(rng, true, &qp);
  const Shifts s = random_shifts(rng, tree, 0.1);
  TreeRiccati<NU, NX> riccati(qp);
  ASSERT_EQ(riccati.factorize(s.diag.data(), s.row_d.data()), FactorStatus::kSuccess)
      << tree.describe();
  const KktVector rhs = random_rhs(rng, tree);
  KktVector sol(tree);
  riccati.solve(rhs, &sol);
  const Eigen::MatrixXd K = testing::dense_kkt(qp, s.diag, s.row_d);
  const Eigen::VectorXd b = testing::stack(rhs);
  const Eigen::VectorXd x = testing::stack(sol);
  const double scale = std::max(1.0, b.lpNorm<Eigen::Infinity>());
  const double residual = (K * x - b).lpNorm<Eigen::Infinity>();
  EXPECT_LE(residual, 1e-10 * scale) << tree.describe();
  const Eigen::VectorXd dense = K.fullPivLu().solve(b);
  EXPECT_LE((x - dense).lpNorm<Eigen::Infinity>(),
            1e-8 * std::max(1.0, dense.lpNorm<Eigen::Infinity>()))
      << tree.describe();
  // The library's product is the dense matrix's.
  KktVector prod(tree);
  qp.multiply(s.diag.data(), s.row_d.data(), sol, &prod);
  EXPECT_LE((testing::stack(prod) - K * x).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + scale));
}

std::vector<std::vector<int>> branch_shapes(int M) {
  // Equal and unequal branch lengths.
  std::vector<int> equal(M, 4), unequal;
  for (int m = 0; m < M; ++m) unequal.push_back(1 + (3 * m + 2) % 5);
  return {equal, unequal};
}

TEST(TreeRiccati, SolveEqualsDenseKktSolveForOneToFourBranches) {
  std::mt19937 rng(20261);
  for (int M = 1; M <= 4; ++M) {
    for (const std::vector<int>& shape : branch_shapes(M)) {
      for (int shared : {1, 2, 3}) {
        SCOPED_TRACE("M = " + std::to_string(M) + ", shared " + std::to_string(shared));
        const OcpTree t35 = testing::random_tree(rng, shared, shape, 3, 5, 3);
        expect_solve_matches_dense<3, 5>(t35, rng);
        const OcpTree t37 = testing::random_tree(rng, shared, shape, 3, 7, 3);
        expect_solve_matches_dense<3, 7>(t37, rng);
        expect_solve_matches_dense<kDyn, kDyn>(t35, rng);
        // Other dimensions, and a root of controls only.
        const OcpTree small = testing::random_tree(rng, shared, shape, 2, 3, 2);
        expect_solve_matches_dense<kDyn, kDyn>(small, rng);
      }
    }
  }
}

TEST(TreeRiccati, FixedSizesRejectOtherDimensions) {
  std::mt19937 rng(3);
  const OcpTree t = testing::random_tree(rng, 2, {3, 3}, 2, 3, 1);
  EXPECT_THROW((TreeQp<3, 5>(t)), std::invalid_argument);
}

/// The dense reduced Hessian Z^T (Hbar + C^T D^-1 C) Z over the null space of
/// the dynamics (and any equality rows) and its eigenvalue signs.
template <int NU, int NX>
Inertia dense_inertia(const TreeQp<NU, NX>& qp, const Shifts& s) {
  const OcpTree& t = qp.tree();
  const int nv = t.num_vars(), nd = t.num_dyn(), nr = t.num_rows();
  const Eigen::MatrixXd K = testing::dense_kkt(qp, s.diag, s.row_d);
  Eigen::MatrixXd H = K.topLeftCorner(nv, nv);
  std::vector<int> eq;
  for (int r = 0; r < nr; ++r) {
    if (s.row_d[r] > 0.0) {
      const Eigen::VectorXd c = K.block(nv + nd + r, 0, 1, nv).transpose();
      H += c * c.transpose() / s.row_d[r];
    } else {
      eq.push_back(r);
    }
  }
  Eigen::MatrixXd J(nd + static_cast<int>(eq.size()), nv);
  J.topRows(nd) = K.block(nv, 0, nd, nv);
  for (size_t i = 0; i < eq.size(); ++i) J.row(nd + i) = K.block(nv + nd + eq[i], 0, 1, nv);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullV);
  const int rank = static_cast<int>((svd.singularValues().array() > 1e-10).count());
  const Eigen::MatrixXd Z = svd.matrixV().rightCols(nv - rank);
  const Eigen::MatrixXd reduced = Z.transpose() * H * Z;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(reduced);
  Inertia in;
  const Eigen::VectorXd ev = eig.eigenvalues();
  const double scale = std::max(1.0, ev.cwiseAbs().maxCoeff());
  for (int i = 0; i < ev.size(); ++i) {
    if (std::abs(ev[i]) <= 1e-9 * scale) {
      ++in.zero;
    } else if (ev[i] > 0) {
      ++in.positive;
    } else {
      ++in.negative;
    }
  }
  return in;
}

template <int NU, int NX>
void expect_inertia_matches_eigenvalues(const OcpTree& tree, std::mt19937& rng, int* indefinite,
                                        int* definite) {
  TreeQp<NU, NX> qp(tree);
  testing::fill_random(rng, false, &qp);
  // Shifts from 0 up: small shifts leave the random blocks indefinite,
  // larger ones make the reduced Hessian positive definite.
  for (const double shift : {0.0, 0.5, 2.0, 8.0}) {
    Shifts s = random_shifts(rng, tree, 0.0);
    for (double& d : s.diag) d = d * 0.1 + shift;
    TreeRiccati<NU, NX> riccati(qp);
    const Inertia expected = dense_inertia(qp, s);
    const Inertia got = riccati.inertia(s.diag.data(), s.row_d.data());
    EXPECT_EQ(got.positive, expected.positive) << tree.describe() << ", shift " << shift;
    EXPECT_EQ(got.negative, expected.negative) << tree.describe() << ", shift " << shift;
    EXPECT_EQ(got.zero, expected.zero) << tree.describe() << ", shift " << shift;
    const FactorStatus status = riccati.factorize(s.diag.data(), s.row_d.data());
    if (expected.negative == 0 && expected.zero == 0) {
      EXPECT_EQ(status, FactorStatus::kSuccess) << tree.describe() << ", shift " << shift;
      ++*definite;
    } else {
      EXPECT_EQ(status, FactorStatus::kIndefinite) << tree.describe() << ", shift " << shift;
      ++*indefinite;
    }
  }
}

TEST(TreeRiccati, InertiaEqualsTheEigenvaluesOfTheReducedHessian) {
  std::mt19937 rng(7);
  int indefinite = 0, definite = 0;
  for (int M = 1; M <= 4; ++M) {
    for (const std::vector<int>& shape : branch_shapes(M)) {
      const OcpTree t35 = testing::random_tree(rng, 2, shape, 3, 5, 3);
      expect_inertia_matches_eigenvalues<3, 5>(t35, rng, &indefinite, &definite);
      const OcpTree t37 = testing::random_tree(rng, 3, shape, 3, 7, 2);
      expect_inertia_matches_eigenvalues<3, 7>(t37, rng, &indefinite, &definite);
      const OcpTree small = testing::random_tree(rng, 1, shape, 2, 2, 2);
      expect_inertia_matches_eigenvalues<kDyn, kDyn>(small, rng, &indefinite, &definite);
    }
  }
  // Both outcomes occurred (the test is not vacuous).
  EXPECT_GT(indefinite, 10);
  EXPECT_GT(definite, 10);
}

/// A root of controls only with equality rows (the generic NLP as a one-node
/// tree): null-space elimination at the root.
TEST(TreeRiccati, RootEqualityRowsByNullSpace) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    OcpTree t;
    const int n = 6 + trial % 5;
    const int root = t.add_node(-1, n, 0);
    const int neq = 1 + trial % 4;
    for (int r = 0; r < neq + 2; ++r) {
      std::vector<int> pos;
      for (int p = 0; p < n; ++p) {
        if ((p + r) % 3 != 0 || r < neq) pos.push_back(p);
      }
      t.add_row(root, r < neq, pos);
    }
    const int child = t.add_node(root, 2, 3);
    t.add_row(child, false, {0, 2, n + 1});
    t.finalize();
    TreeQp<kDyn, kDyn> qp(t);
    testing::fill_random(rng, trial % 2 == 0, &qp);
    Shifts s = random_shifts(rng, t, 0.1);
    TreeRiccati<kDyn, kDyn> riccati(qp);
    const Inertia expected = dense_inertia(qp, s);
    const Inertia got = riccati.inertia(s.diag.data(), s.row_d.data());
    EXPECT_EQ(got, expected) << "trial " << trial;
    const FactorStatus status = riccati.factorize(s.diag.data(), s.row_d.data());
    if (expected.negative > 0) {
      EXPECT_EQ(status, FactorStatus::kIndefinite) << trial;
      continue;
    }
    ASSERT_EQ(status, FactorStatus::kSuccess) << trial;
    const KktVector rhs = random_rhs(rng, t);
    KktVector sol(t);
    riccati.solve(rhs, &sol);
    const Eigen::MatrixXd K = testing::dense_kkt(qp, s.diag, s.row_d);
    const Eigen::VectorXd b = testing::stack(rhs);
    EXPECT_LE((K * testing::stack(sol) - b).lpNorm<Eigen::Infinity>(),
              1e-10 * std::max(1.0, b.lpNorm<Eigen::Infinity>()))
        << "trial " << trial;
  }
}

TEST(TreeRiccati, DependentRootEqualitiesAreSingular) {
  OcpTree t;
  const int root = t.add_node(-1, 3, 0);
  t.add_row(root, true, {0, 1});
  t.add_row(root, true, {0, 1});
  t.finalize();
  TreeQp<kDyn, kDyn> qp(t);
  qp.block(0).H_cc.setIdentity();
  qp.entries()[0] = 1.0;
  qp.entries()[1] = 2.0;
  qp.entries()[2] = 2.0;
  qp.entries()[3] = 4.0;  // the second row is twice the first
  const std::vector<double> diag(3, 0.0), row_d(2, 0.0);
  TreeRiccati<kDyn, kDyn> riccati(qp);
  EXPECT_EQ(riccati.factorize(diag.data(), row_d.data()), FactorStatus::kSingular);
  // A dual regularisation D > 0 (Ipopt's delta_c) condenses them instead.
  const std::vector<double> reg(2, 1e-8);
  EXPECT_EQ(riccati.factorize(diag.data(), reg.data()), FactorStatus::kSuccess);
}

TEST(TreeRiccati, NonFiniteDataIsReportedNotFactorized) {
  std::mt19937 rng(5);
  const OcpTree t = testing::random_tree(rng, 2, {3, 2}, 3, 5, 1);
  TreeQp<3, 5> qp(t);
  testing::fill_random(rng, true, &qp);
  qp.block(3).H_cc(1, 1) = std::nan("");
  const Shifts s = random_shifts(rng, t, 0.1);
  TreeRiccati<3, 5> riccati(qp);
  EXPECT_EQ(riccati.factorize(s.diag.data(), s.row_d.data()), FactorStatus::kNotFinite);
}

TEST(OcpTree, DefectsAreNamed) {
  OcpTree t;
  const int root = t.add_node(-1, 2, 2);
  EXPECT_THROW(t.add_node(5, 1, 1), std::invalid_argument);
  EXPECT_THROW(t.add_row(root, false, {0, 7}), std::invalid_argument);
  EXPECT_THROW(t.add_row(root, false, {1, 1}), std::invalid_argument);
  const int child = t.add_node(root, 2, 2);
  t.add_row(child, true, {0});
  try {
    t.finalize();
    FAIL() << "an equality row below the root was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("roots only"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dtmpc::riccati
