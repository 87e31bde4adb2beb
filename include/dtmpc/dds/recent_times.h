#pragma once
// The most recent wall times of one kind, for the latency figures of `dtmpc node` and
// `dtmpc sim --dds` (docs/ros2.md, "Measured figures"): bounded, so a node running for days keeps
// the last kCapacity of them only.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace dtmpc::dds {

class RecentTimes {
 public:
  static constexpr std::size_t kCapacity = 4096;

  void add(double ms) {
    if (ms_.size() < kCapacity) {
      ms_.push_back(ms);
    } else {
      ms_[next_] = ms;
      next_ = (next_ + 1) % kCapacity;
    }
  }
  std::size_t size() const { return ms_.size(); }
  bool empty() const { return ms_.empty(); }
  /// Nearest-rank q-quantile (q clamped to [0, 1]) of the kept times [ms]; NaN when none.
  double quantile(double q) const {
    if (ms_.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::vector<double> v = ms_;
    std::sort(v.begin(), v.end());
    const auto rank = static_cast<std::size_t>(std::ceil(std::clamp(q, 0.0, 1.0) * v.size()));
    return v[rank == 0 ? 0 : rank - 1];
  }

 private:
  std::vector<double> ms_;
  std::size_t next_ = 0;
};

}  // namespace dtmpc::dds
