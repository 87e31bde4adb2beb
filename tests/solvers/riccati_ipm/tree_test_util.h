#pragma once
// Random tree-structured KKT systems and their dense form, for the tests of
// the Riccati solver (tree_riccati.h) against dense linear algebra.

#include <random>
#include <vector>

#include <Eigen/Dense>

#include "dtmpc/solvers/riccati_ipm/tree_qp.h"

namespace dtmpc::riccati::testing {

/// A scenario tree like the OCP's: a shared chain of `shared` nodes from one
/// root, then `branches` chains of `branch_length[m]` nodes each; every node
/// of dimensions (nu, nx); 0..max_rows general rows per node over random
/// positions of z_n. `root_nx` states at the root (the OCP's root has the
/// model's states; 0 makes a root of controls only).
inline OcpTree random_tree(std::mt19937& rng, int shared, const std::vector<int>& branch_length,
                           int nu, int nx, int max_rows) {
  OcpTree t;
  std::uniform_int_distribution<int> rows(0, max_rows);
  std::vector<int> nodes;
  int last = t.add_node(-1, nu, nx, 0, -1);
  nodes.push_back(last);
  for (int i = 1; i < shared; ++i) {
    last = t.add_node(last, nu, nx, i, -1);
    nodes.push_back(last);
  }
  const int split = last;
  for (size_t m = 0; m < branch_length.size(); ++m) {
    int prev = split;
    for (int i = 0; i < branch_length[m]; ++i) {
      prev = t.add_node(prev, nu, nx, shared + i, static_cast<int>(m));
      nodes.push_back(prev);
    }
  }
  for (int n = 0; n < t.num_nodes(); ++n) {
    const int nz = t.nz(n);
    const int count = rows(rng);
    for (int r = 0; r < count; ++r) {
      std::vector<int> pos;
      for (int p = 0; p < nz; ++p) {
        if (std::uniform_real_distribution<double>(0.0, 1.0)(rng) < 0.4) pos.push_back(p);
      }
      if (pos.empty()) pos.push_back(std::uniform_int_distribution<int>(0, nz - 1)(rng));
      t.add_row(n, false, pos);
    }
  }
  t.finalize();
  return t;
}

/// Fills `qp` with random data. positive_definite: every node block is a
/// Gram matrix (so the reduced Hessian is positive definite for positive
/// shifts); otherwise a random symmetric block of both signs.
template <int NU, int NX>
void fill_random(std::mt19937& rng, bool positive_definite, TreeQp<NU, NX>* qp) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const OcpTree& t = qp->tree();
  for (int n = 0; n < t.num_nodes(); ++n) {
    const int nw = t.nw(n);
    const int nwp = t.nw(t.node(n).parent);
    const int nz = nw + nwp;
    Eigen::MatrixXd G(nz, nz);
    for (int i = 0; i < nz; ++i)
      for (int j = 0; j < nz; ++j) G(i, j) = normal(rng);
    Eigen::MatrixXd H = positive_definite ? Eigen::MatrixXd(0.3 * G.transpose() * G)
                                          : Eigen::MatrixXd(0.5 * (G + G.transpose()));
    auto& b = qp->block(n);
    b.H_cc = H.bottomRightCorner(nw, nw);
    if (nwp > 0) {
      b.H_cp = H.bottomLeftCorner(nw, nwp);
      b.H_pp = H.topLeftCorner(nwp, nwp);
      for (int i = 0; i < b.A.rows(); ++i)
        for (int j = 0; j < b.A.cols(); ++j) b.A(i, j) = 0.5 * normal(rng);
    }
    for (int i = 0; i < b.B.rows(); ++i)
      for (int j = 0; j < b.B.cols(); ++j) b.B(i, j) = 0.5 * normal(rng);
  }
  for (int e = 0; e < t.num_entries(); ++e) qp->entries()[e] = normal(rng);
}

/// Global index of position `pos` of z_n.
inline int z_index(const OcpTree& t, int n, int pos) {
  const int parent = t.node(n).parent;
  const int nwp = t.nw(parent);
  return pos < nwp ? t.node(parent).first_var + pos : t.node(n).first_var + pos - nwp;
}

/// The dense KKT matrix of tree_qp.h, unknowns ordered (w, dyn, rows).
template <int NU, int NX>
Eigen::MatrixXd dense_kkt(const TreeQp<NU, NX>& qp, const std::vector<double>& diag,
                          const std::vector<double>& row_d) {
  const OcpTree& t = qp.tree();
  const int nv = t.num_vars(), nd = t.num_dyn(), nr = t.num_rows();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nv + nd + nr, nv + nd + nr);
  for (int i = 0; i < nv; ++i) K(i, i) += diag[i];
  for (int n = 0; n < t.num_nodes(); ++n) {
    const OcpTree::Node& node = t.node(n);
    const auto& b = qp.block(n);
    const int nw = t.nw(n);
    const int c0 = node.first_var;
    K.block(c0, c0, nw, nw) += b.H_cc;
    if (node.parent >= 0) {
      const int p0 = t.node(node.parent).first_var;
      const int nwp = t.nw(node.parent);
      K.block(c0, p0, nw, nwp) += b.H_cp;
      K.block(p0, c0, nwp, nw) += b.H_cp.transpose();
      K.block(p0, p0, nwp, nwp) += b.H_pp;
      // dyn rows: dx - A dw_p - B du
      K.block(nv + node.first_dyn, p0, node.nx, nwp) -= b.A;
    }
    K.block(nv + node.first_dyn, c0, node.nx, node.nu) -= b.B;
    K.block(nv + node.first_dyn, c0 + node.nu, node.nx, node.nx) +=
        Eigen::MatrixXd::Identity(node.nx, node.nx);
    for (int r = node.first_row; r < node.first_row + node.num_rows; ++r) {
      const OcpTree::Row& row = t.row(r);
      for (int e = row.first_entry; e < row.first_entry + row.num_entries; ++e) {
        K(nv + nd + r, z_index(t, n, t.entry_position(e))) += qp.entries()[e];
      }
      K(nv + nd + r, nv + nd + r) -= row_d[r];
    }
  }
  // Symmetric: copy the constraint rows into the columns.
  K.topRightCorner(nv, nd + nr) = K.bottomLeftCorner(nd + nr, nv).transpose();
  return K;
}

inline Eigen::VectorXd stack(const KktVector& v) {
  Eigen::VectorXd out(v.w.size() + v.dyn.size() + v.rows.size());
  out << v.w, v.dyn, v.rows;
  return out;
}

}  // namespace dtmpc::riccati::testing
