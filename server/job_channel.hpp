// The per-job event channel of the job manager (private to job_manager.cpp and job_watch.cpp).
#pragma once
#include <condition_variable>
#include <deque>
#include <limits>
#include <map>
#include <set>

#include "job_manager.hpp"

namespace gsph::server {

// Per-job event fan-out. The worker only appends (never blocks on a reader); progress and field
// events live in a bounded ring (a reader that falls behind skips to the newest), state changes
// are never dropped.
struct JobManager::Channel {
  std::mutex m;
  std::condition_variable cv;
  std::uint64_t nextSeq = 1;
  std::deque<JobEvent> ring;
  std::vector<JobEvent> states;
  std::size_t capacity = 1024;
  bool ended = false;
  std::optional<ProgressInfo> latest;
  std::multiset<std::pair<double, std::uint32_t>> fieldRequests;  // (interval, stride)
  std::atomic<std::uint32_t> fieldStride{0};                      // 0: nobody wants fields
  double fieldInterval = 1.0;
  std::chrono::steady_clock::time_point lastFrame{};
  // The two seqs just before the final state event, kept for the newest progress that a watcher
  // which did not get it is given at the end (Watch::addFinalProgress) and for the final field
  // frame that each field watcher gets from the newest snapshot (Watch::addFinalFrame); 0 while
  // the job runs.
  std::uint64_t finalProgressSeq = 0;
  std::uint64_t finalFrameSeq = 0;
  std::map<std::uint32_t, std::shared_ptr<const FieldFrameData>> finalFrames;  // by stride; null: no snapshot

  void push(JobEvent e) {  // needs m
    e.seq = nextSeq++;
    if (e.kind == JobEvent::Kind::State) {
      states.push_back(std::move(e));
    } else {
      ring.push_back(std::move(e));
      if (ring.size() > capacity) ring.pop_front();
    }
    cv.notify_all();
  }
  void pushProgress(const ProgressInfo& p) {
    std::lock_guard l(m);
    latest = p;
    JobEvent e;
    e.kind = JobEvent::Kind::Progress;
    e.progress = p;
    push(std::move(e));
  }
  void pushFields(std::shared_ptr<const FieldFrameData> f) {
    std::lock_guard l(m);
    JobEvent e;
    e.kind = JobEvent::Kind::Fields;
    e.fields = std::move(f);
    push(std::move(e));
  }
  void updateFieldWants() {  // needs m
    if (fieldRequests.empty()) {
      fieldStride = 0;
      return;
    }
    std::uint32_t stride = std::numeric_limits<std::uint32_t>::max();
    for (const auto& r : fieldRequests) stride = std::min(stride, r.second);
    fieldInterval = fieldRequests.begin()->first;
    fieldStride = std::max<std::uint32_t>(1, stride);
  }
  void close() {
    std::lock_guard l(m);
    ended = true;
    cv.notify_all();
  }
};

}  // namespace gsph::server
