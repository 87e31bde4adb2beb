#pragma once
// The shape of a tree-structured optimal control problem, fixed before any
// number is computed (HPIPM's "dim" objects): which node follows which, how
// many controls and states each node has, and which variables each of its
// general rows touches. Everything the riccati_ipm backend allocates is
// sized from one OcpTree, once, so its iteration loop never allocates.
//
// Node n carries the variables w_n = (u_n, x_n): nu controls, then nx states
// that the dynamics determine from the parent's variables and the controls,
//   x_n = A_n w_parent + B_n u_n + b_n          (linearised: tree_qp.h).
// A root (parent -1) has no free parent: x_n = B_n u_n + b_n. In the
// decision-theoretic OCP (equ:decision_theoretic_opt_probl with the layout of
// ocp/horizon.h) node n is support point i with
//   u_n = u_{i-1},  x_n = x_i,
// so that the "state" a child sees, w_parent = (u_{i-1}, x_i), carries the
// previous input that J_comf, the steering-rate term and J_mpcc reach back
// to; the shared segment C is a chain from the root (support point k + 1;
// x_k and u_{k-1} are pinned, hence fixed) to support point 2k, where it
// splits into the M branch chains.
//
// General rows are the constraint rows other than the dynamics. Row r of
// node n is a function of the stacked z_n = (w_parent, w_n) (parent part
// first; a root's z_n is w_n); OcpTree records the positions in z_n of its
// structurally non-zero entries. A row is an equality (no slack: D_r = 0 in
// tree_riccati.h) only at a root; every other row is condensed into its
// node's block.

#include <string>
#include <vector>

namespace dtmpc::riccati {

class OcpTree {
 public:
  struct Node {
    int parent = -1;  ///< index of the parent node, -1 for a root
    int nu = 0;       ///< controls u (free)
    int nx = 0;       ///< states x (determined by the dynamics)
    int stage = 0;    ///< label: support point i
    int branch = -1;  ///< label: maneuver branch, -1 for the shared segment
    // Set by finalize():
    int first_var = 0;  ///< offset of w_n in the variable vector (all nodes' w in node order)
    int first_dyn = 0;  ///< offset of its nx dynamics rows
    int first_row = 0;  ///< its general rows are first_row .. first_row + num_rows - 1
    int num_rows = 0;
    std::vector<int> children;
  };
  struct Row {
    int node = 0;
    bool equality = false;  ///< an equality row (only at a root)
    int first_entry = 0;    ///< its entries are first_entry .. first_entry + num_entries - 1
    int num_entries = 0;
  };

  /// Adds a node; `parent` must be an earlier node or -1. Returns its index.
  int add_node(int parent, int nu, int nx, int stage = 0, int branch = -1);
  /// Adds a general row of `node` over the given positions of z_node
  /// (0 <= pos < nw(parent) + nw(node), distinct). Rows must be added node
  /// by node, in node order. Returns the row index.
  int add_row(int node, bool equality, const std::vector<int>& positions);
  /// Checks the tree (throws std::invalid_argument naming the defect) and
  /// sets the offsets. Call once, after the last add_*.
  void finalize();

  const std::vector<Node>& nodes() const { return nodes_; }
  const Node& node(int n) const { return nodes_[n]; }
  const std::vector<Row>& rows() const { return rows_; }
  const Row& row(int r) const { return rows_[r]; }
  /// Position in z_node of entry e.
  int entry_position(int e) const { return entry_pos_[e]; }
  int num_nodes() const { return static_cast<int>(nodes_.size()); }
  int num_rows() const { return static_cast<int>(rows_.size()); }
  int num_entries() const { return static_cast<int>(entry_pos_.size()); }
  int num_vars() const { return num_vars_; }  ///< sum of nw over the nodes
  int num_dyn() const { return num_dyn_; }    ///< sum of nx over the nodes
  int nw(int n) const { return n < 0 ? 0 : nodes_[n].nu + nodes_[n].nx; }
  /// Dimension of z_node = (w_parent, w_node).
  int nz(int n) const { return nw(nodes_[n].parent) + nw(n); }
  /// Largest nu and nx over the nodes, and whether every node has exactly
  /// (nu, nx) = (NU, NX) (the fixed-size instantiations need it).
  bool uniform(int nu, int nx) const;
  bool finalized() const { return finalized_; }
  /// One line: nodes, roots, leaves, variables, dynamics rows, general rows.
  std::string describe() const;

 private:
  std::vector<Node> nodes_;
  std::vector<Row> rows_;
  std::vector<int> entry_pos_;
  int num_vars_ = 0;
  int num_dyn_ = 0;
  bool finalized_ = false;
};

}  // namespace dtmpc::riccati
