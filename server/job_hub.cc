// job_hub.cc: live sample fan-out.
#include "server/job_hub.h"

namespace magfilt {

void JobChannel::publish_sample(const v1::Sample& s) {
  {
    std::lock_guard lk(mu_);
    if (closed_ || final_) return;
    buf_.push_back(s);
    last_seq_ = s.seq();
  }
  notify();
}

void JobChannel::mark_committed(int64_t seq) {
  std::lock_guard lk(mu_);
  committed_seq_ = std::max(committed_seq_, seq);
  // drop committed samples beyond the tail.
  while (!buf_.empty() && buf_.front().seq() <= committed_seq_ &&
         committed_seq_ - buf_.front().seq() >= int64_t(kCommittedTail)) {
    buf_.pop_front();
  }
}

void JobChannel::publish_job(const v1::Job& job, bool final) {
  {
    std::lock_guard lk(mu_);
    if (closed_ || final_) return;
    job_ = job;
    job_->clear_scene();
    ++version_;
    final_ = final;
  }
  notify();
}

void JobChannel::close() {
  {
    std::lock_guard lk(mu_);
    closed_ = true;
  }
  notify();
}

JobChannel::Poll JobChannel::poll(int64_t next_seq, int64_t seen_version,
                                  size_t max_samples) const {
  std::lock_guard lk(mu_);
  Poll p;
  p.version = version_;
  if (closed_) {
    p.closed = true;
    return p;
  }
  if (!final_ && version_ > seen_version && job_) p.job = job_;
  if (next_seq <= last_seq_) {
    int64_t first_mem = buf_.empty() ? last_seq_ + 1 : buf_.front().seq();
    if (next_seq < first_mem) {
      p.from_store = true;
    } else {
      for (size_t i = size_t(next_seq - first_mem);
           i < buf_.size() && p.samples.size() < max_samples; ++i) {
        p.samples.push_back(buf_[i]);
      }
    }
    return p;
  }
  if (final_) p.final_job = job_;
  return p;
}

int64_t JobChannel::version() const {
  std::lock_guard lk(mu_);
  return version_;
}

std::optional<v1::Sample> JobChannel::latest() const {
  std::lock_guard lk(mu_);
  if (buf_.empty()) return std::nullopt;
  return buf_.back();
}

int64_t JobChannel::subscribe(std::function<void()> wake) {
  std::lock_guard lk(mu_);
  int64_t t = next_token_++;
  subs_.emplace(t, std::move(wake));
  return t;
}

void JobChannel::unsubscribe(int64_t token) {
  std::lock_guard lk(mu_);
  subs_.erase(token);
}

void JobChannel::notify() {
  std::vector<std::function<void()>> wakes;
  {
    std::lock_guard lk(mu_);
    for (auto& [t, w] : subs_) wakes.push_back(w);
  }
  for (auto& w : wakes) w();
}

std::shared_ptr<JobChannel> JobHub::open(const std::string& id) {
  std::lock_guard lk(mu_);
  auto& ch = channels_[id];
  if (!ch) ch = std::make_shared<JobChannel>(id);
  if (closed_) ch->close();
  return ch;
}

std::shared_ptr<JobChannel> JobHub::find(const std::string& id) const {
  std::lock_guard lk(mu_);
  auto it = channels_.find(id);
  return it == channels_.end() ? nullptr : it->second;
}

void JobHub::erase(const std::string& id) {
  std::lock_guard lk(mu_);
  channels_.erase(id);
}

void JobHub::close_all() {
  std::map<std::string, std::shared_ptr<JobChannel>> all;
  {
    std::lock_guard lk(mu_);
    closed_ = true;
    all = channels_;
  }
  for (auto& [id, ch] : all) ch->close();
}

}  // namespace magfilt
