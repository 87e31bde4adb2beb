#pragma once
// A smooth nonlinear program
//   min f(x)  s.t.  g_l <= g(x) <= g_u,  x_l <= x <= x_u,
// with sparse first and second derivatives: the interface every solver
// backend consumes (Ipopt directly; NLopt and Ceres through adapters).
// Infinite bounds are +-kInfinity. Evaluation functions return false when
// the value is not finite at x (solvers then shorten the step).
//
// A least-squares backend (Ceres) needs more than f: the objective as
// residuals and the constraints as small blocks. An Nlp that can say so
// returns its LeastSquaresForm (ocp/least_squares_form.h); the others return
// nullptr and such a backend reports kInvalidProblem for them.

#include <limits>
#include <string>
#include <vector>

namespace dtmpc {

struct LeastSquaresForm;

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Coordinates of the structurally non-zero entries of a sparse matrix.
struct SparsityPattern {
  std::vector<int> rows;
  std::vector<int> cols;
  int nnz() const { return static_cast<int>(rows.size()); }
};

class Nlp {
 public:
  virtual ~Nlp() = default;
  virtual std::string name() const = 0;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  virtual void get_bounds(double* x_l, double* x_u, double* g_l, double* g_u) const = 0;
  virtual void get_initial_guess(double* x) const = 0;
  /// Warm-start multipliers (constraint multipliers lambda and bound
  /// multipliers z_l, z_u >= 0), if the problem has them.
  virtual bool get_initial_multipliers(double* lambda, double* z_l, double* z_u) const {
    (void)lambda;
    (void)z_l;
    (void)z_u;
    return false;
  }
  virtual bool eval_f(const double* x, double* f) = 0;
  virtual bool eval_grad_f(const double* x, double* grad) = 0;
  virtual bool eval_g(const double* x, double* g) = 0;
  virtual const SparsityPattern& jacobian_pattern() const = 0;
  virtual bool eval_jacobian(const double* x, double* values) = 0;
  /// Lower triangle (row >= col) of the Hessian of the Lagrangian.
  virtual const SparsityPattern& hessian_pattern() const = 0;
  /// values = sigma * d^2 f + sum_j lambda_j d^2 g_j on hessian_pattern().
  virtual bool eval_hessian(const double* x, double sigma, const double* lambda,
                            double* values) = 0;
  /// The same problem as residual and constraint blocks over these variables
  /// and bounds, or nullptr when the problem has no such form.
  virtual const LeastSquaresForm* least_squares_form() const { return nullptr; }
  /// Called once with the solver's final point and multipliers.
  virtual void finalize(const double* x, const double* lambda, const double* z_l,
                        const double* z_u) {
    (void)x;
    (void)lambda;
    (void)z_l;
    (void)z_u;
  }
};

}  // namespace dtmpc
