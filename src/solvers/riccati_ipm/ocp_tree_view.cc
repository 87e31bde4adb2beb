#include "dtmpc/solvers/riccati_ipm/ocp_tree_view.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "dtmpc/ocp/weighted_cost.h"

namespace dtmpc::riccati {
namespace {

[[noreturn]] void not_a_tree(const std::string& why) {
  throw std::invalid_argument("the OCP is not tree-structured: " + why);
}

std::string term_name(const ConstraintTerm& t) {
  return "constraint '" + t.label + "' (branch " + std::to_string(t.branch) + ", stage " +
         std::to_string(t.stage) + ")";
}
std::string term_name(const CostTerm& t) {
  return "cost term of family " + std::string(to_string(t.family)) + " (branch " +
         std::to_string(t.branch) + ", stage " + std::to_string(t.stage) + ")";
}

}  // namespace

template <int NU, int NX>
OcpTreeView<NU, NX>::OcpTreeView(MultipleShootingNlp& nlp) : nlp_(&nlp), problem_(&nlp.problem()) {
  const OcpProblem& p = *problem_;
  const int nu = p.nu, nx = p.nx;
  if constexpr (TreeDims<NU, NX>::kFixed) {
    if (nu != NU || nx != NX) {
      not_a_tree("fixed-size view <" + std::to_string(NU) + ", " + std::to_string(NX) +
                 "> for a problem with nu = " + std::to_string(nu) +
                 ", nx = " + std::to_string(nx));
    }
  }
  const int N = p.layout.num_steps;
  const int M = p.layout.num_branches;
  const int stride = p.branch_stride();
  const int states = (N + 1) * nx;
  const int nvar = p.num_variables;

  // 1. Node and local index of every NLP variable, from its first storage entry.
  std::vector<int> first_offset(nvar, -1);
  for (int o = 0; o < p.storage_size(); ++o) {
    const int v = p.variable_id[o];
    if (v >= 0 && first_offset[v] < 0) first_offset[v] = o;
  }
  std::vector<int> var_key(nvar), var_local(nvar);
  auto key_of = [&](int stage, int branch) { return stage * (M + 1) + branch + 1; };
  int min_stage = N + 1, max_stage = -1;
  for (int v = 0; v < nvar; ++v) {
    const int o = first_offset[v];
    if (o < 0) not_a_tree("NLP variable " + std::to_string(v) + " has no plan entry");
    const int b = o / stride, r = o % stride;
    int stage, branch;
    if (r < states) {
      const int i = r / nx;
      stage = i;
      branch = p.layout.state_segment(i) == Segment::kBranch ? b : -1;
      var_local[v] = nu + r % nx;
    } else {
      const int i = (r - states) / nu;
      stage = i + 1;
      branch = p.layout.input_segment(i) == Segment::kBranch ? b : -1;
      var_local[v] = (r - states) % nu;
    }
    var_key[v] = key_of(stage, branch);
    min_stage = std::min(min_stage, stage);
    max_stage = std::max(max_stage, stage);
  }
  // 2. Nodes in stage order (shared before branches), parents before children.
  const int num_keys = (N + 2) * (M + 1);
  std::vector<int> count(num_keys, 0);
  for (int v = 0; v < nvar; ++v) ++count[var_key[v]];
  std::vector<int> node_of_key(num_keys, -1);
  for (int stage = min_stage; stage <= max_stage; ++stage) {
    for (int branch = -1; branch < M; ++branch) {
      const int key = key_of(stage, branch);
      if (count[key] == 0) continue;
      if (count[key] != nu + nx) {
        not_a_tree("support point " + std::to_string(stage) + " of branch " +
                   std::to_string(branch) + " has " + std::to_string(count[key]) +
                   " free entries, expected nu + nx = " + std::to_string(nu + nx));
      }
      int parent = -1;
      if (stage > min_stage) {
        if (branch >= 0 && node_of_key[key_of(stage - 1, branch)] >= 0) {
          parent = node_of_key[key_of(stage - 1, branch)];
        } else {
          parent = node_of_key[key_of(stage - 1, -1)];
        }
        if (parent < 0) {
          not_a_tree("support point " + std::to_string(stage) + " of branch " +
                     std::to_string(branch) + " has no predecessor");
        }
      }
      node_of_key[key] = tree_.add_node(parent, nu, nx, stage, branch);
    }
  }
  std::vector<int> var_node(nvar);
  for (int v = 0; v < nvar; ++v) var_node[v] = node_of_key[var_key[v]];
  // Each node's locals appear once each.
  {
    std::vector<int> seen(tree_.num_nodes() * (nu + nx), 0);
    for (int v = 0; v < nvar; ++v) {
      if (seen[var_node[v] * (nu + nx) + var_local[v]]++ > 0) {
        not_a_tree("two NLP variables are the same entry of one support point");
      }
    }
  }

  // 3. The owner of each term and the positions of its free locals in z_owner,
  // in flat arrays (one entry per local of every term, in term order).
  std::vector<int> flat_pos, flat_var;
  flat_pos.reserve(8 * (p.costs.size() + p.constraints.size()));
  flat_var.reserve(flat_pos.capacity());
  // Returns the owner node; appends the term's locals to flat_pos/flat_var.
  // `name` builds the term's name, only for an error.
  auto place = [&](const std::vector<int>& sources, auto&& name) {
    int a = -1, b = -1;
    for (int src : sources) {
      const int v = p.variable_id[src];
      if (v < 0) continue;
      const int nd = var_node[v];
      if (nd == a || nd == b) continue;
      if (a < 0) {
        a = nd;
      } else if (b < 0) {
        b = nd;
      } else {
        not_a_tree(name() + " reads variables of three support points");
      }
    }
    if (a < 0) not_a_tree(name() + " has no free local");
    int owner = a;
    if (b >= 0) {
      if (tree_.node(b).parent == a) {
        owner = b;
      } else if (tree_.node(a).parent != b) {
        not_a_tree(name() + " couples support points that are not parent and child");
      }
    }
    const int nwp = tree_.node(owner).parent >= 0 ? nu + nx : 0;
    for (int src : sources) {
      const int v = p.variable_id[src];
      flat_var.push_back(v);
      if (v < 0) {
        flat_pos.push_back(-1);
      } else if (var_node[v] == owner) {
        flat_pos.push_back(nwp + var_local[v]);
      } else {
        flat_pos.push_back(var_local[v]);
      }
    }
    return owner;
  };

  // Pending terms (tree variable indices need the finalized tree).
  struct Pending {
    TermEval eval;
    int first = 0;      // its locals in flat_pos / flat_var
    int first_row = 0;  // general rows: its tree rows start here (set in step 4)
  };
  std::vector<Pending> pending;
  pending.reserve(p.costs.size() + p.constraints.size());
  // General-row terms per node (pending indices), added to the tree node by node.
  std::vector<int> rows_first(tree_.num_nodes() + 1, 0), rows_list;
  std::vector<int> dyn_term_of_node(tree_.num_nodes(), -1);
  row_kind_.assign(nlp.num_constraints(), -1);
  row_index_.assign(nlp.num_constraints(), -1);

  const WeightedCost cost(p, WeightedCost::Terms::kWithFreeLocal);
  for (int t = 0; t < cost.size(); ++t) {
    const CostTerm& term = cost.term(t);
    Pending pd;
    pd.first = static_cast<int>(flat_pos.size());
    pd.eval.node = place(term.sources, [&] { return term_name(term); });
    pd.eval.block = term.block.get();
    pd.eval.sources = term.sources.data();
    pd.eval.kind = Kind::kCost;
    pd.eval.weight = term.weight;
    pd.eval.source_term = cost.term_index(t);
    pending.push_back(pd);
  }
  std::vector<double> zbuf(kMaxBlockVars), outbuf(kMaxBlockOutputs),
      jacbuf(kMaxBlockOutputs * kMaxBlockVars);
  for (int t = 0; t < static_cast<int>(p.constraints.size()); ++t) {
    const ConstraintTerm& term = p.constraints[t];
    const int row0 = nlp.row_of(t, 0);
    if (row0 < 0) continue;
    auto name = [&] { return term_name(term); };
    Pending pd;
    pd.first = static_cast<int>(flat_pos.size());
    pd.eval.node = place(term.sources, name);
    pd.eval.block = term.block.get();
    pd.eval.sources = term.sources.data();
    const int R = term.block->num_outputs();
    const int K = term.block->num_vars();
    pd.eval.first_out = row0;  // NLP row for now
    pd.eval.source_term = t;
    const int nd = pd.eval.node;
    const int* var = flat_var.data() + pd.first;
    if (term.family == ConstraintFamily::kDynamics) {
      pd.eval.kind = Kind::kDynamics;
      if (R != nx || K < nx) not_a_tree(name() + " is not nx dynamics rows");
      // Its last nx locals are the node's states, in order.
      for (int c = 0; c < nx; ++c) {
        const int v = var[K - nx + c];
        if (v < 0 || var_node[v] != nd || var_local[v] != nu + c) {
          not_a_tree(name() + ": x_{i+1} is not the state of the node it belongs to");
        }
      }
      for (int j = 0; j < K - nx; ++j) {
        const int v = var[j];
        if (v >= 0 && var_node[v] == nd && var_local[v] >= nu) {
          not_a_tree(name() + " reads the node's own states before x_{i+1}");
        }
      }
      for (int r = 0; r < R; ++r) {
        if (term.lower[r] != 0.0 || term.upper[r] != 0.0) {
          not_a_tree(name() + " is not an equality");
        }
      }
      // The Jacobian in x_{i+1} is the identity (h = x_{i+1} - Phi). (This
      // first Jacobian also fills the block's cache of constant columns.)
      gather_locals(term.sources, p.storage.data(), zbuf.data());
      term.block->jacobian(zbuf.data(), outbuf.data(), jacbuf.data());
      for (int r = 0; r < R; ++r) {
        for (int c = 0; c < nx; ++c) {
          if (jacbuf[r * K + K - nx + c] != (r == c ? 1.0 : 0.0)) {
            not_a_tree(name() + " has a Jacobian in x_{i+1} that is not the identity");
          }
        }
      }
      if (dyn_term_of_node[nd] >= 0) not_a_tree("two dynamics terms at one support point");
      dyn_term_of_node[nd] = static_cast<int>(pending.size());
    } else {
      pd.eval.kind = Kind::kRow;
      ++rows_first[nd + 1];
    }
    pending.push_back(pd);
  }
  for (int nd = 0; nd < tree_.num_nodes(); ++nd) {
    if (dyn_term_of_node[nd] < 0) {
      not_a_tree("support point " + std::to_string(tree_.node(nd).stage) + " of branch " +
                 std::to_string(tree_.node(nd).branch) + " has no dynamics");
    }
  }
  // 4. General rows, node by node: their patterns are the free locals.
  for (int nd = 0; nd < tree_.num_nodes(); ++nd) rows_first[nd + 1] += rows_first[nd];
  rows_list.assign(rows_first.back(), 0);
  {
    std::vector<int> fill(rows_first.begin(), rows_first.end() - 1);
    for (int pi = 0; pi < static_cast<int>(pending.size()); ++pi) {
      if (pending[pi].eval.kind == Kind::kRow) rows_list[fill[pending[pi].eval.node]++] = pi;
    }
  }
  std::vector<int> pos;
  pos.reserve(kMaxBlockVars);
  for (int nd = 0; nd < tree_.num_nodes(); ++nd) {
    for (int k = rows_first[nd]; k < rows_first[nd + 1]; ++k) {
      Pending& pd = pending[rows_list[k]];
      const int K = pd.eval.block->num_vars();
      pos.clear();
      for (int j = 0; j < K; ++j) {
        const int q = flat_pos[pd.first + j];
        if (q >= 0 && std::find(pos.begin(), pos.end(), q) == pos.end()) pos.push_back(q);
      }
      std::sort(pos.begin(), pos.end());
      pd.first_row = tree_.num_rows();
      for (int r = 0; r < pd.eval.block->num_outputs(); ++r) tree_.add_row(nd, false, pos);
    }
  }
  tree_.finalize();

  // 5. Tree variable numbering, storage map, NLP rows.
  const int nv = tree_.num_vars();
  const int ns = nlp.num_slacks();
  nlp_of_x_.assign(nv + ns, -1);
  x_of_nlp_.assign(nlp.num_variables(), -1);
  for (int v = 0; v < nvar; ++v) {
    const int i = tree_.node(var_node[v]).first_var + var_local[v];
    nlp_of_x_[i] = v;
    x_of_nlp_[v] = i;
  }
  for (int j = 0; j < ns; ++j) {
    nlp_of_x_[nv + j] = nlp.first_slack() + j;
    x_of_nlp_[nlp.first_slack() + j] = nv + j;
  }
  {
    std::vector<int> begin, offsets;
    variable_storage_csr(p, &begin, &offsets);
    store_begin_.assign(nv + 1, 0);
    for (int i = 0; i < nv; ++i) {
      const int v = nlp_of_x_[i];
      store_begin_[i + 1] = store_begin_[i] + begin[v + 1] - begin[v];
    }
    store_offsets_.resize(store_begin_[nv]);
    for (int i = 0; i < nv; ++i) {
      const int v = nlp_of_x_[i];
      std::copy(offsets.begin() + begin[v], offsets.begin() + begin[v + 1],
                store_offsets_.begin() + store_begin_[i]);
    }
  }
  store_ = p.storage;

  // 6. Evaluation records.
  terms_.reserve(pending.size());
  loc_var_.reserve(flat_var.size());
  for (Pending& pd : pending) {
    TermEval e = pd.eval;
    const Block& b = *e.block;
    e.K = b.num_vars();
    e.R = b.num_outputs();
    e.KNL = b.num_nonlinear();
    const int* lpos = flat_pos.data() + pd.first;
    const int* lvar = flat_var.data() + pd.first;
    const int parent = tree_.node(e.node).parent;
    const int nwp = tree_.nw(parent);
    e.loc = static_cast<int>(loc_var_.size());
    for (int j = 0; j < e.K; ++j) loc_var_.push_back(lvar[j] < 0 ? -1 : x_of_nlp_[lvar[j]]);
    e.hess = static_cast<int>(hess_.size());
    for (int a = 0; a < e.KNL; ++a) {
      for (int c = 0; c < e.KNL; ++c) {
        HessTarget h;
        const int pa = lpos[b.nonlinear()[a]];
        const int pc = lpos[b.nonlinear()[c]];
        if (pa >= 0 && pc >= 0) {
          if (pa >= nwp && pc >= nwp) {
            h = {0, pa - nwp, pc - nwp};
          } else if (pa >= nwp && pc < nwp) {
            h = {1, pa - nwp, pc};
          } else if (pa < nwp && pc < nwp) {
            h = {2, pa, pc};
          }  // pa < nwp <= pc: the transpose of an H_cp entry, not stored
        }
        h.q = a * e.KNL + c;
        if (h.which >= 0) hess_.push_back(h);
      }
    }
    e.num_hess = static_cast<int>(hess_.size()) - e.hess;
    e.jac = static_cast<int>(jac_.size());
    if (e.kind == Kind::kDynamics) {
      const int row0 = e.first_out;
      e.first_out = tree_.node(e.node).first_dyn;
      for (int r = 0; r < e.R; ++r) {
        row_kind_[row0 + r] = 0;
        row_index_[row0 + r] = e.first_out + r;
      }
      for (int r = 0; r < e.R; ++r) {
        for (int j = 0; j < e.K; ++j) {
          JacTarget jt;
          const int q = lpos[j];
          if (j < e.K - nx && q >= 0) jt = q >= nwp ? JacTarget{0, q - nwp} : JacTarget{1, q};
          jt.q = r * e.K + j;
          if (jt.which >= 0) jac_.push_back(jt);
        }
      }
    } else if (e.kind == Kind::kRow) {
      const int row0 = e.first_out;
      e.first_out = pd.first_row;
      for (int r = 0; r < e.R; ++r) {
        row_kind_[row0 + r] = 1;
        row_index_[row0 + r] = e.first_out + r;
        const OcpTree::Row& row = tree_.row(e.first_out + r);
        for (int j = 0; j < e.K; ++j) {
          JacTarget jt;
          const int q = lpos[j];
          if (q >= 0) {
            for (int en = row.first_entry; en < row.first_entry + row.num_entries; ++en) {
              if (tree_.entry_position(en) == q) jt = {2, en};
            }
          }
          jt.q = r * e.K + j;
          if (jt.which >= 0) jac_.push_back(jt);
        }
      }
    }
    e.num_jac = static_cast<int>(jac_.size()) - e.jac;
    terms_.push_back(e);
  }
  for (int r = 0; r < nlp.num_constraints(); ++r) {
    if (row_kind_[r] < 0) not_a_tree("NLP row " + std::to_string(r) + " has no term");
  }
  // 7. The slacks as attached variables.
  slack_weight_ = p.options.safety_slack_weight;
  for (int j = 0; j < ns; ++j) {
    const int row = nlp.slack_row(j);
    if (row_kind_[row] != 1) not_a_tree("a slack of a dynamics row");
    attached_row_.push_back(row_index_[row]);
    attached_sign_.push_back(nlp.slack_sign(j));
  }
  nlp_x_.assign(nlp.num_variables(), 0.0);
  nlp_xl_.assign(nlp.num_variables(), 0.0);
  nlp_xu_.assign(nlp.num_variables(), 0.0);
  nlp_gl_.assign(nlp.num_constraints(), 0.0);
  nlp_gu_.assign(nlp.num_constraints(), 0.0);
  nlp_lambda_.assign(nlp.num_constraints(), 0.0);
  for (Binding& b : bindings_) {  // bound to a TreeQp by its first eval_all()
    b.hess.assign(hess_.size(), &sink_);
    b.jac.assign(jac_.size(), &sink_);
  }
  // The structure, for rebind().
  fp_shape_ = {p.nu,
               p.nx,
               p.layout.num_steps,
               p.layout.pinned_steps,
               p.layout.num_branches,
               nlp.num_variables(),
               nlp.num_constraints()};
  fp_variable_id_ = p.variable_id;
  for (const TermEval& e : terms_) {
    fp_sources_.insert(fp_sources_.end(), e.sources, e.sources + e.K);
    fp_nonlinear_.push_back(e.block->nonlinear());
  }
  for (int j = 0; j < ns; ++j) {
    fp_slacks_.push_back(nlp.slack_row(j));
    fp_slacks_.push_back(nlp.slack_sign(j) > 0.0 ? 1 : -1);
  }
  // The starting point, in tree order (the transcription's initial guess
  // allocates: taken here, in the setup).
  nlp.get_initial_guess(nlp_x_.data());
  x0_.resize(nlp_of_x_.size());
  for (size_t i = 0; i < nlp_of_x_.size(); ++i) x0_[i] = nlp_x_[nlp_of_x_[i]];
}

template <int NU, int NX>
bool OcpTreeView<NU, NX>::rebind(MultipleShootingNlp& nlp) {
  const OcpProblem& p = nlp.problem();
  const std::array<int, 7> shape = {p.nu,
                                    p.nx,
                                    p.layout.num_steps,
                                    p.layout.pinned_steps,
                                    p.layout.num_branches,
                                    nlp.num_variables(),
                                    nlp.num_constraints()};
  if (shape != fp_shape_ || p.variable_id != fp_variable_id_ ||
      nlp.num_slacks() * 2 != static_cast<int>(fp_slacks_.size())) {
    return false;
  }
  for (int j = 0; j < nlp.num_slacks(); ++j) {
    if (nlp.slack_row(j) != fp_slacks_[2 * j] ||
        (nlp.slack_sign(j) > 0.0 ? 1 : -1) != fp_slacks_[2 * j + 1]) {
      return false;
    }
  }
  // The terms, in the order the constructor placed them: the costs with a
  // free local, then the constraints with rows.
  size_t t = 0;
  const int* fp = fp_sources_.data();
  auto same_shape = [&](const Block& b, const std::vector<int>& sources) {
    if (t >= terms_.size()) return false;
    const TermEval& e = terms_[t];
    if (b.num_vars() != e.K || b.num_outputs() != e.R || b.num_nonlinear() != e.KNL ||
        b.nonlinear() != fp_nonlinear_[t] || static_cast<int>(sources.size()) != e.K ||
        !std::equal(sources.begin(), sources.end(), fp)) {
      return false;
    }
    fp += e.K;
    return true;
  };
  auto has_free_local = [&](const std::vector<int>& sources) {
    return std::any_of(sources.begin(), sources.end(),
                       [&](int src) { return p.variable_id[src] >= 0; });
  };
  for (size_t c = 0; c < p.costs.size(); ++c) {
    const CostTerm& term = p.costs[c];
    if (!has_free_local(term.sources)) continue;
    if (!same_shape(*term.block, term.sources) || terms_[t].kind != Kind::kCost) return false;
    ++t;
  }
  for (size_t c = 0; c < p.constraints.size(); ++c) {
    const ConstraintTerm& term = p.constraints[c];
    const int row0 = nlp.row_of(static_cast<int>(c), 0);
    if (row0 < 0) continue;
    if (!same_shape(*term.block, term.sources)) return false;
    const bool dyn = term.family == ConstraintFamily::kDynamics;
    if (dyn != (terms_[t].kind == Kind::kDynamics)) return false;
    const int tree_row = row_index_[row0];
    if ((row_kind_[row0] == 0) != dyn || tree_row != terms_[t].first_out) return false;
    ++t;
  }
  if (t != terms_.size()) return false;
  // The dynamics: equalities whose Jacobian in x_{i+1} is I, as the
  // constructor checks (this first Jacobian also fills each block's cache of
  // constant columns).
  double z[kMaxBlockVars], out[kMaxBlockOutputs], jac[kMaxBlockOutputs * kMaxBlockVars];
  for (const TermEval& e : terms_) {
    if (e.kind != Kind::kDynamics) continue;
    const ConstraintTerm& term = p.constraints[e.source_term];
    for (int r = 0; r < e.R; ++r) {
      if (term.lower[r] != 0.0 || term.upper[r] != 0.0) return false;
    }
    gather_locals(term.sources, p.storage.data(), z);
    term.block->jacobian(z, out, jac);
    for (int r = 0; r < e.R; ++r) {
      for (int c = 0; c < p.nx; ++c) {
        if (jac[r * e.K + e.K - p.nx + c] != (r == c ? 1.0 : 0.0)) return false;
      }
    }
  }
  // The same structure: take the blocks, the plan and the starting point.
  for (TermEval& e : terms_) {
    if (e.kind == Kind::kCost) {
      const CostTerm& term = p.costs[e.source_term];
      e.block = term.block.get();
      e.sources = term.sources.data();
      e.weight = term.weight;
    } else {
      const ConstraintTerm& term = p.constraints[e.source_term];
      e.block = term.block.get();
      e.sources = term.sources.data();
    }
  }
  nlp_ = &nlp;
  problem_ = &p;
  store_ = p.storage;
  slack_weight_ = p.options.safety_slack_weight;
  nlp.get_initial_guess(nlp_x_.data());
  for (size_t i = 0; i < nlp_of_x_.size(); ++i) x0_[i] = nlp_x_[nlp_of_x_[i]];
  return true;
}

template <int NU, int NX>
void OcpTreeView<NU, NX>::bounds(double* x_l, double* x_u, double* g_l, double* g_u) const {
  nlp_->get_bounds(nlp_xl_.data(), nlp_xu_.data(), nlp_gl_.data(), nlp_gu_.data());
  for (size_t i = 0; i < nlp_of_x_.size(); ++i) {
    x_l[i] = nlp_xl_[nlp_of_x_[i]];
    x_u[i] = nlp_xu_[nlp_of_x_[i]];
  }
  for (size_t r = 0; r < row_kind_.size(); ++r) {
    if (row_kind_[r] != 1) continue;
    g_l[row_index_[r]] = nlp_gl_[r];
    g_u[row_index_[r]] = nlp_gu_[r];
  }
}

template <int NU, int NX>
void OcpTreeView<NU, NX>::initial_point(double* x) const {
  std::copy(x0_.begin(), x0_.end(), x);
}

template <int NU, int NX>
bool OcpTreeView<NU, NX>::initial_multipliers(double* y_dyn, double* y_rows, double* z_l,
                                              double* z_u) const {
  if (!nlp_->get_initial_multipliers(nlp_lambda_.data(), nlp_xl_.data(), nlp_xu_.data())) {
    return false;
  }
  for (size_t r = 0; r < row_kind_.size(); ++r) {
    (row_kind_[r] == 0 ? y_dyn : y_rows)[row_index_[r]] = nlp_lambda_[r];
  }
  for (size_t i = 0; i < nlp_of_x_.size(); ++i) {
    z_l[i] = nlp_xl_[nlp_of_x_[i]];
    z_u[i] = nlp_xu_[nlp_of_x_[i]];
  }
  return true;
}

template <int NU, int NX>
void OcpTreeView<NU, NX>::set_point(const double* x) {
  const int nv = tree_.num_vars();
  for (int i = 0; i < nv; ++i) {
    for (int k = store_begin_[i]; k < store_begin_[i + 1]; ++k) store_[store_offsets_[k]] = x[i];
  }
}

template <int NU, int NX>
template <bool kDerivatives>
bool OcpTreeView<NU, NX>::evaluate(const double* x, double obj_factor, const double* y_dyn,
                                   const double* y_rows, double* f, double* grad, double* dyn,
                                   double* rows, const Binding* binding) {
  set_point(x);
  const int nv = tree_.num_vars();
  const int na = num_attached();
  double z[kMaxBlockVars], out[kMaxBlockOutputs], jac[kMaxBlockOutputs * kMaxBlockVars];
  double hess[kMaxBlockVars * kMaxBlockVars], w[kMaxBlockOutputs];
  double sum = 0.0;
  // The sum of every Hessian and Jacobian number written: not finite exactly
  // when one of them is not (or, harmlessly, when they overflow), so one test
  // replaces a pass over every block.
  [[maybe_unused]] double check = 0.0;
  if constexpr (kDerivatives) {
    std::fill(grad, grad + nv + na, 0.0);
  }
  for (const TermEval& e : terms_) {
    for (int j = 0; j < e.K; ++j) z[j] = store_[e.sources[j]];
    if constexpr (!kDerivatives) {
      e.block->value(z, out);
    } else {
      switch (e.kind) {
        case Kind::kCost:
          w[0] = obj_factor * e.weight;
          break;
        case Kind::kDynamics:
          for (int r = 0; r < e.R; ++r) w[r] = y_dyn[e.first_out + r];
          break;
        case Kind::kRow:
          for (int r = 0; r < e.R; ++r) w[r] = y_rows[e.first_out + r];
          break;
      }
      e.block->evaluate(z, w, out, jac, hess);
      double* const* hp = binding->hess.data() + e.hess;
      const HessTarget* ht = hess_.data() + e.hess;
      for (int k = 0; k < e.num_hess; ++k) {
        const double v = hess[ht[k].q];
        *hp[k] += v;
        check += v;
      }
      double* const* jp = binding->jac.data() + e.jac;
      const JacTarget* jt = jac_.data() + e.jac;
      switch (e.kind) {
        case Kind::kCost: {
          const int* lv = loc_var_.data() + e.loc;
          for (int j = 0; j < e.K; ++j) {
            if (lv[j] >= 0) grad[lv[j]] += e.weight * jac[j];
          }
          break;
        }
        case Kind::kDynamics:  // A = -dh/dw_parent, B = -dh/du
          for (int k = 0; k < e.num_jac; ++k) {
            const double v = jac[jt[k].q];
            *jp[k] -= v;
            check += v;
          }
          break;
        case Kind::kRow:
          for (int k = 0; k < e.num_jac; ++k) {
            const double v = jac[jt[k].q];
            *jp[k] += v;
            check += v;
          }
          break;
      }
    }
    switch (e.kind) {
      case Kind::kCost:
        sum += e.weight * out[0];
        break;
      case Kind::kDynamics:
        for (int r = 0; r < e.R; ++r) dyn[e.first_out + r] = out[r];
        break;
      case Kind::kRow:
        for (int r = 0; r < e.R; ++r) rows[e.first_out + r] = out[r];
        break;
    }
  }
  for (int a = 0; a < na; ++a) {
    sum += slack_weight_ * x[nv + a];
    if constexpr (kDerivatives) grad[nv + a] = slack_weight_;
  }
  *f = sum;
  if (!std::isfinite(sum)) return false;
  for (int j = 0; j < tree_.num_dyn(); ++j) {
    if (!std::isfinite(dyn[j])) return false;
  }
  for (int r = 0; r < tree_.num_rows(); ++r) {
    if (!std::isfinite(rows[r])) return false;
  }
  if constexpr (kDerivatives) {
    if (!std::isfinite(check)) return false;
    for (int i = 0; i < nv + na; ++i) {
      if (!std::isfinite(grad[i])) return false;
    }
  }
  return true;
}

template <int NU, int NX>
bool OcpTreeView<NU, NX>::eval_values(const double* x, double* f, double* dyn, double* rows) {
  return evaluate<false>(x, 1.0, nullptr, nullptr, f, nullptr, dyn, rows, nullptr);
}

template <int NU, int NX>
const typename OcpTreeView<NU, NX>::Binding& OcpTreeView<NU, NX>::binding_of(TreeQp<NU, NX>* qp) {
  for (const Binding& b : bindings_) {
    if (b.qp == qp->id()) return b;
  }
  Binding& bd = bindings_[next_binding_];
  next_binding_ = 1 - next_binding_;
  for (const TermEval& e : terms_) {
    auto& blk = qp->block(e.node);
    for (int k = e.hess; k < e.hess + e.num_hess; ++k) {
      const HessTarget& h = hess_[k];
      double* target = &sink_;
      if (h.which == 0) target = &blk.H_cc(h.i, h.j);
      if (h.which == 1) target = &blk.H_cp(h.i, h.j);
      if (h.which == 2) target = &blk.H_pp(h.i, h.j);
      bd.hess[k] = target;
    }
    for (int k = e.jac; k < e.jac + e.num_jac; ++k) {
      const JacTarget& t = jac_[k];
      double* target = &sink_;
      if (e.kind == Kind::kDynamics) {
        const int r = t.q / e.K;
        if (t.which == 0) target = &blk.B(r, t.i);
        if (t.which == 1) target = &blk.A(r, t.i);
      } else if (t.which == 2) {
        target = qp->entries() + t.i;
      }
      bd.jac[k] = target;
    }
  }
  bd.qp = qp->id();
  return bd;
}

template <int NU, int NX>
bool OcpTreeView<NU, NX>::eval_all(const double* x, double obj_factor, const double* y_dyn,
                                   const double* y_rows, double* f, double* grad, double* dyn,
                                   double* rows, TreeQp<NU, NX>* qp) {
  return evaluate<true>(x, obj_factor, y_dyn, y_rows, f, grad, dyn, rows, &binding_of(qp));
}

template <int NU, int NX>
void OcpTreeView<NU, NX>::finalize(const double* x, const double* y_dyn, const double* y_rows,
                                   const double* z_l, const double* z_u,
                                   std::vector<double>* x_nlp) {
  x_nlp->assign(nlp_->num_variables(), 0.0);
  std::vector<double> zl(nlp_->num_variables(), 0.0), zu(nlp_->num_variables(), 0.0);
  for (size_t i = 0; i < nlp_of_x_.size(); ++i) {
    (*x_nlp)[nlp_of_x_[i]] = x[i];
    zl[nlp_of_x_[i]] = z_l[i];
    zu[nlp_of_x_[i]] = z_u[i];
  }
  for (size_t r = 0; r < row_kind_.size(); ++r) {
    nlp_lambda_[r] = (row_kind_[r] == 0 ? y_dyn : y_rows)[row_index_[r]];
  }
  nlp_->finalize(x_nlp->data(), nlp_lambda_.data(), zl.data(), zu.data());
}

template class OcpTreeView<3, 5>;
template class OcpTreeView<3, 7>;
template class OcpTreeView<Eigen::Dynamic, Eigen::Dynamic>;

}  // namespace dtmpc::riccati
