#include "dtmpc/dds/plan_feed.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <optional>

#include "dtmpc/dds/adapter.h"
#include "dtmpc/dds/input_reader.h"
#include "dtmpc/dds/qos.h"
#include "dtmpc/dds/topics.h"
#include "dtmpc/runlog/run_log.h"

namespace dtmpc::dds {
namespace {

/// Stamps closer than this are the same stamp (builtin_interfaces/Time resolves 1 ns).
constexpr double kSameStamp = 1e-6;

template <class M>
void remember(std::deque<M>* history, M m) {
  history->push_back(std::move(m));
  if (history->size() > PlanFeed::kInputHistory) history->pop_front();
}

/// Whether a sample stamped at or after t has been seen: the topic's input for stamp t is then
/// known (samples of one writer arrive in order).
template <class M>
bool settled(const std::deque<M>& history, double t) {
  return !history.empty() && history.back().time_s >= t - kSameStamp;
}

/// The latest of `history` stamped at or before t.
template <class M>
const M* latest_until(const std::deque<M>& history, double t) {
  const M* best = nullptr;
  for (const M& m : history) {
    if (m.time_s <= t + kSameStamp && (!best || m.time_s >= best->time_s)) best = &m;
  }
  return best;
}

}  // namespace

struct PlanFeed::Impl {
  RunConfig config;
  InputSchema schema;
  OnRecord on_record;
  OnReject on_reject;
  Entity participant;
  Reader<msg::Plan> plans;
  // The node's inputs (dds/input_reader.h): from any publisher.
  InputReader<msg::EgoState> ego;
  InputReader<msg::ObjectList> objects;
  InputReader<msg::Visibility> visibility;
  Entity waitset;
  std::deque<EgoMeasurement> ego_seen;
  std::deque<ObjectsMeasurement> objects_seen;
  std::deque<VisibilityMeasurement> visibility_seen;
  /// Plans taken but not yet forwarded, oldest first, with when they were taken.
  struct Pending {
    PlannerStep step;
    ReplanRecord record;  ///< as the wire carried it
    PlanSource source;
    std::chrono::steady_clock::time_point taken;
  };
  std::deque<Pending> pending;

  void take_inputs();
  /// Whether every input topic with a matched writer has delivered its sample for the plan's
  /// stamp. Samples of different writers are not ordered: a plan may overtake the inputs it
  /// was made from (a lost input packet is resent after the plan arrives).
  bool inputs_settled(const PlannerStep& step) const;
  /// What the plan `step` was made from, when the inputs of its stamp are known.
  std::optional<Perception> perception_of(const PlannerStep& step) const;
};

PlanFeed::PlanFeed(dds_domainid_t domain, const Scenario& scenario, OnRecord on_record,
                   OnReject on_reject)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.config = scenario.config;
  m.schema = InputSchema::of(scenario);
  m.on_record = std::move(on_record);
  m.on_reject = std::move(on_reject);
  m.participant = make_participant(domain);
  const QosPtr qos = ros_qos();
  m.plans = Reader<msg::Plan>(m.participant.get(), ros_topic(topics::kPlan), qos.get());
  // Transient-local reliable readers: the simulator's writers keep their last sample, so a feed
  // that joins after a replan's inputs were written still receives them.
  constexpr Durability kLatched = Durability::kTransientLocal;
  m.ego = InputReader<msg::EgoState>(m.participant.get(), ros_topic(topics::kEgoState), kLatched);
  m.objects =
      InputReader<msg::ObjectList>(m.participant.get(), ros_topic(topics::kObjects), kLatched);
  m.visibility =
      InputReader<msg::Visibility>(m.participant.get(), ros_topic(topics::kVisibility), kLatched);
  m.waitset = Entity(dds_create_waitset(m.participant.get()), "dds_create_waitset");
  for (dds_entity_t reader : {m.plans.entity(), m.ego.reliable_entity(), m.ego.best_effort_entity(),
                              m.objects.reliable_entity(), m.objects.best_effort_entity(),
                              m.visibility.reliable_entity(), m.visibility.best_effort_entity()}) {
    const dds_entity_t cond =
        check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition");
    check(dds_waitset_attach(m.waitset.get(), cond, 0), "dds_waitset_attach");
  }
  thread_ = std::thread([this] { loop(); });
}

PlanFeed::~PlanFeed() {
  stop_.store(true);
  (void)dds_waitset_set_trigger(impl_->waitset.get(), true);
  if (thread_.joinable()) thread_.join();
}

int PlanFeed::nodes() const { return static_cast<int>(impl_->plans.matched()); }

void PlanFeed::Impl::take_inputs() {
  // Samples the node would reject are left out (its diagnostics report them).
  std::string error;
  ego.take_all([&](const msg::EgoState& s, const dds_sample_info_t&) {
    EgoMeasurement e;
    if (decode(s, schema, &e, &error)) remember(&ego_seen, std::move(e));
  });
  objects.take_all([&](const msg::ObjectList& s, const dds_sample_info_t&) {
    ObjectsMeasurement o;
    if (decode(s, schema, &o, &error)) remember(&objects_seen, std::move(o));
  });
  visibility.take_all([&](const msg::Visibility& s, const dds_sample_info_t&) {
    VisibilityMeasurement v;
    if (decode(s, schema, &v, &error)) remember(&visibility_seen, std::move(v));
  });
}

bool PlanFeed::Impl::inputs_settled(const PlannerStep& step) const {
  const double t = step.time_s;
  return (ego.matched() == 0 || settled(ego_seen, t)) &&
         (objects.matched() == 0 || settled(objects_seen, t)) &&
         (visibility.matched() == 0 || settled(visibility_seen, t));
}

std::optional<Perception> PlanFeed::Impl::perception_of(const PlannerStep& step) const {
  const EgoMeasurement* e = nullptr;
  for (const EgoMeasurement& m : ego_seen) {
    if (std::abs(m.time_s - step.time_s) < kSameStamp) e = &m;
  }
  if (!e) return std::nullopt;
  Perception p;
  p.time_s = e->time_s;
  p.ego_state = e->state;
  if (const ObjectsMeasurement* o = latest_until(objects_seen, step.time_s)) p.objects = o->objects;
  if (const VisibilityMeasurement* v = latest_until(visibility_seen, step.time_s)) {
    p.ego_visible_m = v->ego_visible_m;
    p.crossing_visible_m = v->crossing_visible_m;
  }
  return p;
}

void PlanFeed::loop() {
  Impl& m = *impl_;
  using Clock = std::chrono::steady_clock;
  const auto wait =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(kInputWaitS));
  // Forwards the pending plans in order while the oldest one's inputs are known or its wait
  // is over (then with what is known: no "perception" if its EgoState never came).
  const auto forward = [&](Clock::time_point now) {
    while (!m.pending.empty()) {
      Impl::Pending& p = m.pending.front();
      if (!m.inputs_settled(p.step) && now - p.taken < wait) return;
      nlohmann::json record = plan_record_to_json(p.step, p.record, m.config);
      if (const std::optional<Perception> perception = m.perception_of(p.step)) {
        record["perception"] = perception_record_to_json(*perception, p.step);
      }
      ++received_;
      if (m.on_record) m.on_record(record, p.source);
      m.pending.pop_front();
    }
  };
  while (!stop_.load()) {
    // A failing wait (the participant is going) ends the feed rather than spinning. The
    // destructor's trigger wakes the wait; the timeout bounds a missed wake-up and, while a
    // plan waits for its inputs, the wait.
    dds_duration_t timeout = DDS_SECS(1);
    if (!m.pending.empty()) {
      const auto left = m.pending.front().taken + wait - Clock::now();
      timeout = std::max<dds_duration_t>(
          DDS_MSECS(1), std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
    }
    if (dds_waitset_wait(m.waitset.get(), nullptr, 0, timeout) < 0) return;
    if (stop_.load()) return;
    m.take_inputs();
    m.plans.take_all([&](const msg::Plan& s, const dds_sample_info_t& info) {
      Impl::Pending p;
      p.source.publication = info.publication_handle;
      p.taken = Clock::now();
      std::string error;
      if (!decode(s, m.config, &p.step, &p.record, &error)) {
        ++rejected_;
        if (m.on_reject) m.on_reject("/dtmpc/plan: " + error);
        return;
      }
      p.source.index = p.record.index;
      m.pending.push_back(std::move(p));
    });
    forward(Clock::now());
  }
}

}  // namespace dtmpc::dds
