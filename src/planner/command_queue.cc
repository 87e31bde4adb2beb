#include "dtmpc/planner/command_queue.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace dtmpc {

void clip_pinned_at_standstill(double v0, double sample_time_s, std::vector<double>* pinned) {
  double v = v0;
  for (size_t i = 0; i + kMpccInputDim <= pinned->size(); i += kMpccInputDim) {
    double& a = (*pinned)[i + InputIndex::kAccel];
    a = std::max(a, -v / sample_time_s);
    v = std::max(0.0, v + a * sample_time_s);
  }
}

CommandQueue::CommandQueue(const Planner& planner)
    : planner_(&planner), k_(planner.config().ocp.pinned_steps) {}

void CommandQueue::rebind(const Planner& planner) {
  if (planner.config().ocp.pinned_steps != k_) {
    throw std::invalid_argument("CommandQueue::rebind: the planner pins " +
                                std::to_string(planner.config().ocp.pinned_steps) +
                                " inputs, the queue " + std::to_string(k_));
  }
  planner_ = &planner;
}

void CommandQueue::hold(const std::vector<double>& x) {
  inputs_.clear();
  const std::vector<double> u = planner_->hold_input(x);
  for (int i = 0; i < k_; ++i) inputs_.push_back({u, false});
}

std::vector<double> CommandQueue::pinned(const std::vector<double>& x0) {
  constexpr int nu = kMpccInputDim;
  if (size() < k_) {
    std::vector<std::vector<double>> committed;
    for (const Command& c : inputs_) committed.push_back(c.input);
    const std::vector<double> from = planner_->predict_state(x0, committed);
    const std::vector<double> z = planner_->z_plan_inputs(from, k_ - size());
    for (size_t i = 0; i < z.size(); i += nu) {
      inputs_.push_back({std::vector<double>(z.begin() + i, z.begin() + i + nu), true});
    }
  }
  std::vector<double> out;
  for (int i = 0; i < k_; ++i)
    out.insert(out.end(), inputs_[i].input.begin(), inputs_[i].input.end());
  return out;
}

void CommandQueue::commit(const PlannerStep& step) {
  while (size() > k_) inputs_.pop_back();
  if (!step.committed()) return;
  for (int i = k_; i < 2 * k_; ++i) {
    const double* u = step.plan.input(0, i);
    inputs_.push_back({std::vector<double>(u, u + kMpccInputDim), false});
  }
}

CommandQueue::Command CommandQueue::pop() {
  if (inputs_.empty()) throw std::logic_error("CommandQueue::pop on an empty queue");
  Command c = std::move(inputs_.front());
  inputs_.pop_front();
  return c;
}

}  // namespace dtmpc
