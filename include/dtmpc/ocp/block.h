#pragma once
// Blocks: the unit of derivative evaluation in every transcription.
//
// A block is a function out = f(z) of a few local variables z (K of them,
// gathered from a plan) with R outputs: one cost term of one support point,
// or a group of constraint rows. Its functor is written once, templated on
// the scalar type; the block evaluates it with
//   double                                      values,
//   ceres::Jet<double, K>                       value and Jacobian (R x K),
//   ceres::Jet<ceres::Jet<double, KNL>, KNL>    the weighted Hessian
//                                               sum_r w_r d^2 out_r / dz^2
// where the Hessian is taken only over the KNL locals listed in
// Functor::kNonlinear. The functor guarantees that f is affine, with
// constant coefficients, in every other local (so those rows and columns of
// the Hessian vanish); tests/ocp checks each functor's claim against finite
// differences.
//
// Functor requirements:
//   static constexpr int kNumVars, kNumOutputs;         // <= kMaxBlockVars, kMaxBlockOutputs
//   static constexpr std::array<int, KNL> kNonlinear;   // ascending local indices
//   template <typename T> void operator()(const T* z, T* out) const;
// and, optionally, for a cost functor whose value is a Cauchy loss on one
// side of a local (see LocalCauchyBranch):
//   LocalCauchyBranch cauchy_branch() const;

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <stdexcept>

#include "dtmpc/core/scalar.h"
#include "dtmpc/costs/cost_templates.h"

namespace dtmpc {

/// Largest number of locals K and of outputs R of any block (the largest
/// block is h_dyn of the dynamic bicycle: K = 2 nx + nu = 17, R = nx = 7).
/// Every evaluation loop (ocp/weighted_cost.h, the transcriptions, the
/// evaluator) gathers locals and outputs into stack buffers of these sizes;
/// FunctorBlock, the only kind of Block, checks its functor against them at
/// compile time.
inline constexpr int kMaxBlockVars = 32;
inline constexpr int kMaxBlockOutputs = 16;

/// A cost block's declaration that below `branch.split` in its local `local`
/// its value is the Cauchy loss of the residual z_local - split:
///   J(z) = 1/2 branch.loss_scale log(1 + (z_local - split)^2)  (z_local < split).
/// A least-squares transcription (ocp/least_squares_ocp.h) writes such a block
/// as its own value-type residual above the split plus this robust loss below
/// it, from the declaration alone (J_drive: drive_cost_cauchy_branch()).
struct LocalCauchyBranch {
  int local = 0;
  CauchyBranch branch;
};

/// Gathers a block's locals: z[j] = values[sources[j]].
template <class Sources>
void gather_locals(const Sources& sources, const double* values, double* z) {
  for (size_t j = 0; j < sources.size(); ++j) z[j] = values[sources[j]];
}

class Block {
 public:
  virtual ~Block() = default;
  Block(const Block&) = delete;
  Block& operator=(const Block&) = delete;

  int num_vars() const { return num_vars_; }
  int num_outputs() const { return num_outputs_; }
  int num_nonlinear() const { return num_nonlinear_; }
  /// Local indices (into z) of the variables the Hessian is taken over.
  const int* nonlinear() const { return nonlinear_; }
  /// The functor's Cauchy branch, if it declares one.
  const std::optional<LocalCauchyBranch>& cauchy_branch() const { return cauchy_branch_; }

  /// out[R] = f(z).
  virtual void value(const double* z, double* out) const = 0;
  /// out[R] = f(z) and jac[R * K] (row-major) = df/dz.
  virtual void jacobian(const double* z, double* out, double* jac) const = 0;
  /// hess[KNL * KNL] (row-major, symmetric) = sum_r w[r] d^2 f_r / dz_nl^2.
  virtual void hessian(const double* z, const double* w, double* hess) const = 0;
  /// value(), jacobian() and hessian() together, in one nested-Jet pass over
  /// the KNL nonlinear locals (the columns of the other locals come from the
  /// cache of jacobian(), filled on the first call): out[R], jac[R * K]
  /// (row-major), hess[KNL * KNL] = sum_r w[r] d^2 f_r / dz_nl^2. Equal to the
  /// three calls up to rounding; about the cost of hessian() alone.
  virtual void evaluate(const double* z, const double* w, double* out, double* jac,
                        double* hess) const = 0;

 private:
  template <class F>
  friend class FunctorBlock;
  Block(int num_vars, int num_outputs, int num_nonlinear, const int* nonlinear,
        std::optional<LocalCauchyBranch> cauchy_branch)
      : num_vars_(num_vars),
        num_outputs_(num_outputs),
        num_nonlinear_(num_nonlinear),
        nonlinear_(nonlinear),
        cauchy_branch_(cauchy_branch) {}

  int num_vars_;
  int num_outputs_;
  int num_nonlinear_;
  const int* nonlinear_;
  std::optional<LocalCauchyBranch> cauchy_branch_;
};

template <class F>
class FunctorBlock final : public Block {
 public:
  static constexpr int K = F::kNumVars;
  static constexpr int R = F::kNumOutputs;
  static constexpr int KNL = static_cast<int>(F::kNonlinear.size());
  static_assert(K >= 1 && K <= kMaxBlockVars, "block has more locals than kMaxBlockVars");
  static_assert(R >= 1 && R <= kMaxBlockOutputs, "block has more outputs than kMaxBlockOutputs");

  explicit FunctorBlock(F f)
      : Block(K, R, KNL, F::kNonlinear.data(), cauchy_branch_of(f)), f_(std::move(f)) {}

  const F& functor() const { return f_; }

  // [[gnu::flatten]]: inline every Jet operation into these loops; GCC's
  // unit-growth limits otherwise leave them as calls in large translation units
  // (measured 5-7x slower). Defined below the class, out of line: a functor
  // whose block is instantiated once in a library (`extern template`, as
  // ocp/term_blocks.h does for the OCP's terms) is compiled there only.
  [[gnu::flatten]] void value(const double* z, double* out) const override;

  // The columns of the locals outside kNonlinear are constant (the functor
  // is affine in them with constant coefficients): the first call takes the
  // full Jet<K> and keeps them; later calls differentiate only the KNL
  // nonlinear locals (Jet<KNL>: 13 -> 4 directions for the kinematic
  // dynamics) and copy the constant columns.
  [[gnu::flatten]] void jacobian(const double* z, double* out, double* jac) const override;

  [[gnu::flatten]] void evaluate(const double* z, const double* w, double* out, double* jac,
                                 double* hess) const override;

  [[gnu::flatten]] void hessian(const double* z, const double* w, double* hess) const override;

 private:
  static std::optional<LocalCauchyBranch> cauchy_branch_of(const F& f) {
    if constexpr (requires { f.cauchy_branch(); }) {
      static_assert(R == 1, "a Cauchy branch is declared by scalar cost functors only");
      const LocalCauchyBranch b = f.cauchy_branch();
      if (b.local < 0 || b.local >= K) throw std::logic_error("Cauchy branch of a missing local");
      return b;
    } else {
      return std::nullopt;
    }
  }

  // The nested Jet of the Hessian passes: the inner and the outer derivative both
  // run over the KNL nonlinear locals (used only when KNL > 0).
  template <int N>
  using NestedJetOf = ceres::Jet<ceres::Jet<double, N>, N>;

  // oo[R] = f(z), seeded in both directions of the KNL nonlinear locals:
  // oo[r].a.a = out_r, oo[r].a.v[a] = d out_r / dz_nl[a] and
  // oo[r].v[a].v[b] = d^2 out_r / dz_nl[a] dz_nl[b]. A member template, so that
  // the explicit instantiation of the class (ocp/term_blocks.h) compiles it only
  // where evaluate() and hessian() use it.
  template <class J2>
  void nested_pass(const double* z, J2* oo) const {
    using J1 = decltype(J2::a);
    J2 zz[K];
    for (int i = 0; i < K; ++i) zz[i] = J2(J1(z[i]));
    for (int a = 0; a < KNL; ++a) {
      J2& v = zz[F::kNonlinear[a]];
      v.a.v[a] = 1.0;    // inner direction
      v.v[a] = J1(1.0);  // outer direction
    }
    f_(zz, oo);
  }

  // hess[KNL * KNL] = sum_r w[r] d^2 out_r / dz_nl^2 from a nested pass.
  template <class J2>
  static void weighted_hessian(const J2* oo, const double* w, double* hess) {
    for (int a = 0; a < KNL; ++a) {
      for (int b = 0; b < KNL; ++b) {
        double h = 0.0;
        for (int r = 0; r < R; ++r) h += w[r] * oo[r].v[a].v[b];
        hess[a * KNL + b] = h;
      }
    }
  }

  F f_;
  // Cache of the constant Jacobian columns (see jacobian()). A block is
  // evaluated by one thread at a time (each NLP owns its blocks).
  mutable std::array<double, R * K> constant_jacobian_{};
  mutable bool have_constant_columns_ = false;
};

template <class F>
void FunctorBlock<F>::value(const double* z, double* out) const {
  f_(z, out);
}

template <class F>
void FunctorBlock<F>::jacobian(const double* z, double* out, double* jac) const {
  if constexpr (KNL > 0 && KNL < K) {
    if (have_constant_columns_) {
      using J = ceres::Jet<double, KNL>;
      J zj[K];
      for (int i = 0; i < K; ++i) zj[i] = J(z[i]);
      for (int a = 0; a < KNL; ++a) zj[F::kNonlinear[a]].v[a] = 1.0;
      J oj[R];
      f_(zj, oj);
      std::copy(constant_jacobian_.begin(), constant_jacobian_.end(), jac);
      for (int r = 0; r < R; ++r) {
        out[r] = oj[r].a;
        for (int a = 0; a < KNL; ++a) jac[r * K + F::kNonlinear[a]] = oj[r].v[a];
      }
      return;
    }
  }
  using J = ceres::Jet<double, K>;
  J zj[K];
  for (int i = 0; i < K; ++i) zj[i] = J(z[i], i);
  J oj[R];
  f_(zj, oj);
  for (int r = 0; r < R; ++r) {
    out[r] = oj[r].a;
    for (int c = 0; c < K; ++c) jac[r * K + c] = oj[r].v[c];
  }
  if constexpr (KNL > 0 && KNL < K) {
    // Only the constant columns are read from the cache; the nonlinear ones
    // are overwritten on every later call.
    std::copy(jac, jac + R * K, constant_jacobian_.begin());
    have_constant_columns_ = true;
  }
}

template <class F>
void FunctorBlock<F>::evaluate(const double* z, const double* w, double* out, double* jac,
                               double* hess) const {
  if constexpr (KNL == 0) {
    jacobian(z, out, jac);
    (void)w;
    (void)hess;
  } else {
    if constexpr (KNL < K) {
      if (!have_constant_columns_) {
        jacobian(z, out, jac);  // fills the cache of the constant columns
      }
      std::copy(constant_jacobian_.begin(), constant_jacobian_.end(), jac);
    }
    NestedJetOf<KNL> oo[R];
    nested_pass(z, oo);
    for (int r = 0; r < R; ++r) {
      out[r] = oo[r].a.a;
      for (int a = 0; a < KNL; ++a) jac[r * K + F::kNonlinear[a]] = oo[r].a.v[a];
    }
    weighted_hessian(oo, w, hess);
  }
}

template <class F>
void FunctorBlock<F>::hessian(const double* z, const double* w, double* hess) const {
  if constexpr (KNL > 0) {
    NestedJetOf<KNL> oo[R];
    nested_pass(z, oo);
    weighted_hessian(oo, w, hess);
  } else {
    (void)z;
    (void)w;
    (void)hess;
  }
}

template <class F>
std::unique_ptr<Block> make_block(F f) {
  return std::make_unique<FunctorBlock<F>>(std::move(f));
}

}  // namespace dtmpc
