#include "dtmpc/dds/plan_feed.h"

#include "dtmpc/dds/adapter.h"
#include "dtmpc/dds/qos.h"
#include "dtmpc/dds/topics.h"
#include "dtmpc/io/run_log.h"
#include "dtmpc/ocp/ocp_problem.h"

namespace dtmpc::dds {

struct PlanFeed::Impl {
  RunConfig config;
  OnRecord on_record;
  OnReject on_reject;
  Entity participant;
  Reader<msg::Plan> plans;
  Entity waitset;
};

PlanFeed::PlanFeed(dds_domainid_t domain, const RunConfig& config, OnRecord on_record,
                   OnReject on_reject)
    : impl_(std::make_unique<Impl>()) {
  impl_->config = config;
  impl_->on_record = std::move(on_record);
  impl_->on_reject = std::move(on_reject);
  impl_->participant = make_participant(domain);
  const QosPtr qos = ros_qos();
  impl_->plans = Reader<msg::Plan>(impl_->participant.get(), ros_topic(topics::kPlan), qos.get());
  impl_->waitset = Entity(dds_create_waitset(impl_->participant.get()), "dds_create_waitset");
  const dds_entity_t cond = check(dds_create_readcondition(impl_->plans.entity(), DDS_ANY_STATE),
                                  "dds_create_readcondition");
  check(dds_waitset_attach(impl_->waitset.get(), cond, 0), "dds_waitset_attach");
  thread_ = std::thread([this] { loop(); });
}

PlanFeed::~PlanFeed() {
  stop_.store(true);
  (void)dds_waitset_set_trigger(impl_->waitset.get(), true);
  if (thread_.joinable()) thread_.join();
}

int PlanFeed::nodes() const { return static_cast<int>(impl_->plans.matched()); }

void PlanFeed::loop() {
  const int nx = mpcc_state_dim(impl_->config.loop.planner_model);
  const dds_duration_t poll = std::chrono::nanoseconds(kPoll).count();
  while (!stop_.load()) {
    // A failing wait (the participant is going) ends the feed rather than spinning.
    if (dds_waitset_wait(impl_->waitset.get(), nullptr, 0, poll) < 0) return;
    if (stop_.load()) return;
    impl_->plans.take_all([&](const msg::Plan& m, const dds_sample_info_t&) {
      PlannerStep step;
      int index = -1;
      std::string error;
      if (!decode(m, impl_->config, &step, &index, &error)) {
        ++rejected_;
        if (impl_->on_reject) impl_->on_reject("/dtmpc/plan: " + error);
        return;
      }
      ++received_;
      if (impl_->on_record) impl_->on_record(step_to_json(step, nx), index);
    });
  }
}

}  // namespace dtmpc::dds
