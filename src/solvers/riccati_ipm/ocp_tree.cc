#include "dtmpc/solvers/riccati_ipm/ocp_tree.h"

#include <algorithm>
#include <stdexcept>

namespace dtmpc::riccati {
namespace {
[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("OcpTree: " + what); }
}  // namespace

int OcpTree::add_node(int parent, int nu, int nx, int stage, int branch) {
  if (finalized_) fail("add_node after finalize()");
  const int index = num_nodes();
  if (parent < -1 || parent >= index) {
    fail("node " + std::to_string(index) + " has parent " + std::to_string(parent) +
         " (must be an earlier node or -1)");
  }
  if (nu < 0 || nx < 0) fail("node " + std::to_string(index) + " has negative dimensions");
  if (parent < 0 && nx > 0 && nu == 0) {
    fail("root " + std::to_string(index) + " has states but no control");
  }
  Node n;
  n.parent = parent;
  n.nu = nu;
  n.nx = nx;
  n.stage = stage;
  n.branch = branch;
  nodes_.push_back(n);
  return index;
}

int OcpTree::add_row(int node, bool equality, const std::vector<int>& positions) {
  if (finalized_) fail("add_row after finalize()");
  if (node < 0 || node >= num_nodes()) fail("row of a missing node " + std::to_string(node));
  if (!rows_.empty() && rows_.back().node > node) {
    fail("rows must be added in node order (node " + std::to_string(node) + " after node " +
         std::to_string(rows_.back().node) + ")");
  }
  const int nz_node = nz(node);
  for (size_t a = 0; a < positions.size(); ++a) {
    if (positions[a] < 0 || positions[a] >= nz_node) {
      fail("row of node " + std::to_string(node) + " has position " + std::to_string(positions[a]) +
           " outside 0.." + std::to_string(nz_node - 1));
    }
    for (size_t b = 0; b < a; ++b) {
      if (positions[a] == positions[b]) {
        fail("row of node " + std::to_string(node) + " repeats position " +
             std::to_string(positions[a]));
      }
    }
  }
  Row r;
  r.node = node;
  r.equality = equality;
  r.first_entry = num_entries();
  r.num_entries = static_cast<int>(positions.size());
  entry_pos_.insert(entry_pos_.end(), positions.begin(), positions.end());
  rows_.push_back(r);
  return num_rows() - 1;
}

void OcpTree::finalize() {
  if (finalized_) fail("finalize() called twice");
  int var = 0, dyn = 0;
  for (Node& n : nodes_) {
    n.first_var = var;
    n.first_dyn = dyn;
    var += n.nu + n.nx;
    dyn += n.nx;
    n.children.clear();
    n.num_rows = 0;
  }
  for (int i = 0; i < num_nodes(); ++i) {
    if (nodes_[i].parent >= 0) nodes_[nodes_[i].parent].children.push_back(i);
  }
  for (int r = 0; r < num_rows(); ++r) {
    Node& n = nodes_[rows_[r].node];
    if (n.num_rows == 0) n.first_row = r;
    ++n.num_rows;
    if (rows_[r].equality && n.parent >= 0) {
      fail("equality row " + std::to_string(r) + " at node " + std::to_string(rows_[r].node) +
           ", which has a parent (equality rows are supported at roots only)");
    }
  }
  for (Node& n : nodes_) {
    if (n.num_rows == 0) n.first_row = 0;
  }
  num_vars_ = var;
  num_dyn_ = dyn;
  finalized_ = true;
}

bool OcpTree::uniform(int nu, int nx) const {
  return std::all_of(nodes_.begin(), nodes_.end(),
                     [&](const Node& n) { return n.nu == nu && n.nx == nx; });
}

std::string OcpTree::describe() const {
  int roots = 0, leaves = 0;
  for (const Node& n : nodes_) {
    roots += n.parent < 0;
    leaves += n.children.empty();
  }
  return std::to_string(num_nodes()) + " nodes (" + std::to_string(roots) + " root" +
         (roots == 1 ? "" : "s") + ", " + std::to_string(leaves) + " lea" +
         (leaves == 1 ? "f" : "ves") + "), " + std::to_string(num_vars_) + " variables, " +
         std::to_string(num_dyn_) + " dynamics rows, " + std::to_string(num_rows()) +
         " general rows";
}

}  // namespace dtmpc::riccati
