#include "dtmpc/solvers/riccati_ipm/tree_qp.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>

namespace dtmpc::riccati {

double KktVector::max_abs() const {
  double m = 0.0;
  if (w.size() > 0) m = std::max(m, w.lpNorm<Eigen::Infinity>());
  if (dyn.size() > 0) m = std::max(m, dyn.lpNorm<Eigen::Infinity>());
  if (rows.size() > 0) m = std::max(m, rows.lpNorm<Eigen::Infinity>());
  return m;
}

namespace {
std::atomic<std::uint64_t> g_next_qp_id{1};
}  // namespace

template <int NU, int NX>
TreeQp<NU, NX>::TreeQp(const OcpTree& tree) : tree_(tree), id_(g_next_qp_id++) {
  if (!tree.finalized()) throw std::invalid_argument("TreeQp: the tree is not finalized");
  if constexpr (Dims::kFixed) {
    if (!tree.uniform(NU, NX)) {
      throw std::invalid_argument("TreeQp<" + std::to_string(NU) + ", " + std::to_string(NX) +
                                  ">: the tree's nodes do not all have these dimensions");
    }
  }
  blocks_.resize(tree.num_nodes());
  for (int n = 0; n < tree.num_nodes(); ++n) {
    const OcpTree::Node& node = tree.node(n);
    const int nw = node.nu + node.nx;
    const int nwp = tree.nw(node.parent);
    Block& b = blocks_[n];
    if constexpr (Dims::kFixed) {
      (void)nw;
      (void)nwp;
    } else {
      b.H_cc.resize(nw, nw);
      b.H_cp.resize(nw, nwp);
      b.H_pp.resize(nwp, nwp);
      b.A.resize(node.nx, nwp);
      b.B.resize(node.nx, node.nu);
    }
  }
  entries_.assign(tree.num_entries(), 0.0);
  set_zero();
}

template <int NU, int NX>
void TreeQp<NU, NX>::set_zero() {
  for (Block& b : blocks_) {
    b.H_cc.setZero();
    b.H_cp.setZero();
    b.H_pp.setZero();
    b.A.setZero();
    b.B.setZero();
  }
  std::fill(entries_.begin(), entries_.end(), 0.0);
}

template <int NU, int NX>
void TreeQp<NU, NX>::add_hessian_product(const double* w, double* out_w) const {
  using VecMap = Eigen::Map<const VecW>;
  using OutMap = Eigen::Map<VecW>;
  for (int n = 0; n < tree_.num_nodes(); ++n) {
    const OcpTree::Node& node = tree_.node(n);
    const int nw = node.nu + node.nx;
    const Block& b = blocks_[n];
    VecMap wc(w + node.first_var, nw);
    OutMap oc(out_w + node.first_var, nw);
    oc.noalias() += b.H_cc.lazyProduct(wc);
    if (node.parent >= 0) {
      const OcpTree::Node& par = tree_.node(node.parent);
      const int nwp = par.nu + par.nx;
      VecMap wp(w + par.first_var, nwp);
      OutMap op(out_w + par.first_var, nwp);
      oc.noalias() += b.H_cp.lazyProduct(wp);
      op.noalias() += b.H_cp.transpose().lazyProduct(wc);
      op.noalias() += b.H_pp.lazyProduct(wp);
    }
  }
}

template <int NU, int NX>
void TreeQp<NU, NX>::add_jacobian_transpose(const double* y_dyn, const double* y_rows,
                                            double* out_w) const {
  for (int n = 0; n < tree_.num_nodes(); ++n) {
    const OcpTree::Node& node = tree_.node(n);
    const Block& b = blocks_[n];
    const int nw = node.nu + node.nx;
    const int nwp = tree_.nw(node.parent);
    const int pfirst = node.parent >= 0 ? tree_.node(node.parent).first_var : 0;
    if (node.nx > 0) {
      Eigen::Map<const typename Dims::VecX> y(y_dyn + node.first_dyn, node.nx);
      Eigen::Map<typename Dims::VecU> ou(out_w + node.first_var, node.nu);
      Eigen::Map<typename Dims::VecX> ox(out_w + node.first_var + node.nu, node.nx);
      ox += y;
      ou.noalias() -= b.B.transpose().lazyProduct(y);
      if (node.parent >= 0) {
        Eigen::Map<VecW> op(out_w + pfirst, nwp);
        op.noalias() -= b.A.transpose().lazyProduct(y);
      }
    }
    (void)nw;
    for (int r = node.first_row; r < node.first_row + node.num_rows; ++r) {
      const OcpTree::Row& row = tree_.row(r);
      const double yr = y_rows[r];
      for (int e = row.first_entry; e < row.first_entry + row.num_entries; ++e) {
        const int pos = tree_.entry_position(e);
        const int var = pos < nwp ? pfirst + pos : node.first_var + pos - nwp;
        out_w[var] += entries_[e] * yr;
      }
    }
  }
}

template <int NU, int NX>
void TreeQp<NU, NX>::jacobian_product(const double* w, double* dyn, double* rows) const {
  for (int n = 0; n < tree_.num_nodes(); ++n) {
    const OcpTree::Node& node = tree_.node(n);
    const Block& b = blocks_[n];
    const int nwp = tree_.nw(node.parent);
    const int pfirst = node.parent >= 0 ? tree_.node(node.parent).first_var : 0;
    if (node.nx > 0) {
      Eigen::Map<typename Dims::VecX> out(dyn + node.first_dyn, node.nx);
      out = Eigen::Map<const typename Dims::VecX>(w + node.first_var + node.nu, node.nx);
      out.noalias() -=
          b.B.lazyProduct(Eigen::Map<const typename Dims::VecU>(w + node.first_var, node.nu));
      if (node.parent >= 0)
        out.noalias() -= b.A.lazyProduct(Eigen::Map<const VecW>(w + pfirst, nwp));
    }
    for (int r = node.first_row; r < node.first_row + node.num_rows; ++r) {
      const OcpTree::Row& row = tree_.row(r);
      double s = 0.0;
      for (int e = row.first_entry; e < row.first_entry + row.num_entries; ++e) {
        const int pos = tree_.entry_position(e);
        s += entries_[e] * w[pos < nwp ? pfirst + pos : node.first_var + pos - nwp];
      }
      rows[r] = s;
    }
  }
}

template <int NU, int NX>
void TreeQp<NU, NX>::multiply(const double* diag, const double* row_d, const KktVector& v,
                              KktVector* out) const {
  const int nv = tree_.num_vars();
  for (int i = 0; i < nv; ++i) out->w[i] = diag[i] * v.w[i];
  add_hessian_product(v.w.data(), out->w.data());
  add_jacobian_transpose(v.dyn.data(), v.rows.data(), out->w.data());
  jacobian_product(v.w.data(), out->dyn.data(), out->rows.data());
  for (int r = 0; r < tree_.num_rows(); ++r) out->rows[r] -= row_d[r] * v.rows[r];
}

template class TreeQp<3, 5>;
template class TreeQp<3, 7>;
template class TreeQp<Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace dtmpc::riccati
