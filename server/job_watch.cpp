// JobManager::Watch: one subscriber of a job's channel (see job_manager.hpp).
#include <algorithm>

#include <spdlog/spdlog.h>

#include "job_channel.hpp"

namespace gsph::server {

JobManager::Watch::~Watch() {
  if (!opts_.includeFields) return;
  std::lock_guard l(ch_->m);
  auto it = ch_->fieldRequests.find({opts_.fieldInterval, opts_.fieldStride});
  if (it != ch_->fieldRequests.end()) ch_->fieldRequests.erase(it);
  ch_->updateFieldWants();
}

std::optional<std::vector<JobEvent>> JobManager::Watch::next(std::chrono::milliseconds timeout) {
  std::vector<JobEvent> out;
  if (first_) {
    JobEvent ev;
    ev.seq = lastSeq_;
    ev.kind = JobEvent::Kind::State;
    ev.job = std::move(*first_);
    done_ = isTerminal(ev.job.state);
    first_.reset();
    out.push_back(std::move(ev));
    if (done_) addFinalEvents(out);
    return out;
  }
  if (done_) return std::nullopt;
  std::unique_lock l(ch_->m);
  ch_->cv.wait_for(l, timeout, [&] { return ch_->nextSeq - 1 > lastSeq_ || ch_->ended; });
  for (const JobEvent& e : ch_->states)
    if (e.seq > lastSeq_) out.push_back(e);
  for (const JobEvent& e : ch_->ring)
    if (e.seq > lastSeq_ && (e.kind != JobEvent::Kind::Fields || opts_.includeFields)) out.push_back(e);
  std::sort(out.begin(), out.end(), [](const JobEvent& a, const JobEvent& b) { return a.seq < b.seq; });
  lastSeq_ = ch_->nextSeq - 1;
  const bool ended = ch_->ended;
  l.unlock();
  for (const JobEvent& e : out) {
    if (e.kind == JobEvent::Kind::State && isTerminal(e.job.state)) done_ = true;
    if (e.kind == JobEvent::Kind::Fields) lastFrameStep_ = std::max(lastFrameStep_, e.fields->step);
    if (e.kind == JobEvent::Kind::Progress) lastProgressStep_ = std::max(lastProgressStep_, e.progress.step);
  }
  if (done_) addFinalEvents(out);
  if (out.empty() && ended) {
    done_ = true;
    return std::nullopt;
  }
  return out;
}

// The newest progress, then the final frame, before the final state at the end of out.
void JobManager::Watch::addFinalEvents(std::vector<JobEvent>& out) {
  addFinalProgress(out);
  addFinalFrame(out);
}

// The job's newest progress (its last step's, job_runner.cpp) for a watcher that has not had it:
// one that attached after the job ended, or between that progress and the final state. Those
// that kept up got it live, with the same seq; the server that ran the job keeps it in memory
// only (a job that ended before a restart gives none).
void JobManager::Watch::addFinalProgress(std::vector<JobEvent>& out) {
  if (out.empty() || out.back().kind != JobEvent::Kind::State) return;
  JobEvent ev;
  {
    std::lock_guard l(ch_->m);
    if (!ch_->latest || ch_->finalProgressSeq == 0 || ch_->latest->step <= lastProgressStep_) return;
    ev.seq = ch_->finalProgressSeq;
    ev.progress = *ch_->latest;
  }
  ev.kind = JobEvent::Kind::Progress;
  lastProgressStep_ = ev.progress.step;
  out.insert(out.end() - 1, std::move(ev));
}

// The final state is the last event of out (nothing follows it on the channel). Its frame comes
// from the newest snapshot, read once per stride; a watcher never gets a frame older than one it
// already had (a failed or cancelled job's newest snapshot can be older than the live frames).
void JobManager::Watch::addFinalFrame(std::vector<JobEvent>& out) {
  if (!opts_.includeFields || out.empty() || out.back().kind != JobEvent::Kind::State) return;
  std::shared_ptr<const FieldFrameData> frame;
  std::uint64_t seq = 0;
  bool cached = false;
  {
    std::lock_guard l(ch_->m);
    seq = ch_->finalFrameSeq;
    auto it = ch_->finalFrames.find(opts_.fieldStride);
    if (it != ch_->finalFrames.end()) frame = it->second, cached = true;
  }
  if (seq == 0) return;  // not a final state (cannot happen: terminal states reserve it)
  if (!cached) {
    try {
      frame = newestSnapshotFields(dir_, opts_.fieldStride);
    } catch (const std::exception& ex) {
      spdlog::warn("no final field frame from {}: {}", dir_.string(), ex.what());
    }
    std::lock_guard l(ch_->m);
    ch_->finalFrames.emplace(opts_.fieldStride, frame);
  }
  if (!frame || frame->step <= lastFrameStep_) return;
  lastFrameStep_ = frame->step;
  JobEvent ev;
  ev.seq = seq;
  ev.kind = JobEvent::Kind::Fields;
  ev.fields = std::move(frame);
  out.insert(out.end() - 1, std::move(ev));
}

}  // namespace gsph::server
