#include "dtmpc/server/planner_lanes.h"

#include <algorithm>

namespace dtmpc::server {

bool PlannerLanes::acquire(const std::function<bool()>& cancelled) {
  std::unique_lock lock(mutex_);
  const std::uint64_t ticket = next_ticket_++;
  waiting_.push_back(ticket);
  cv_.wait(lock, [&] { return cancelled() || (busy_ < lanes_ && waiting_.front() == ticket); });
  waiting_.erase(std::find(waiting_.begin(), waiting_.end(), ticket));
  if (cancelled()) {
    cv_.notify_all();  // the next ticket may now be at the front
    return false;
  }
  ++busy_;
  cv_.notify_all();  // another lane may be free for the next ticket
  return true;
}

void PlannerLanes::release() {
  {
    std::lock_guard lock(mutex_);
    --busy_;
  }
  cv_.notify_all();
}

void PlannerLanes::wake_all() {
  { std::lock_guard lock(mutex_); }
  cv_.notify_all();
}

}  // namespace dtmpc::server
