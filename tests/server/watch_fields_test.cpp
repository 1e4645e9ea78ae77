// WatchJob with include_fields at every moment of a job's life: a watcher that attaches after the
// job ended (also after a restart) gets one frame of the final state before the final job event;
// one attached while the job is queued gets its first frame at the first step and a frame of the
// final state before the end; a cancelled job gives its newest snapshot. Every frame is checked
// against the snapshot files of an offline run of the same spec (bit for bit). Jobs are held
// with holdStarts and StepGate (service_util.hpp), never by timing.
#include <gtest/gtest.h>

#include <cstring>

#include "service_util.hpp"

namespace gsph::server {
namespace {

using namespace svctest;

v1::WatchJobRequest fieldRequest(std::uint32_t stride, double interval) {
  v1::WatchJobRequest r;
  r.set_include_fields(true);
  r.set_field_stride(stride);
  r.set_field_interval_s(interval);
  return r;
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The frame holds every stride-th particle of the snapshot file, values bit for bit.
void expectFrameOf(const v1::FieldFrame& f, const fs::path& snapshot, std::uint32_t stride) {
  const io::SnapshotHeader h = io::readHeader(snapshot);
  EXPECT_EQ(f.step(), h.step);
  EXPECT_TRUE(same(f.t(), h.time)) << f.t() << " vs " << h.time;
  ASSERT_EQ(int(f.dimension()), h.dimension);
  EXPECT_EQ(f.stride(), stride);
  const std::size_t n = static_cast<std::size_t>(h.particleCount), d = f.dimension();
  const std::size_t m = (n + stride - 1) / stride;
  ASSERT_EQ(static_cast<std::size_t>(f.ids_size()), m);
  ASSERT_EQ(static_cast<std::size_t>(f.position_size()), m * d);
  ASSERT_EQ(static_cast<std::size_t>(f.velocity_size()), m * d);
  ASSERT_EQ(static_cast<std::size_t>(f.density_size()), m);
  ASSERT_EQ(static_cast<std::size_t>(f.pressure_size()), m);
  const auto x = io::readDataset(snapshot, "position").values, v = io::readDataset(snapshot, "velocity").values;
  const auto rho = io::readDataset(snapshot, "density").values, P = io::readDataset(snapshot, "pressure").values;
  const auto ids = io::readDataset(snapshot, "ids").values;
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = j * stride;
    ASSERT_EQ(f.ids(int(j)), std::int64_t(ids[i])) << j;
    for (std::size_t k = 0; k < d; ++k) {
      ASSERT_TRUE(same(f.position(int(j * d + k)), x[i * d + k])) << "position " << i;
      ASSERT_TRUE(same(f.velocity(int(j * d + k)), v[i * d + k])) << "velocity " << i;
    }
    ASSERT_TRUE(same(f.density(int(j)), rho[i])) << "density " << i;
    ASSERT_TRUE(same(f.pressure(int(j)), P[i])) << "pressure " << i;
  }
}

void expectIncreasingSeq(const std::vector<v1::JobEvent>& events) {
  for (std::size_t i = 1; i < events.size(); ++i) EXPECT_GT(events[i].seq(), events[i - 1].seq()) << i;
}

TEST(WatchFieldsIntegration, LateWatcherGetsOneFrameOfTheFinalState) {
  TempDir tmp;
  const fs::path data = tmp.path() / "data";
  const v1::JobSpec spec = soundSpec(200, 0.05, 0.025);
  const RunResult ref = offlineRun(spec, tmp.path() / "offline");
  ASSERT_EQ(ref.end, RunEnd::Completed);
  const fs::path finalSnapshot = tmp.path() / "offline" / snapshotName(2);  // t = 0, 0.025, 0.05
  std::string id;
  {
    Server s(options(data));
    id = submit(*s.stub, spec).id();
    ASSERT_EQ(waitDone(*s.stub, id).state(), v1::JOB_STATE_SUCCEEDED);  // ended before the watch below

    for (std::uint32_t stride : {10u, 1u, 10u}) {  // the second stride 10 is served from the cache
      const v1::WatchJobRequest req = fieldRequest(stride, 1.0);
      const auto events = watchAll(*s.stub, id, {}, nullptr, &req);
      ASSERT_EQ(events.size(), 3u) << "the last progress, the final frame, then the final state";
      ASSERT_TRUE(events[0].has_progress());
      ASSERT_TRUE(events[1].has_fields());
      ASSERT_TRUE(events[2].has_job());
      EXPECT_EQ(events[2].job().state(), v1::JOB_STATE_SUCCEEDED);
      EXPECT_EQ(events[0].progress().step(), ref.step);
      EXPECT_EQ(events[1].fields().step(), events[2].job().step());
      EXPECT_EQ(events[1].fields().step(), ref.step);
      expectIncreasingSeq(events);
      expectFrameOf(events[1].fields(), finalSnapshot, stride);
    }
    // Without fields: the last progress (the last step's, with its health), then the final state.
    const auto plain = watchAll(*s.stub, id);
    ASSERT_EQ(plain.size(), 2u);
    ASSERT_TRUE(plain[0].has_progress());
    EXPECT_EQ(plain[0].progress().step(), ref.step);
    EXPECT_DOUBLE_EQ(plain[0].progress().t(), 0.05);
    EXPECT_DOUBLE_EQ(plain[0].progress().t_end(), 0.05);
    EXPECT_TRUE(plain[0].progress().has_health());
    EXPECT_EQ(plain[1].job().state(), v1::JOB_STATE_SUCCEEDED);
    expectIncreasingSeq(plain);
  }
  // After a restart the channel is new: the frame comes from the files, the progress (kept in
  // memory by the server that ran the job) is not there.
  Server s(options(data));
  const v1::WatchJobRequest req = fieldRequest(20, 1.0);
  const auto events = watchAll(*s.stub, id, {}, nullptr, &req);
  ASSERT_EQ(events.size(), 2u);
  ASSERT_TRUE(events[0].has_fields());
  ASSERT_TRUE(events[1].has_job());
  EXPECT_EQ(events[1].job().state(), v1::JOB_STATE_SUCCEEDED);
  expectIncreasingSeq(events);
  expectFrameOf(events[0].fields(), finalSnapshot, 20);
}

// Queued when the watch starts: the first frame at the job's first step; with an interval longer
// than the run, no further frame is due before the end, and the final state still comes with
// its frame, right before the final job event.
TEST(WatchFieldsIntegration, QueuedWatcherGetsTheFirstStepAndTheFinalState) {
  TempDir tmp;
  ServerOptions o = options(tmp.path() / "data");
  o.manager.holdStarts = true;
  Server s(o);
  const v1::JobSpec spec = soundSpec(200, 0.05, 0);
  const RunResult ref = offlineRun(spec, tmp.path() / "offline");
  ASSERT_EQ(ref.end, RunEnd::Completed);
  ASSERT_GT(ref.step, 2);
  const v1::Job job = submit(*s.stub, spec);
  const v1::WatchJobRequest req = fieldRequest(1, 1000.0);
  const auto events = watchFromQueued(s, job.id(), &req);
  expectIncreasingSeq(events);
  ASSERT_GE(events.size(), 5u);
  EXPECT_EQ(events[0].job().state(), v1::JOB_STATE_QUEUED);
  ASSERT_TRUE(events[1].has_job());
  EXPECT_EQ(events[1].job().state(), v1::JOB_STATE_RUNNING);
  std::vector<const v1::FieldFrame*> frames;
  for (const auto& e : events)
    if (e.has_fields()) frames.push_back(&e.fields());
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0]->step(), 1);  // the first step
  ASSERT_TRUE(events.back().has_job());
  EXPECT_EQ(events.back().job().state(), v1::JOB_STATE_SUCCEEDED);
  ASSERT_TRUE(events[events.size() - 2].has_fields());  // the final frame right before the end
  EXPECT_EQ(frames[1]->step(), ref.step);
  expectFrameOf(*frames[1], tmp.path() / "offline" / snapshotName(1), 1);
}

// A cancelled job has no final state of its own on disk (its checkpoint goes): its frame is the
// newest snapshot written before the cancel, whose step and t say which state it is; a job
// cancelled while queued has none. A watcher that had a newer live frame gets no older one.
TEST(WatchFieldsIntegration, CancelledJobsGiveTheirNewestSnapshot) {
  TempDir tmp;
  StepGate gate;
  ServerOptions o = options(tmp.path() / "data");
  o.manager.holdStarts = true;
  o.manager.stepHook = gate.hook();
  Server s(o);
  const v1::JobSpec spec = soundSpec(200, 0.05, 0.025);  // the first output after step 5
  const v1::Job running = submit(*s.stub, spec);
  const v1::Job queued = submit(*s.stub, spec);
  gate.arm(running.id(), 5);
  s.manager().holdStarts(false);
  ASSERT_TRUE(gate.waitHeld());
  s.manager().holdStarts(true);  // the second job stays queued after the first ends

  // Attached while held at step 5; cancelled once attached: the live frame of step 5 comes
  // after the gate opens, and the older snapshot (step 0) is not sent after it.
  const v1::WatchJobRequest req = fieldRequest(1, 1000.0);
  const auto live = watchAll(
      *s.stub, running.id(),
      [&](const v1::JobEvent& e) {
        if (e.has_job() && e.job().state() == v1::JOB_STATE_RUNNING) cancelJob(*s.stub, running.id());
        return true;
      },
      nullptr, &req);
  expectIncreasingSeq(live);
  ASSERT_FALSE(live.empty());
  ASSERT_TRUE(live.back().has_job());
  const v1::Job done = live.back().job();
  EXPECT_EQ(done.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(done.step(), 5);
  std::int64_t lastFrame = -1;
  for (const auto& e : live)
    if (e.has_fields()) {
      EXPECT_GE(e.fields().step(), lastFrame);
      lastFrame = e.fields().step();
    }
  EXPECT_EQ(lastFrame, 5);

  const RunResult ref = offlineRun(spec, tmp.path() / "offline");  // its snapshot 0: the initial state
  ASSERT_EQ(ref.end, RunEnd::Completed);
  const auto late = watchAll(*s.stub, running.id(), {}, nullptr, &req);
  ASSERT_EQ(late.size(), 3u);  // the last progress (step 5), the newest snapshot's frame (step 0), the state
  ASSERT_TRUE(late[0].has_progress());
  EXPECT_EQ(late[0].progress().step(), 5);
  ASSERT_TRUE(late[1].has_fields());
  EXPECT_EQ(late[2].job().state(), v1::JOB_STATE_CANCELLED);
  expectIncreasingSeq(late);
  expectFrameOf(late[1].fields(), tmp.path() / "offline" / snapshotName(0), 1);

  cancelJob(*s.stub, queued.id());  // never started: no progress, no snapshot, no frame
  const auto none = watchAll(*s.stub, queued.id(), {}, nullptr, &req);
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].job().state(), v1::JOB_STATE_CANCELLED);
}

}  // namespace
}  // namespace gsph::server
