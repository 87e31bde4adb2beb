#pragma once
// The linear solver of the riccati_ipm backend: the KKT system of a TreeQp
// (tree_qp.h) by a Riccati recursion over the tree, in the manner of HPIPM's
// tree_ocp_qp factorization, with the general rows condensed into the node
// blocks and the pivot Cholesky factorizations as the inertia test.
//
// Condensing. A row with D_r > 0 is eliminated, dnu_r = (C_r dz - r_g,r) / D_r:
// its outer product C_r^T C_r / D_r joins node n's block and C_r^T r_g,r / D_r
// its right-hand side. What remains is, per node, the quadratic
//   1/2 z_n^T M_n z_n - g_n^T z_n,   M_n = H_n + diag(d) + sum_r C_r^T C_r / D_r,
// with z_n = (w_parent, u_n, x_n), subject to the dynamics
//   x_n = A_n w_parent + B_n u_n + r_dyn,n.
//
// Backward sweep (leaves -> root). V_n(w_n) = 1/2 w_n^T P_n w_n - p_n^T w_n is
// the cost-to-go of the subtrees below n: the sum, over n's children, of what
// each child's subtree costs at its optimal controls. At node n, add P_n, p_n
// to the w_n part of M_n, g_n and substitute the dynamics:
//   z_n = L_n (w_parent, u_n) + (0, 0, r_dyn),  L_n = [I 0; 0 I; A_n B_n],
//   Q_n = L_n^T M_n L_n,   q_n = L_n^T (g_n - M_n (0, 0, r_dyn)),
// split by (w_parent, u_n). The pivot Q_uu is factorized, Q_uu = L L^T
// (Cholesky; a failure means the reduced Hessian is not positive definite:
// the inertia of (KKT) is wrong and the caller regularises); with
// Y = L^-1 Q_up and y = L^-1 q_u the child adds to its parent (at a split
// node every branch adds its own):
//   P_parent += Q_pp - Y^T Y,     p_parent += q_p - Y^T y.
// A root's Q is Q_uu alone; a root's equality rows (D_r = 0) are kept as
// constraints E u = e and eliminated in its null space (QR of E^T; the
// Cholesky of Z^T Q_uu Z is the test there, a rank-deficient E is reported
// as kSingular: the caller adds delta_c to D).
// Forward sweep (root -> leaves): u_n = L^-T (y - Y w_parent),
// x_n = A_n w_parent + B_n u_n + r_dyn,n; then dnu from the condensed rows and
// the dynamics multipliers from the x_n rows of (KKT), leaves to root:
//   lambda_n = r_w,x_n - (Hbar dw + C^T dnu)_x_n + sum_children (A_c^T lambda_c)_x_n.
//
// Inertia. The pivots are the diagonal blocks of a block LDL^T factorization
// of the reduced Hessian Z^T (Hbar + C^T D^-1 C) Z (Z spans the null space
// of the dynamics and root equality rows), so by Sylvester's law of inertia
// its eigenvalue signs are those of the pivots'. factorize() stops at the
// first pivot that is not positive definite; inertia() completes the
// recursion with eigen-decomposed pivots and counts (tests and diagnostics).
//
// Memory: every block is sized in the constructor; factorize() and solve()
// allocate nothing for fixed NU, NX.

#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>

#include "dtmpc/solvers/riccati_ipm/tree_qp.h"

namespace dtmpc::riccati {

/// Signs of the eigenvalues of the reduced Hessian.
struct Inertia {
  int positive = 0;
  int negative = 0;
  int zero = 0;
  bool operator==(const Inertia&) const = default;
};

enum class FactorStatus {
  kSuccess,     ///< every pivot positive definite: (KKT) has the right inertia
  kIndefinite,  ///< a pivot is not positive definite (node in failed_node())
  kSingular,    ///< a root's equality rows are linearly dependent
  kNotFinite,   ///< NaN or Inf in the data
};

template <int NU, int NX>
class TreeRiccati {
 public:
  using Dims = TreeDims<NU, NX>;
  using Qp = TreeQp<NU, NX>;

  /// Sizes the workspace for `qp`'s tree (keeps a reference to qp).
  explicit TreeRiccati(const Qp& qp);
  /// The blocks of the next factorize() (and of the solves after it) come
  /// from `qp`, a TreeQp of the same tree (else std::invalid_argument); the
  /// last factorization is dropped.
  void set_qp(const Qp& qp);

  /// Factorizes (KKT) for the blocks in qp with shifts diag (num_vars) and
  /// row_d (num_rows, D_r >= 0; D_r = 0 only for a root's equality rows).
  FactorStatus factorize(const double* diag, const double* row_d);
  /// Solves (KKT) sol = rhs with the last successful factorization.
  void solve(const KktVector& rhs, KktVector* sol);
  /// The inertia of the reduced Hessian for these shifts (a full recursion
  /// with eigen-decomposed pivots; allocates).
  Inertia inertia(const double* diag, const double* row_d);
  /// Node whose pivot failed in the last factorize() (-1 if none).
  int failed_node() const { return failed_node_; }
  /// Pivot factorizations of the last factorize() call.
  int pivots_factorized() const { return pivots_; }

 private:
  struct Work {
    typename Dims::MatWW Mcc, Mcp, Mpp;  // condensed blocks (Mpp only during the backward sweep)
    typename Dims::MatWW P;              // cost-to-go of the children
    typename Dims::VecW p;
    typename Dims::MatUU L;   // Cholesky factor of Q_uu (lower)
    typename Dims::MatUW Y;   // L^-1 Q_up
    typename Dims::VecU y;    // L^-1 q_u (solve)
    typename Dims::VecW acc;  // multiplier pass accumulator
    typename Dims::VecW lam;  // sum over children of A_c^T lambda_c
  };
  // Equality-constrained root (dynamic sizes only; allocated when present).
  struct RootEq {
    int node = -1;
    int neq = 0;
    std::vector<int> flagged;  // the root's rows marked as equalities
    std::vector<int> rows;     // those with D_r = 0 in the last factorization
    Eigen::MatrixXd E;         // neq x nu (after substituting the dynamics)
    Eigen::MatrixXd Q_full;    // nu x nu orthogonal: [Y Z]
    Eigen::MatrixXd R;         // neq x neq upper triangular
    Eigen::MatrixXd Quu;       // nu x nu
    Eigen::MatrixXd Lz;        // Cholesky factor of Z^T Quu Z
    Eigen::VectorXd e, a, b, t, nu_eq;
  };

  bool condense(int n, const double* diag, const double* row_d);
  void form_q(int n, typename Dims::MatUU* Quu, typename Dims::MatUW* Qup,
              typename Dims::MatWW* Qpp);
  bool factor_root_equalities(RootEq& re, const double* row_d);
  void solve_root_equalities(RootEq& re, const typename Dims::VecU& qu, const KktVector& rhs,
                             double* u, double* nu_rows);

  const Qp* qp_;
  const OcpTree& tree_;
  std::vector<Work> work_;
  std::vector<int> root_eq_of_;  // per node: index into root_eq_ or -1
  std::vector<RootEq> root_eq_;
  std::vector<double> row_d_;  // D of the last factorization
  std::vector<double> diag_;   // diag of the last factorization
  int failed_node_ = -1;
  int pivots_ = 0;
  bool factorized_ = false;
};

extern template class TreeRiccati<3, 5>;
extern template class TreeRiccati<3, 7>;
extern template class TreeRiccati<Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace dtmpc::riccati
