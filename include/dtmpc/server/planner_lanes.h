#pragma once
// Fair scheduling of the dashboard's planning work: at most `lanes` runs
// compute a replan at the same time, and waiting runs are served in arrival
// order (a ticket lock). A run holds a lane for one replan and its ticks and
// gives it back before it waits (real-time pacing, pause), so runs of a
// compare or race alternate replan by replan and each solve meets the same
// machine load; the solve times of a race are comparable, and a run never
// waits for another run's whole simulation.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>

namespace dtmpc::server {

class PlannerLanes {
 public:
  explicit PlannerLanes(int lanes) : lanes_(lanes < 1 ? 1 : lanes) {}

  /// Blocks until a lane is free and every earlier caller has been served;
  /// false (no lane taken) as soon as `cancelled()` is true (checked on every
  /// wake-up; call wake_all() after making it true).
  bool acquire(const std::function<bool()>& cancelled);
  void release();
  /// Wakes waiters so they re-check their cancellation.
  void wake_all();

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  const int lanes_;
  int busy_ = 0;
  std::uint64_t next_ticket_ = 0;
  std::deque<std::uint64_t> waiting_;  ///< tickets in arrival order
};

}  // namespace dtmpc::server
