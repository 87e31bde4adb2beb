#pragma once
// Shared test problems for every solver backend, each a dense-enough Nlp
// with exact first and second derivatives and a least-squares form (for
// Ceres), with its known optimum.

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "dtmpc/ocp/least_squares_form.h"
#include "dtmpc/ocp/nlp.h"

namespace dtmpc::testing {

/// Dense patterns for small problems: every (row, col), lower Hessian triangle.
inline SparsityPattern dense_pattern(int rows, int cols) {
  SparsityPattern p;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      p.rows.push_back(r);
      p.cols.push_back(c);
    }
  }
  return p;
}
inline SparsityPattern lower_triangle(int n) {
  SparsityPattern p;
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c <= r; ++c) {
      p.rows.push_back(r);
      p.cols.push_back(c);
    }
  }
  return p;
}

/// Hock-Schittkowski problem 71 (Ipopt's C++ example):
///   min x1 x4 (x1 + x2 + x3) + x3
///   s.t. x1 x2 x3 x4 >= 25,  x1^2 + x2^2 + x3^2 + x4^2 = 40,  1 <= x <= 5,
/// from x0 = (1, 5, 5, 1); f* = 17.0140173 at (1, 4.743, 3.82115, 1.37941).
/// Least-squares form: f >= 4 on the box, so the value-type residual
/// r = sqrt(2 f) (1/2 r^2 = f) is exact there. Its derivative alone is a
/// rank-one Gauss-Newton model; like the OCP's value residuals
/// (ocp/least_squares_ocp.h, CostResiduals::kCurvature) the residual is
/// padded with zeros whose Jacobian rows L' complete the model's curvature to
/// psd(d^2 f - j1 j1'), so that Ceres sees the objective's Hessian.
class Hs071 final : public Nlp {
 public:
  static constexpr double kOptimum = 17.0140173;
  Hs071() : jac_(dense_pattern(2, 4)), hess_(lower_triangle(4)) {
    form_.residuals.push_back({{0, 1, 2, 3},
                               5,
                               LeastSquaresForm::Loss::kTrivial,
                               1.0,
                               [](const double* x, double* r, double* jac) {
                                 const double f = objective(x);
                                 for (int k = 0; k < 5; ++k) r[k] = 0.0;
                                 r[0] = std::sqrt(2.0 * f);
                                 if (jac) {
                                   double g[4];
                                   gradient(x, g);
                                   Eigen::Vector4d j1;
                                   for (int i = 0; i < 4; ++i) j1(i) = g[i] / r[0];
                                   const Eigen::Matrix4d M = hessian(x) - j1 * j1.transpose();
                                   Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(M);
                                   for (int i = 0; i < 4; ++i) jac[i] = j1(i);
                                   for (int k = 0; k < 4; ++k) {
                                     const double l =
                                         std::sqrt(std::max(eig.eigenvalues()(k), 0.0));
                                     for (int i = 0; i < 4; ++i)
                                       jac[4 * (k + 1) + i] = l * eig.eigenvectors()(i, k);
                                   }
                                 }
                                 return f > 0.0;
                               }});
    form_.constraints.push_back(
        {{0, 1, 2, 3}, {25.0}, {kInfinity}, 0.0, [](const double* x, double* g, double* jac) {
           g[0] = x[0] * x[1] * x[2] * x[3];
           if (jac) {
             jac[0] = x[1] * x[2] * x[3];
             jac[1] = x[0] * x[2] * x[3];
             jac[2] = x[0] * x[1] * x[3];
             jac[3] = x[0] * x[1] * x[2];
           }
           return true;
         }});
    form_.constraints.push_back(
        {{0, 1, 2, 3}, {40.0}, {40.0}, 0.0, [](const double* x, double* g, double* jac) {
           g[0] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
           if (jac) {
             for (int i = 0; i < 4; ++i) jac[i] = 2.0 * x[i];
           }
           return true;
         }});
  }
  static double objective(const double* x) { return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]; }
  static Eigen::Matrix4d hessian(const double* x) {
    Eigen::Matrix4d h = Eigen::Matrix4d::Zero();
    h(0, 0) = 2 * x[3];
    h(0, 1) = h(1, 0) = x[3];
    h(0, 2) = h(2, 0) = x[3];
    h(0, 3) = h(3, 0) = 2 * x[0] + x[1] + x[2];
    h(1, 3) = h(3, 1) = x[0];
    h(2, 3) = h(3, 2) = x[0];
    return h;
  }
  static void gradient(const double* x, double* g) {
    g[0] = x[3] * (2.0 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1.0;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
  }

  std::string name() const override { return "hs071"; }
  int num_variables() const override { return 4; }
  int num_constraints() const override { return 2; }
  void get_bounds(double* x_l, double* x_u, double* g_l, double* g_u) const override {
    for (int i = 0; i < 4; ++i) {
      x_l[i] = 1.0;
      x_u[i] = 5.0;
    }
    g_l[0] = 25.0;
    g_u[0] = kInfinity;
    g_l[1] = g_u[1] = 40.0;
  }
  void get_initial_guess(double* x) const override {
    x[0] = 1.0;
    x[1] = 5.0;
    x[2] = 5.0;
    x[3] = 1.0;
  }
  bool eval_f(const double* x, double* f) override {
    *f = objective(x);
    return true;
  }
  bool eval_grad_f(const double* x, double* g) override {
    gradient(x, g);
    return true;
  }
  bool eval_g(const double* x, double* g) override {
    double* no_jac = nullptr;
    form_.constraints[0].eval(x, &g[0], no_jac);
    form_.constraints[1].eval(x, &g[1], no_jac);
    return true;
  }
  const SparsityPattern& jacobian_pattern() const override { return jac_; }
  bool eval_jacobian(const double* x, double* v) override {
    double g;
    form_.constraints[0].eval(x, &g, v);
    form_.constraints[1].eval(x, &g, v + 4);
    return true;
  }
  const SparsityPattern& hessian_pattern() const override { return hess_; }
  bool eval_hessian(const double* x, double s, const double* l, double* v) override {
    // Lower triangle, row-major: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) ... (3,3).
    double h[4][4] = {};
    h[0][0] = s * 2 * x[3];
    h[1][0] = s * x[3];
    h[2][0] = s * x[3];
    h[3][0] = s * (2 * x[0] + x[1] + x[2]);
    h[3][1] = s * x[0];
    h[3][2] = s * x[0];
    h[1][0] += l[0] * x[2] * x[3];
    h[2][0] += l[0] * x[1] * x[3];
    h[2][1] += l[0] * x[0] * x[3];
    h[3][0] += l[0] * x[1] * x[2];
    h[3][1] += l[0] * x[0] * x[2];
    h[3][2] += l[0] * x[0] * x[1];
    for (int i = 0; i < 4; ++i) h[i][i] += 2.0 * l[1];
    int e = 0;
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c <= r; ++c) v[e++] = h[r][c];
    }
    return true;
  }
  const LeastSquaresForm* least_squares_form() const override { return &form_; }

 private:
  SparsityPattern jac_, hess_;
  LeastSquaresForm form_;
};

/// Rosenbrock's function min (1 - x1)^2 + 100 (x2 - x1^2)^2 from (-1.2, 1):
/// f* = 0 at (1, 1). Least squares: r = (sqrt(2) (1 - x1), sqrt(200) (x2 - x1^2)).
class Rosenbrock final : public Nlp {
 public:
  Rosenbrock() : hess_(lower_triangle(2)) {
    form_.residuals.push_back({{0, 1},
                               2,
                               LeastSquaresForm::Loss::kTrivial,
                               1.0,
                               [](const double* x, double* r, double* jac) {
                                 const double a = std::sqrt(2.0), b = std::sqrt(200.0);
                                 r[0] = a * (1.0 - x[0]);
                                 r[1] = b * (x[1] - x[0] * x[0]);
                                 if (jac) {
                                   jac[0] = -a;
                                   jac[1] = 0.0;
                                   jac[2] = -2.0 * b * x[0];
                                   jac[3] = b;
                                 }
                                 return true;
                               }});
  }
  std::string name() const override { return "rosenbrock"; }
  int num_variables() const override { return 2; }
  int num_constraints() const override { return 0; }
  void get_bounds(double* x_l, double* x_u, double*, double*) const override {
    x_l[0] = x_l[1] = -kInfinity;
    x_u[0] = x_u[1] = kInfinity;
  }
  void get_initial_guess(double* x) const override {
    x[0] = -1.2;
    x[1] = 1.0;
  }
  bool eval_f(const double* x, double* f) override {
    const double a = 1.0 - x[0], b = x[1] - x[0] * x[0];
    *f = a * a + 100.0 * b * b;
    return true;
  }
  bool eval_grad_f(const double* x, double* g) override {
    const double b = x[1] - x[0] * x[0];
    g[0] = -2.0 * (1.0 - x[0]) - 400.0 * x[0] * b;
    g[1] = 200.0 * b;
    return true;
  }
  bool eval_g(const double*, double*) override { return true; }
  const SparsityPattern& jacobian_pattern() const override { return jac_; }
  bool eval_jacobian(const double*, double*) override { return true; }
  const SparsityPattern& hessian_pattern() const override { return hess_; }
  bool eval_hessian(const double* x, double s, const double*, double* v) override {
    v[0] = s * (2.0 - 400.0 * x[1] + 1200.0 * x[0] * x[0]);
    v[1] = s * (-400.0 * x[0]);
    v[2] = s * 200.0;
    return true;
  }
  const LeastSquaresForm* least_squares_form() const override { return &form_; }

 private:
  SparsityPattern jac_, hess_;
  LeastSquaresForm form_;
};

/// A linear-quadratic MPC: the double integrator x = (p, v), u = a, t_s = 0.1,
///   min sum_{i=1}^{N-1} 1/2 x_i' Q x_i + sum_{i=0}^{N-1} 1/2 r u_i^2 + 1/2 x_N' Q_f x_N
///   s.t. x_{i+1} = A x_i + B u_i,  x_0 given,
/// with variables [u_0, x_1, u_1, x_2, ..., u_{N-1}, x_N]. Its optimum comes
/// in closed form from the discrete Riccati recursion (riccati()).
class LinearQuadraticMpc final : public Nlp {
 public:
  static constexpr int kSteps = 20;
  static constexpr int kStage = 3;  // u, p, v
  LinearQuadraticMpc() {
    A_ << 1.0, dt_, 0.0, 1.0;
    B_ << 0.5 * dt_ * dt_, dt_;
    Q_ = Eigen::Vector2d(1.0, 0.1).asDiagonal();
    Qf_ = 10.0 * Q_;
    x0_ << 1.0, 0.0;
    // Rows: 2 per step, x_{i+1} - A x_i - B u_i = 0.
    for (int i = 0; i < kSteps; ++i) {
      for (int c = 0; c < 2; ++c) {
        const int row = 2 * i + c;
        if (i > 0) {
          for (int k = 0; k < 2; ++k) add_jac(row, x(i - 1, k));
        }
        add_jac(row, u(i));
        add_jac(row, x(i, c));
      }
    }
    for (int v = 0; v < num_variables(); ++v) {
      hess_.rows.push_back(v);
      hess_.cols.push_back(v);
    }
    // Least-squares form: the stage costs as residuals, the dynamics as blocks.
    for (int i = 0; i < kSteps; ++i) {
      const Eigen::Matrix2d& W = i + 1 == kSteps ? Qf_ : Q_;
      const double wu = std::sqrt(r_), w0 = std::sqrt(W(0, 0)), w1 = std::sqrt(W(1, 1));
      form_.residuals.push_back({{u(i), x(i, 0), x(i, 1)},
                                 3,
                                 LeastSquaresForm::Loss::kTrivial,
                                 1.0,
                                 [wu, w0, w1](const double* z, double* r, double* jac) {
                                   r[0] = wu * z[0];
                                   r[1] = w0 * z[1];
                                   r[2] = w1 * z[2];
                                   if (jac) {
                                     for (int e = 0; e < 9; ++e) jac[e] = 0.0;
                                     jac[0] = wu;
                                     jac[4] = w0;
                                     jac[8] = w1;
                                   }
                                   return true;
                                 }});
      LeastSquaresForm::ConstraintBlock c;
      c.lower = c.upper = {0.0, 0.0};
      if (i == 0) {
        c.variables = {u(0), x(0, 0), x(0, 1)};
        c.eval = [this](const double* z, double* g, double* jac) {
          const Eigen::Vector2d next(z[1], z[2]);
          const Eigen::Vector2d h = next - A_ * x0_ - B_ * z[0];
          g[0] = h(0);
          g[1] = h(1);
          if (jac) {
            const double j[6] = {-B_(0), 1.0, 0.0, -B_(1), 0.0, 1.0};
            std::copy(j, j + 6, jac);
          }
          return true;
        };
      } else {
        c.variables = {x(i - 1, 0), x(i - 1, 1), u(i), x(i, 0), x(i, 1)};
        c.eval = [this](const double* z, double* g, double* jac) {
          const Eigen::Vector2d prev(z[0], z[1]), next(z[3], z[4]);
          const Eigen::Vector2d h = next - A_ * prev - B_ * z[2];
          g[0] = h(0);
          g[1] = h(1);
          if (jac) {
            const double j[10] = {-A_(0, 0), -A_(0, 1), -B_(0), 1.0, 0.0,
                                  -A_(1, 0), -A_(1, 1), -B_(1), 0.0, 1.0};
            std::copy(j, j + 10, jac);
          }
          return true;
        };
      }
      form_.constraints.push_back(std::move(c));
    }
  }
  static int u(int i) { return kStage * i; }
  static int x(int i, int c) { return kStage * i + 1 + c; }  ///< x_{i+1}, component c

  /// Optimal cost (without the constant 1/2 x_0' Q x_0) and first input,
  /// from P_N = Q_f, P_i = Q + A' P (A - B K), K = (r + B' P B)^-1 B' P A.
  void riccati(double* cost, double* u0) const {
    Eigen::Matrix2d P = Qf_;
    Eigen::RowVector2d K;
    for (int i = kSteps - 1; i >= 0; --i) {
      const double s = r_ + (B_.transpose() * P * B_)(0, 0);
      K = (B_.transpose() * P * A_) / s;
      const Eigen::Matrix2d Qi = i == 0 ? Eigen::Matrix2d::Zero() : Q_;
      P = Qi + A_.transpose() * P * (A_ - B_ * K);
    }
    *cost = 0.5 * x0_.dot(P * x0_);
    *u0 = -(K * x0_)(0);
  }

  std::string name() const override { return "lq_mpc"; }
  int num_variables() const override { return kStage * kSteps; }
  int num_constraints() const override { return 2 * kSteps; }
  void get_bounds(double* x_l, double* x_u, double* g_l, double* g_u) const override {
    for (int v = 0; v < num_variables(); ++v) {
      x_l[v] = -kInfinity;
      x_u[v] = kInfinity;
    }
    for (int r = 0; r < num_constraints(); ++r) g_l[r] = g_u[r] = 0.0;
  }
  void get_initial_guess(double* z) const override {
    for (int v = 0; v < num_variables(); ++v) z[v] = 0.0;
  }
  bool eval_f(const double* z, double* f) override {
    double s = 0.0;
    for (int i = 0; i < kSteps; ++i) {
      const Eigen::Matrix2d& W = i + 1 == kSteps ? Qf_ : Q_;
      const Eigen::Vector2d xi(z[x(i, 0)], z[x(i, 1)]);
      s += 0.5 * r_ * z[u(i)] * z[u(i)] + 0.5 * xi.dot(W * xi);
    }
    *f = s;
    return true;
  }
  bool eval_grad_f(const double* z, double* g) override {
    for (int i = 0; i < kSteps; ++i) {
      const Eigen::Matrix2d& W = i + 1 == kSteps ? Qf_ : Q_;
      g[u(i)] = r_ * z[u(i)];
      g[x(i, 0)] = W(0, 0) * z[x(i, 0)];
      g[x(i, 1)] = W(1, 1) * z[x(i, 1)];
    }
    return true;
  }
  bool eval_g(const double* z, double* g) override {
    for (int i = 0; i < kSteps; ++i) {
      const Eigen::Vector2d prev = i == 0 ? x0_ : Eigen::Vector2d(z[x(i - 1, 0)], z[x(i - 1, 1)]);
      const Eigen::Vector2d next(z[x(i, 0)], z[x(i, 1)]);
      const Eigen::Vector2d h = next - A_ * prev - B_ * z[u(i)];
      g[2 * i] = h(0);
      g[2 * i + 1] = h(1);
    }
    return true;
  }
  const SparsityPattern& jacobian_pattern() const override { return jac_; }
  bool eval_jacobian(const double*, double* v) override {
    std::copy(jac_values_.begin(), jac_values_.end(), v);
    return true;
  }
  const SparsityPattern& hessian_pattern() const override { return hess_; }
  bool eval_hessian(const double*, double s, const double*, double* v) override {
    for (int i = 0; i < kSteps; ++i) {
      const Eigen::Matrix2d& W = i + 1 == kSteps ? Qf_ : Q_;
      v[u(i)] = s * r_;
      v[x(i, 0)] = s * W(0, 0);
      v[x(i, 1)] = s * W(1, 1);
    }
    return true;
  }
  const LeastSquaresForm* least_squares_form() const override { return &form_; }

 private:
  void add_jac(int row, int col) {
    jac_.rows.push_back(row);
    jac_.cols.push_back(col);
    const int i = row / 2, c = row % 2;
    double v = 0.0;
    if (col == u(i)) {
      v = -B_(c);
    } else if (col == x(i, c)) {
      v = 1.0;
    } else if (i > 0 && col == x(i - 1, 0)) {
      v = -A_(c, 0);
    } else if (i > 0 && col == x(i - 1, 1)) {
      v = -A_(c, 1);
    }
    jac_values_.push_back(v);
  }
  double dt_ = 0.1;
  double r_ = 0.01;
  Eigen::Matrix2d A_, Q_, Qf_;
  Eigen::Vector2d B_, x0_;
  SparsityPattern jac_, hess_;
  std::vector<double> jac_values_;
  LeastSquaresForm form_;
};

/// An infeasible problem: min (x1 - 2)^2 + (x2 - 2)^2 s.t. x1^2 + x2^2 <= 1
/// and x1 + x2 >= 3 (the disk reaches x1 + x2 = sqrt(2) at most).
class Infeasible final : public Nlp {
 public:
  Infeasible() : jac_(dense_pattern(2, 2)), hess_(lower_triangle(2)) {
    form_.residuals.push_back({{0, 1},
                               2,
                               LeastSquaresForm::Loss::kTrivial,
                               1.0,
                               [](const double* x, double* r, double* jac) {
                                 const double a = std::sqrt(2.0);
                                 r[0] = a * (x[0] - 2.0);
                                 r[1] = a * (x[1] - 2.0);
                                 if (jac) {
                                   jac[0] = a;
                                   jac[1] = 0.0;
                                   jac[2] = 0.0;
                                   jac[3] = a;
                                 }
                                 return true;
                               }});
    form_.constraints.push_back(
        {{0, 1}, {-kInfinity}, {1.0}, 0.0, [](const double* x, double* g, double* jac) {
           g[0] = x[0] * x[0] + x[1] * x[1];
           if (jac) {
             jac[0] = 2.0 * x[0];
             jac[1] = 2.0 * x[1];
           }
           return true;
         }});
    form_.constraints.push_back(
        {{0, 1}, {3.0}, {kInfinity}, 0.0, [](const double* x, double* g, double* jac) {
           g[0] = x[0] + x[1];
           if (jac) jac[0] = jac[1] = 1.0;
           return true;
         }});
  }
  std::string name() const override { return "infeasible"; }
  int num_variables() const override { return 2; }
  int num_constraints() const override { return 2; }
  void get_bounds(double* x_l, double* x_u, double* g_l, double* g_u) const override {
    x_l[0] = x_l[1] = -10.0;
    x_u[0] = x_u[1] = 10.0;
    g_l[0] = -kInfinity;
    g_u[0] = 1.0;
    g_l[1] = 3.0;
    g_u[1] = kInfinity;
  }
  void get_initial_guess(double* x) const override { x[0] = x[1] = 0.5; }
  bool eval_f(const double* x, double* f) override {
    *f = (x[0] - 2.0) * (x[0] - 2.0) + (x[1] - 2.0) * (x[1] - 2.0);
    return true;
  }
  bool eval_grad_f(const double* x, double* g) override {
    g[0] = 2.0 * (x[0] - 2.0);
    g[1] = 2.0 * (x[1] - 2.0);
    return true;
  }
  bool eval_g(const double* x, double* g) override {
    g[0] = x[0] * x[0] + x[1] * x[1];
    g[1] = x[0] + x[1];
    return true;
  }
  const SparsityPattern& jacobian_pattern() const override { return jac_; }
  bool eval_jacobian(const double* x, double* v) override {
    v[0] = 2.0 * x[0];
    v[1] = 2.0 * x[1];
    v[2] = v[3] = 1.0;
    return true;
  }
  const SparsityPattern& hessian_pattern() const override { return hess_; }
  bool eval_hessian(const double*, double s, const double* l, double* v) override {
    v[0] = 2.0 * s + 2.0 * l[0];
    v[1] = 0.0;
    v[2] = 2.0 * s + 2.0 * l[0];
    return true;
  }
  const LeastSquaresForm* least_squares_form() const override { return &form_; }

  /// max(0, g - u, l - g) over both rows at x.
  static double violation(const double* x) {
    const double g0 = x[0] * x[0] + x[1] * x[1], g1 = x[0] + x[1];
    return std::max({0.0, g0 - 1.0, 3.0 - g1});
  }

 private:
  SparsityPattern jac_, hess_;
  LeastSquaresForm form_;
};

}  // namespace dtmpc::testing
