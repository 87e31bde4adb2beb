#include "dtmpc/solvers/riccati_ipm/tree_riccati.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace dtmpc::riccati {
namespace {

// Small dense kernels on the pivot blocks (N = the compile-time size or
// Eigen::Dynamic): written out, so that the fixed sizes unroll.

/// A = L L^T in place (L in the lower triangle) for the n x n matrix A;
/// false when a pivot is not positive (or not finite): A is not positive
/// definite.
template <int N, class M>
bool cholesky_in_place(M& A, int n_rt) {
  const int n = N == Eigen::Dynamic ? n_rt : N;
  for (int j = 0; j < n; ++j) {
    double d = A(j, j);
    for (int k = 0; k < j; ++k) d -= A(j, k) * A(j, k);
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    d = std::sqrt(d);
    A(j, j) = d;
    const double inv = 1.0 / d;
    for (int i = j + 1; i < n; ++i) {
      double v = A(i, j);
      for (int k = 0; k < j; ++k) v -= A(i, k) * A(j, k);
      A(i, j) = v * inv;
    }
  }
  return true;
}

/// B = L^-1 B (forward substitution, L lower triangular n x n, B n x m).
template <int N, class L, class B>
void forward_substitute(const L& l, int n_rt, B& b) {
  const int n = N == Eigen::Dynamic ? n_rt : N;
  for (int c = 0; c < b.cols(); ++c) {
    for (int i = 0; i < n; ++i) {
      double v = b(i, c);
      for (int k = 0; k < i; ++k) v -= l(i, k) * b(k, c);
      b(i, c) = v / l(i, i);
    }
  }
}

/// B = L^-T B (backward substitution with the transpose of L).
template <int N, class L, class B>
void backward_substitute_transposed(const L& l, int n_rt, B& b) {
  const int n = N == Eigen::Dynamic ? n_rt : N;
  for (int c = 0; c < b.cols(); ++c) {
    for (int i = n - 1; i >= 0; --i) {
      double v = b(i, c);
      for (int k = i + 1; k < n; ++k) v -= l(k, i) * b(k, c);
      b(i, c) = v / l(i, i);
    }
  }
}

}  // namespace

template <int NU, int NX>
TreeRiccati<NU, NX>::TreeRiccati(const Qp& qp) : qp_(&qp), tree_(qp.tree()) {
  const int N = tree_.num_nodes();
  work_.resize(N);
  root_eq_of_.assign(N, -1);
  for (int n = 0; n < N; ++n) {
    const OcpTree::Node& node = tree_.node(n);
    const int nw = node.nu + node.nx;
    const int nwp = tree_.nw(node.parent);
    Work& w = work_[n];
    if constexpr (!Dims::kFixed) {
      w.Mcc.resize(nw, nw);
      w.Mcp.resize(nw, nwp);
      w.Mpp.resize(nwp, nwp);
      w.P.resize(nw, nw);
      w.p.resize(nw);
      w.L.resize(node.nu, node.nu);
      w.Y.resize(node.nu, nwp);
      w.y.resize(node.nu);
      w.acc.resize(nw);
      w.lam.resize(nw);
    } else {
      (void)nw;
      (void)nwp;
    }
    w.Mcc.setZero();
    w.Mcp.setZero();
    w.Mpp.setZero();
    w.P.setZero();
    w.p.setZero();
    w.L.setZero();
    w.Y.setZero();
    w.y.setZero();
    w.acc.setZero();
    w.lam.setZero();
    // Roots with equality rows get their null-space workspace.
    if (node.parent < 0) {
      RootEq re;
      re.node = n;
      for (int r = node.first_row; r < node.first_row + node.num_rows; ++r) {
        if (tree_.row(r).equality) re.flagged.push_back(r);
      }
      if (!re.flagged.empty()) {
        root_eq_of_[n] = static_cast<int>(root_eq_.size());
        root_eq_.push_back(std::move(re));
      }
    }
  }
  row_d_.assign(tree_.num_rows(), 0.0);
  diag_.assign(tree_.num_vars(), 0.0);
}

template <int NU, int NX>
void TreeRiccati<NU, NX>::set_qp(const Qp& qp) {
  if (&qp.tree() != &tree_) throw std::invalid_argument("TreeRiccati::set_qp: another tree");
  if (&qp == qp_) return;
  qp_ = &qp;
  factorized_ = false;
}

template <int NU, int NX>
bool TreeRiccati<NU, NX>::condense(int n, const double* diag, const double* row_d) {
  const OcpTree::Node& node = tree_.node(n);
  const typename Qp::Block& b = qp_->block(n);
  Work& w = work_[n];
  const int nw = node.nu + node.nx;
  const int nwp = tree_.nw(node.parent);
  w.Mcc = b.H_cc;
  w.Mcc += w.P;
  for (int i = 0; i < nw; ++i) w.Mcc(i, i) += diag[node.first_var + i];
  if (node.parent >= 0) {
    w.Mcp = b.H_cp;
    w.Mpp = b.H_pp;
  }
  const double* entries = qp_->entries();
  for (int r = node.first_row; r < node.first_row + node.num_rows; ++r) {
    const double d = row_d[r];
    if (d == 0.0) continue;  // a root's equality row (null space, below)
    const OcpTree::Row& row = tree_.row(r);
    const double inv = 1.0 / d;
    const int e0 = row.first_entry, e1 = row.first_entry + row.num_entries;
    for (int e = e0; e < e1; ++e) {
      const int pi = tree_.entry_position(e);
      const double vi = entries[e] * inv;
      if (vi == 0.0) continue;
      for (int f = e0; f < e1; ++f) {
        const int pj = tree_.entry_position(f);
        const double v = vi * entries[f];
        if (pi >= nwp) {
          if (pj >= nwp) {
            w.Mcc(pi - nwp, pj - nwp) += v;
          } else {
            w.Mcp(pi - nwp, pj) += v;
          }
        } else if (pj < nwp) {
          w.Mpp(pi, pj) += v;
        }
      }
    }
  }
  return w.Mcc.allFinite() && (node.parent < 0 || (w.Mcp.allFinite() && w.Mpp.allFinite()));
}

template <int NU, int NX>
void TreeRiccati<NU, NX>::form_q(int n, typename Dims::MatUU* Quu, typename Dims::MatUW* Qup,
                                 typename Dims::MatWW* Qpp) {
  const OcpTree::Node& node = tree_.node(n);
  const typename Qp::Block& b = qp_->block(n);
  Work& w = work_[n];
  const int nu = node.nu, nx = node.nx;
  if constexpr (!Dims::kFixed) {
    const int nwp = tree_.nw(node.parent);
    Quu->resize(nu, nu);
    Qup->resize(nu, nwp);
    Qpp->resize(nwp, nwp);
  }
  const auto Muu = w.Mcc.template topLeftCorner<NU, NU>(nu, nu);
  const auto Mux = w.Mcc.template topRightCorner<NU, NX>(nu, nx);
  const auto Mxx = w.Mcc.template bottomRightCorner<NX, NX>(nx, nx);
  typename Dims::MatXU T2;
  typename Dims::MatUU MuxB;
  if constexpr (!Dims::kFixed) {
    T2.resize(nx, nu);
    MuxB.resize(nu, nu);
  }
  T2.noalias() = Mxx.lazyProduct(b.B);
  MuxB.noalias() = Mux.lazyProduct(b.B);
  *Quu = Muu;
  *Quu += MuxB;
  *Quu += MuxB.transpose();
  Quu->noalias() += b.B.transpose().lazyProduct(T2);
  if (node.parent < 0) return;
  const int nwp = tree_.nw(node.parent);
  const auto Mup = w.Mcp.template topRows<NU>(nu);
  const auto Mxp = w.Mcp.template bottomRows<NX>(nx);
  typename Dims::MatXW T1;
  typename Dims::MatWW MpxA;
  if constexpr (!Dims::kFixed) {
    T1.resize(nx, nwp);
    MpxA.resize(nwp, nwp);
  }
  T1.noalias() = Mxx.lazyProduct(b.A);
  MpxA.noalias() = Mxp.transpose().lazyProduct(b.A);
  *Qpp = w.Mpp;
  *Qpp += MpxA;
  *Qpp += MpxA.transpose();
  Qpp->noalias() += b.A.transpose().lazyProduct(T1);
  T1 += Mxp;
  *Qup = Mup;
  Qup->noalias() += Mux.lazyProduct(b.A);
  Qup->noalias() += b.B.transpose().lazyProduct(T1);
}

template <int NU, int NX>
bool TreeRiccati<NU, NX>::factor_root_equalities(RootEq& re, const double* row_d) {
  const int n = re.node;
  const OcpTree::Node& node = tree_.node(n);
  const typename Qp::Block& b = qp_->block(n);
  const int nu = node.nu;
  // The rows of this factorization that stay equalities (D_r = 0).
  re.rows.clear();
  for (int r : re.flagged) {
    if (row_d[r] == 0.0) re.rows.push_back(r);
  }
  const std::vector<int>& eq = re.rows;
  re.neq = static_cast<int>(eq.size());
  re.E.setZero(re.neq, nu);
  const double* entries = qp_->entries();
  for (int i = 0; i < re.neq; ++i) {
    const OcpTree::Row& row = tree_.row(eq[i]);
    for (int e = row.first_entry; e < row.first_entry + row.num_entries; ++e) {
      const int pos = tree_.entry_position(e);
      if (pos < nu) {
        re.E(i, pos) += entries[e];
      } else {
        re.E.row(i) += entries[e] * b.B.row(pos - nu);
      }
    }
  }
  re.nu_eq.setZero(re.neq);
  if (re.neq > nu) return false;
  if (re.neq == 0) {
    re.Q_full = Eigen::MatrixXd::Identity(nu, nu);
    re.R.resize(0, 0);
    return true;
  }
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(re.E.transpose());
  re.Q_full = qr.householderQ() * Eigen::MatrixXd::Identity(nu, nu);
  re.R = qr.matrixQR().topRows(re.neq).template triangularView<Eigen::Upper>();
  double rmax = 0.0, rmin = std::abs(re.R(0, 0));
  for (int i = 0; i < re.neq; ++i) {
    rmax = std::max(rmax, std::abs(re.R(i, i)));
    rmin = std::min(rmin, std::abs(re.R(i, i)));
  }
  return rmin > 1e-10 * std::max(1.0, rmax);
}

template <int NU, int NX>
FactorStatus TreeRiccati<NU, NX>::factorize(const double* diag, const double* row_d) {
  factorized_ = false;
  failed_node_ = -1;
  pivots_ = 0;
  std::copy(row_d, row_d + tree_.num_rows(), row_d_.begin());
  std::copy(diag, diag + tree_.num_vars(), diag_.begin());
  for (Work& w : work_) w.P.setZero();
  typename Dims::MatUU Quu;
  typename Dims::MatUW Qup;
  typename Dims::MatWW Qpp;
  for (int n = tree_.num_nodes() - 1; n >= 0; --n) {
    const OcpTree::Node& node = tree_.node(n);
    Work& w = work_[n];
    for (int r = node.first_row; r < node.first_row + node.num_rows; ++r) {
      if (row_d[r] == 0.0 && !(node.parent < 0 && tree_.row(r).equality)) {
        failed_node_ = n;
        return FactorStatus::kSingular;  // a zero D outside a root's equality rows
      }
      if (!(row_d[r] >= 0.0) || !std::isfinite(row_d[r])) return FactorStatus::kNotFinite;
    }
    if (!condense(n, diag, row_d)) {
      failed_node_ = n;
      return FactorStatus::kNotFinite;
    }
    const int nu = node.nu;
    form_q(n, &Quu, &Qup, &Qpp);  // sized to the node and its parent
    if (!Quu.allFinite() || (node.parent >= 0 && !(Qup.allFinite() && Qpp.allFinite()))) {
      failed_node_ = n;
      return FactorStatus::kNotFinite;
    }
    ++pivots_;
    if (node.parent < 0 && root_eq_of_[n] >= 0) {
      RootEq& re = root_eq_[root_eq_of_[n]];
      re.Quu = Quu;
      if (!factor_root_equalities(re, row_d)) {
        failed_node_ = n;
        return FactorStatus::kSingular;
      }
      const int nfree = nu - re.neq;
      const Eigen::MatrixXd Z = re.Q_full.rightCols(nfree);
      const Eigen::MatrixXd reduced = Z.transpose() * re.Quu * Z;
      Eigen::LLT<Eigen::MatrixXd> llt(reduced);
      if (llt.info() != Eigen::Success) {
        failed_node_ = n;
        return FactorStatus::kIndefinite;
      }
      re.Lz = llt.matrixL();
      continue;
    }
    w.L = Quu;
    if (!cholesky_in_place<NU>(w.L, nu)) {
      failed_node_ = n;
      return FactorStatus::kIndefinite;
    }
    if (node.parent < 0) continue;
    w.Y = Qup;
    forward_substitute<NU>(w.L, nu, w.Y);
    Work& parent = work_[node.parent];
    parent.P += Qpp;
    parent.P.noalias() -= w.Y.transpose().lazyProduct(w.Y);
  }
  factorized_ = true;
  return FactorStatus::kSuccess;
}

template <int NU, int NX>
void TreeRiccati<NU, NX>::solve_root_equalities(RootEq& re, const typename Dims::VecU& qu,
                                                const KktVector& rhs, double* u, double* nu_rows) {
  const int n = re.node;
  const OcpTree::Node& node = tree_.node(n);
  const int nu = node.nu;
  const double* entries = qp_->entries();
  re.e.setZero(re.neq);
  for (int i = 0; i < re.neq; ++i) {
    const int r = re.rows[i];
    const OcpTree::Row& row = tree_.row(r);
    double s = rhs.rows[r];
    for (int e = row.first_entry; e < row.first_entry + row.num_entries; ++e) {
      const int pos = tree_.entry_position(e);
      if (pos >= nu) s -= entries[e] * rhs.dyn[node.first_dyn + pos - nu];
    }
    re.e[i] = s;
  }
  const int nfree = nu - re.neq;
  const Eigen::Map<const Eigen::VectorXd> q(qu.data(), nu);
  // E = R^T Y^T: E u = R^T a with a = Y^T u.
  re.a = re.R.transpose().template triangularView<Eigen::Lower>().solve(re.e);
  Eigen::VectorXd uu = re.Q_full.leftCols(re.neq) * re.a;
  if (nfree > 0) {
    const Eigen::MatrixXd Z = re.Q_full.rightCols(nfree);
    re.b = Z.transpose() * (q - re.Quu * uu);
    re.Lz.template triangularView<Eigen::Lower>().solveInPlace(re.b);
    re.Lz.transpose().template triangularView<Eigen::Upper>().solveInPlace(re.b);
    uu += Z * re.b;
  }
  re.t = re.Q_full.leftCols(re.neq).transpose() * (q - re.Quu * uu);
  re.nu_eq = re.R.template triangularView<Eigen::Upper>().solve(re.t);
  for (int i = 0; i < nu; ++i) u[i] = uu[i];
  for (int i = 0; i < re.neq; ++i) nu_rows[re.rows[i]] = re.nu_eq[i];
}

template <int NU, int NX>
void TreeRiccati<NU, NX>::solve(const KktVector& rhs, KktVector* sol) {
  using VecW = typename Dims::VecW;
  using VecU = typename Dims::VecU;
  using VecX = typename Dims::VecX;
  const double* entries = qp_->entries();
  const int N = tree_.num_nodes();
  for (Work& w : work_) w.p.setZero();
  VecW g, gp;
  VecU qu, eu;
  VecX ex, r;
  // Backward sweep: the vector parts of the cost-to-go.
  for (int n = N - 1; n >= 0; --n) {
    const OcpTree::Node& node = tree_.node(n);
    const typename Qp::Block& b = qp_->block(n);
    Work& w = work_[n];
    const int nu = node.nu, nx = node.nx, nw = nu + nx;
    const int nwp = tree_.nw(node.parent);
    if constexpr (!Dims::kFixed) {
      g.resize(nw);
      gp.resize(nwp);
      qu.resize(nu);
      eu.resize(nu);
      ex.resize(nx);
      r.resize(nx);
    }
    g = Eigen::Map<const VecW>(rhs.w.data() + node.first_var, nw);
    g += w.p;
    gp.setZero();
    for (int row = node.first_row; row < node.first_row + node.num_rows; ++row) {
      const double d = row_d_[row];
      if (d == 0.0) continue;
      const OcpTree::Row& rw = tree_.row(row);
      const double coef = rhs.rows[row] / d;
      for (int e = rw.first_entry; e < rw.first_entry + rw.num_entries; ++e) {
        const int pos = tree_.entry_position(e);
        if (pos >= nwp) {
          g[pos - nwp] += entries[e] * coef;
        } else {
          gp[pos] += entries[e] * coef;
        }
      }
    }
    r = Eigen::Map<const VecX>(rhs.dyn.data() + node.first_dyn, nx);
    eu = g.template head<NU>(nu);
    eu.noalias() -= w.Mcc.template topRightCorner<NU, NX>(nu, nx).lazyProduct(r);
    ex = g.template segment<NX>(nu, nx);
    ex.noalias() -= w.Mcc.template bottomRightCorner<NX, NX>(nx, nx).lazyProduct(r);
    qu = eu;
    qu.noalias() += b.B.transpose().lazyProduct(ex);
    if (node.parent < 0) {
      if (root_eq_of_[n] >= 0) {
        solve_root_equalities(root_eq_[root_eq_of_[n]], qu, rhs, w.y.data(), sol->rows.data());
      } else {
        w.y = qu;
        forward_substitute<NU>(w.L, nu, w.y);
      }
      continue;
    }
    gp.noalias() -= w.Mcp.template bottomRows<NX>(nx).transpose().lazyProduct(r);
    gp.noalias() += b.A.transpose().lazyProduct(ex);
    w.y = qu;
    forward_substitute<NU>(w.L, nu, w.y);
    gp.noalias() -= w.Y.transpose().lazyProduct(w.y);
    work_[node.parent].p += gp;
  }
  // Forward sweep: controls and states.
  for (int n = 0; n < N; ++n) {
    const OcpTree::Node& node = tree_.node(n);
    const typename Qp::Block& b = qp_->block(n);
    Work& w = work_[n];
    const int nu = node.nu, nx = node.nx;
    if constexpr (!Dims::kFixed) {
      qu.resize(nu);
    }
    Eigen::Map<VecU> u(sol->w.data() + node.first_var, nu);
    Eigen::Map<VecX> x(sol->w.data() + node.first_var + nu, nx);
    if (node.parent < 0) {
      if (root_eq_of_[n] >= 0) {
        u = w.y;
      } else {
        u = w.y;
        backward_substitute_transposed<NU>(w.L, nu, u);
      }
      x = Eigen::Map<const VecX>(rhs.dyn.data() + node.first_dyn, nx);
      x.noalias() += b.B.lazyProduct(u);
      continue;
    }
    const OcpTree::Node& par = tree_.node(node.parent);
    Eigen::Map<const VecW> wp(sol->w.data() + par.first_var, par.nu + par.nx);
    qu = w.y;
    qu.noalias() -= w.Y.lazyProduct(wp);
    backward_substitute_transposed<NU>(w.L, nu, qu);
    u = qu;
    x = Eigen::Map<const VecX>(rhs.dyn.data() + node.first_dyn, nx);
    x.noalias() += b.A.lazyProduct(wp);
    x.noalias() += b.B.lazyProduct(u);
  }
  // Condensed rows: dnu_r = (C_r dz - r_g,r) / D_r.
  for (int n = 0; n < N; ++n) {
    const OcpTree::Node& node = tree_.node(n);
    const int nwp = tree_.nw(node.parent);
    const int pfirst = node.parent >= 0 ? tree_.node(node.parent).first_var : 0;
    for (int row = node.first_row; row < node.first_row + node.num_rows; ++row) {
      const double d = row_d_[row];
      if (d == 0.0) continue;
      const OcpTree::Row& rw = tree_.row(row);
      double s = -rhs.rows[row];
      for (int e = rw.first_entry; e < rw.first_entry + rw.num_entries; ++e) {
        const int pos = tree_.entry_position(e);
        s += entries[e] * sol->w[pos < nwp ? pfirst + pos : node.first_var + pos - nwp];
      }
      sol->rows[row] = s / d;
    }
  }
  // Dynamics multipliers from the x rows, leaves to root.
  for (Work& w : work_) {
    w.acc.setZero();
    w.lam.setZero();
  }
  for (int n = N - 1; n >= 0; --n) {
    const OcpTree::Node& node = tree_.node(n);
    const typename Qp::Block& b = qp_->block(n);
    Work& w = work_[n];
    const int nu = node.nu, nx = node.nx, nw = nu + nx;
    const int nwp = tree_.nw(node.parent);
    Eigen::Map<const VecW> wc(sol->w.data() + node.first_var, nw);
    w.acc.noalias() += b.H_cc.lazyProduct(wc);
    for (int i = 0; i < nw; ++i) w.acc[i] += diag_[node.first_var + i] * wc[i];
    Work* parent = node.parent >= 0 ? &work_[node.parent] : nullptr;
    if (parent != nullptr) {
      Eigen::Map<const VecW> wp(sol->w.data() + tree_.node(node.parent).first_var, nwp);
      w.acc.noalias() += b.H_cp.lazyProduct(wp);
      parent->acc.noalias() += b.H_cp.transpose().lazyProduct(wc);
      parent->acc.noalias() += b.H_pp.lazyProduct(wp);
    }
    for (int row = node.first_row; row < node.first_row + node.num_rows; ++row) {
      const OcpTree::Row& rw = tree_.row(row);
      const double nu_r = sol->rows[row];
      for (int e = rw.first_entry; e < rw.first_entry + rw.num_entries; ++e) {
        const int pos = tree_.entry_position(e);
        if (pos >= nwp) {
          w.acc[pos - nwp] += entries[e] * nu_r;
        } else {
          parent->acc[pos] += entries[e] * nu_r;
        }
      }
    }
    if (nx == 0) continue;
    Eigen::Map<VecX> lam(sol->dyn.data() + node.first_dyn, nx);
    lam = Eigen::Map<const VecX>(rhs.w.data() + node.first_var + nu, nx);
    lam -= w.acc.template segment<NX>(nu, nx);
    lam += w.lam.template segment<NX>(nu, nx);
    if (parent != nullptr) parent->lam.noalias() += b.A.transpose().lazyProduct(lam);
  }
}

template <int NU, int NX>
Inertia TreeRiccati<NU, NX>::inertia(const double* diag, const double* row_d) {
  Inertia in;
  for (Work& w : work_) w.P.setZero();
  typename Dims::MatUU Quu;
  typename Dims::MatUW Qup;
  typename Dims::MatWW Qpp;
  auto count = [&](const Eigen::VectorXd& ev) {
    const double scale = std::max(1.0, ev.cwiseAbs().maxCoeff());
    for (int i = 0; i < ev.size(); ++i) {
      if (std::abs(ev[i]) <= 1e-12 * scale) {
        ++in.zero;
      } else if (ev[i] > 0.0) {
        ++in.positive;
      } else {
        ++in.negative;
      }
    }
  };
  for (int n = tree_.num_nodes() - 1; n >= 0; --n) {
    const OcpTree::Node& node = tree_.node(n);
    Work& w = work_[n];
    condense(n, diag, row_d);
    const int nu = node.nu;
    form_q(n, &Quu, &Qup, &Qpp);  // sized to the node and its parent
    if (node.parent < 0 && root_eq_of_[n] >= 0) {
      RootEq& re = root_eq_[root_eq_of_[n]];
      re.Quu = Quu;
      if (!factor_root_equalities(re, row_d)) {
        in.zero += nu;  // dependent equalities: the reduced space is not defined
        continue;
      }
      const Eigen::MatrixXd Z = re.Q_full.rightCols(nu - re.neq);
      const Eigen::MatrixXd reduced = Z.transpose() * re.Quu * Z;
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(reduced);
      count(eig.eigenvalues());
      continue;
    }
    const Eigen::MatrixXd Qd = Quu;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Qd);
    count(eig.eigenvalues());
    if (node.parent < 0) continue;
    Eigen::VectorXd inv = eig.eigenvalues();
    for (int i = 0; i < inv.size(); ++i) inv[i] = inv[i] == 0.0 ? 0.0 : 1.0 / inv[i];
    const Eigen::MatrixXd Q_inv =
        eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
    const Eigen::MatrixXd Q_upd = Qup;
    const Eigen::MatrixXd schur = Q_upd.transpose() * Q_inv * Q_upd;
    Work& parent = work_[node.parent];
    parent.P += Qpp;
    parent.P -= schur;
    (void)w;
  }
  return in;
}

template class TreeRiccati<3, 5>;
template class TreeRiccati<3, 7>;
template class TreeRiccati<Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace dtmpc::riccati
