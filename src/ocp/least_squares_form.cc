#include "dtmpc/ocp/least_squares_form.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace dtmpc {
namespace {

std::string check_variables(const std::vector<int>& vars, int n, const std::string& what) {
  if (vars.empty()) return what + " has no variable";
  for (size_t i = 0; i < vars.size(); ++i) {
    if (vars[i] < 0 || vars[i] >= n) return what + " names variable " + std::to_string(vars[i]);
    if (std::find(vars.begin(), vars.begin() + i, vars[i]) != vars.begin() + i) {
      return what + " lists variable " + std::to_string(vars[i]) + " twice";
    }
  }
  return {};
}

}  // namespace

std::string LeastSquaresForm::validate(int num_variables) const {
  for (size_t b = 0; b < residuals.size(); ++b) {
    const ResidualBlock& r = residuals[b];
    const std::string what = "residual block " + std::to_string(b);
    if (std::string e = check_variables(r.variables, num_variables, what); !e.empty()) return e;
    if (r.num_residuals < 1) return what + " has no residual";
    if (!r.eval) return what + " has no evaluation function";
    if (r.loss == Loss::kCauchy && !(r.loss_scale > 0.0)) return what + " has a loss scale <= 0";
  }
  for (size_t c = 0; c < constraints.size(); ++c) {
    const ConstraintBlock& k = constraints[c];
    const std::string what = "constraint block " + std::to_string(c);
    if (std::string e = check_variables(k.variables, num_variables, what); !e.empty()) return e;
    if (k.lower.empty() || k.lower.size() != k.upper.size()) return what + " has bad bound sizes";
    if (!k.eval) return what + " has no evaluation function";
    if (k.soft_weight < 0.0 || !std::isfinite(k.soft_weight)) return what + " has a bad weight";
    for (size_t r = 0; r < k.lower.size(); ++r) {
      if (k.lower[r] > k.upper[r]) return what + " has lower > upper";
    }
  }
  return {};
}

}  // namespace dtmpc
