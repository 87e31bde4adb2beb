#pragma once
// The numbers of one linearised KKT system on an OcpTree: per node the
// Hessian blocks, the dynamics Jacobians, and the entries of the general
// rows; sized once from the tree. The OCP view (ocp_tree_view.h) writes into
// it, the Riccati solver (tree_riccati.h) factorizes it, and the interior
// point loop (interior_point.h) uses its products.
//
// The system, over the variables w (all nodes' w_n = (u_n, x_n), node by
// node), the dynamics multipliers lambda (nx per node) and the general-row
// multipliers nu (one per row):
//
//   [ Hbar      J_dyn^T   C^T ] [dw]       [r_w  ]
//   [ J_dyn     0         0   ] [dlambda] = [r_dyn]      (KKT)
//   [ C         0        -D   ] [dnu]      [r_g  ]
//
//   Hbar  = sum_n E_n^T H_n E_n + diag(d),  H_n the symmetric block of node n
//           over z_n = (w_parent, w_n) (blocks H_pp, H_cp, H_cc below),
//           d >= 0 one shift per variable (barrier terms and regularisation),
//   J_dyn rows of node n:  dx_n - A_n dw_parent - B_n du_n   (a root has no A),
//   C     row r of node n: sum_e C_e dz_n[pos_e] over its entries,
//   D     one D_r >= 0 per row (0 only for the equality rows of a root).
//
// Templated on the control and state dimensions: <3, 5> and <3, 7> are the
// fixed-size instantiations for dtmpc's vehicle models (every node of such a
// tree has exactly those dimensions, OcpTree::uniform), <Dynamic, Dynamic>
// takes any tree.

#include <vector>

#include <Eigen/Core>

#include "dtmpc/solvers/riccati_ipm/ocp_tree.h"

namespace dtmpc::riccati {

template <int NU, int NX>
struct TreeDims {
  static constexpr bool kFixed = NU != Eigen::Dynamic && NX != Eigen::Dynamic;
  static constexpr int NW = kFixed ? NU + NX : Eigen::Dynamic;
  using MatWW = Eigen::Matrix<double, NW, NW>;
  using MatXW = Eigen::Matrix<double, NX, NW>;
  using MatXU = Eigen::Matrix<double, NX, NU>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using MatUW = Eigen::Matrix<double, NU, NW>;
  using MatUU = Eigen::Matrix<double, NU, NU>;
  using MatWU = Eigen::Matrix<double, NW, NU>;
  using VecW = Eigen::Matrix<double, NW, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using VecX = Eigen::Matrix<double, NX, 1>;
};

/// The three parts of a vector of the KKT system: w, dynamics rows, general rows.
struct KktVector {
  Eigen::VectorXd w, dyn, rows;
  KktVector() = default;
  explicit KktVector(const OcpTree& tree)
      : w(Eigen::VectorXd::Zero(tree.num_vars())),
        dyn(Eigen::VectorXd::Zero(tree.num_dyn())),
        rows(Eigen::VectorXd::Zero(tree.num_rows())) {}
  void set_zero() {
    w.setZero();
    dyn.setZero();
    rows.setZero();
  }
  /// max |entry| over all three parts.
  double max_abs() const;
};

template <int NU, int NX>
class TreeQp {
 public:
  using Dims = TreeDims<NU, NX>;
  using MatWW = typename Dims::MatWW;
  using MatXW = typename Dims::MatXW;
  using MatXU = typename Dims::MatXU;
  using VecW = typename Dims::VecW;

  struct Block {
    MatWW H_cc;  ///< nw x nw: w_n with w_n
    MatWW H_cp;  ///< nw x nw_parent: w_n with w_parent (the block's w_parent-w_n part is its
                 ///< transpose)
    MatWW H_pp;  ///< nw_parent x nw_parent: w_parent with w_parent, from this node's terms
    MatXW A;     ///< nx x nw_parent
    MatXU B;     ///< nx x nu
  };

  /// Sizes every block from `tree` (finalized; for fixed NU, NX it must be
  /// uniform in them, else std::invalid_argument). Keeps a reference.
  explicit TreeQp(const OcpTree& tree);
  TreeQp(const TreeQp&) = delete;
  TreeQp& operator=(const TreeQp&) = delete;

  const OcpTree& tree() const { return tree_; }
  /// Distinct for every TreeQp made in this process (lets a view that keeps
  /// addresses into one know when it is handed another).
  std::uint64_t id() const { return id_; }
  Block& block(int n) { return blocks_[n]; }
  const Block& block(int n) const { return blocks_[n]; }
  /// General-row Jacobian entries, OcpTree::num_entries() of them.
  double* entries() { return entries_.data(); }
  const double* entries() const { return entries_.data(); }
  /// Zeroes every Hessian block, Jacobian block and row entry.
  void set_zero();

  /// out = K v for the KKT matrix with shifts `diag` (num_vars) and `row_d`
  /// (num_rows). No allocation.
  void multiply(const double* diag, const double* row_d, const KktVector& v, KktVector* out) const;
  /// out_w += J_dyn^T y_dyn + C^T y_rows.
  void add_jacobian_transpose(const double* y_dyn, const double* y_rows, double* out_w) const;
  /// dyn = J_dyn w, rows = C w.
  void jacobian_product(const double* w, double* dyn, double* rows) const;
  /// out_w += Hbar_0 w with the Hessian blocks only (no diag).
  void add_hessian_product(const double* w, double* out_w) const;

 private:
  const OcpTree& tree_;
  std::uint64_t id_ = 0;
  std::vector<Block> blocks_;
  std::vector<double> entries_;
};

extern template class TreeQp<3, 5>;
extern template class TreeQp<3, 7>;
extern template class TreeQp<Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace dtmpc::riccati
