#include "dtmpc/server/sse_broadcaster.h"

#include <algorithm>
#include <cmath>

namespace dtmpc::server {

std::vector<SseDelivery> SseClient::wait(std::chrono::milliseconds timeout,
                                         std::size_t max_events) {
  std::unique_lock lock(mutex_);
  cv_.wait_for(lock, timeout, [&] { return closed_ || !replay_.empty() || !live_.empty(); });
  std::vector<SseDelivery> out;
  if (closed_) return out;
  while (!replay_.empty() && out.size() < max_events) {
    out.push_back({std::move(replay_.front()), true});
    replay_.pop_front();
  }
  while (replay_.empty() && !live_.empty() && out.size() < max_events) {
    out.push_back({std::move(live_.front()), false});
    live_.pop_front();
  }
  return out;
}

bool SseClient::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

std::string SseClient::close_reason() const {
  std::lock_guard lock(mutex_);
  return close_reason_;
}

void SseClient::close(const std::string& reason) {
  {
    std::lock_guard lock(mutex_);
    if (!closed_) {
      closed_ = true;
      close_reason_ = reason;
      replay_.clear();
      live_.clear();
    }
  }
  cv_.notify_all();
  // Outside the client's lock: the broadcaster locks itself first, then clients.
  owner_->forget(this);
}

SseBroadcaster::SseBroadcaster(BroadcasterOptions options) : options_(options) {
  latency_us_.reserve(kLatencySamples);
}

std::uint64_t SseBroadcaster::publish(std::string_view type, int run_id, std::string_view data,
                                      SteadyClock::time_point made) {
  auto event = std::make_shared<SseEvent>();
  event->run_id = run_id;
  event->made = made;
  std::lock_guard lock(mutex_);
  if (shut_down_) return 0;
  event->id = ++last_id_;
  event->published = SteadyClock::now();
  const std::string id = std::to_string(event->id);
  std::string& f = event->frame;
  f.reserve(data.size() + type.size() + id.size() + 24);
  f.append("id: ").append(id).append("\nevent: ").append(type).append("\ndata: ");
  f.append(data).append("\n\n");
  history_bytes_ += f.size();
  SseEventPtr shared = std::move(event);
  history_.push_back(shared);
  evict_locked();
  std::vector<std::shared_ptr<SseClient>> overflowed;
  for (const std::shared_ptr<SseClient>& c : clients_) {
    {
      std::lock_guard client_lock(c->mutex_);
      if (c->closed_) continue;
      if (c->live_.size() >= options_.client_queue_events) {
        c->closed_ = true;
        c->close_reason_ = "lagging";
        c->replay_.clear();
        c->live_.clear();
        overflowed.push_back(c);
      } else {
        c->live_.push_back(shared);
      }
    }
    c->cv_.notify_one();
  }
  if (!overflowed.empty()) {
    lagging_ += overflowed.size();
    std::erase_if(clients_, [&](const std::shared_ptr<SseClient>& c) {
      return std::find(overflowed.begin(), overflowed.end(), c) != overflowed.end();
    });
  }
  return shared->id;
}

std::shared_ptr<SseClient> SseBroadcaster::subscribe(std::uint64_t after) {
  std::lock_guard lock(mutex_);
  if (shut_down_ || clients_.size() >= options_.max_clients) {
    ++refused_;
    return nullptr;
  }
  if (after > last_id_) after = 0;
  std::shared_ptr<SseClient> client(new SseClient(this));
  const auto first =
      std::upper_bound(history_.begin(), history_.end(), after,
                       [](std::uint64_t id, const SseEventPtr& e) { return id < e->id; });
  client->replay_.assign(first, history_.end());
  client->first_id_ = client->replay_.empty() ? last_id_ + 1 : client->replay_.front()->id;
  clients_.push_back(client);
  return client;
}

void SseBroadcaster::mark_run_finished(int run_id) {
  std::lock_guard lock(mutex_);
  finished_runs_.push_back(run_id);
  evict_locked();
}

void SseBroadcaster::evict_locked() {
  while (history_bytes_ > options_.history_bytes && !finished_runs_.empty()) {
    const int victim = finished_runs_.front();
    finished_runs_.erase(finished_runs_.begin());
    std::erase_if(history_, [&](const SseEventPtr& e) {
      if (e->run_id != victim) return false;
      history_bytes_ -= e->frame.size();
      return true;
    });
  }
}

void SseBroadcaster::shutdown() {
  std::vector<std::shared_ptr<SseClient>> clients;
  {
    std::lock_guard lock(mutex_);
    shut_down_ = true;
    clients.swap(clients_);
  }
  for (const std::shared_ptr<SseClient>& c : clients) c->close("server shutting down");
}

void SseBroadcaster::forget(const SseClient* client) {
  std::lock_guard lock(mutex_);
  std::erase_if(clients_, [&](const std::shared_ptr<SseClient>& c) { return c.get() == client; });
}

void SseBroadcaster::note_disconnect() {
  std::lock_guard lock(mutex_);
  ++disconnects_;
}

void SseBroadcaster::note_delivery(const SseEvent& event, SteadyClock::time_point written) {
  const float us = std::chrono::duration<float, std::micro>(written - event.made).count();
  const float queued = std::chrono::duration<float, std::micro>(written - event.published).count();
  std::lock_guard lock(latency_mutex_);
  if (latency_us_.size() < kLatencySamples) {
    latency_us_.push_back(us);
    queued_us_.push_back(queued);
  } else {
    latency_us_[latency_next_] = us;
    queued_us_[latency_next_] = queued;
  }
  latency_next_ = (latency_next_ + 1) % kLatencySamples;
}

std::uint64_t SseBroadcaster::last_id() const {
  std::lock_guard lock(mutex_);
  return last_id_;
}

BroadcasterStats SseBroadcaster::stats() const {
  BroadcasterStats s;
  {
    std::lock_guard lock(mutex_);
    s.clients = clients_.size();
    s.last_id = last_id_;
    s.history_events = history_.size();
    s.history_bytes = history_bytes_;
    s.refused = refused_;
    s.lagging = lagging_;
    s.disconnects = disconnects_;
  }
  std::vector<float> v, q;
  {
    std::lock_guard lock(latency_mutex_);
    v = latency_us_;
    q = queued_us_;
  }
  s.latency_samples = v.size();
  auto summarize = [](std::vector<float>& x, double* median, double* p95, double* max) {
    if (x.empty()) return;
    std::sort(x.begin(), x.end());
    auto at = [&](double f) {
      return x[static_cast<std::size_t>(std::lround(f * (x.size() - 1)))];
    };
    *median = at(0.5);
    *p95 = at(0.95);
    *max = x.back();
  };
  summarize(v, &s.latency_median_us, &s.latency_p95_us, &s.latency_max_us);
  summarize(q, &s.queued_median_us, &s.queued_p95_us, &s.queued_max_us);
  return s;
}

}  // namespace dtmpc::server
