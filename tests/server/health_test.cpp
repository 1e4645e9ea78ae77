// Run health against an in-process gsphd on 127.0.0.1: every progress event carries the health
// indicators; the tensile instability of explicit cubic pairs at P0 = -0.5 rho Cs^2 (1-D sound
// wave, N = 100; predicted unstable, e-folding time 0.034, docs/stability.md) ends SUCCEEDED
// with a warning verdict that survives a restart, or, with stop_on_instability, FAILED before
// t = 3 with the snapshots so far and one of the moment it stopped; the same wave with `auto`
// ends with no warning. Bad thresholds are refused naming the field; dry runs are bounded.
#include <condition_variable>
#include <mutex>
#include <thread>

#include "gsph/io/snapshot.hpp"
#include "service_util.hpp"

namespace gsph::server {
namespace {
using namespace svctest;

// The unstable wave: cubic at P0 = -0.5 (the scene's default), allowed to run, with first-order
// states (the seed's scheme; with second-order states this wave does not clump by t = 10,
// docs/equations.md (4.10)).
v1::JobSpec cubicWave(double tEnd, double outputInterval) {
  v1::JobSpec s = soundSpec(100, tEnd, outputInterval);
  s.mutable_scheme()->set_interpolation("cubic");
  s.mutable_scheme()->set_reconstruction("first");
  s.mutable_scheme()->set_allow_unstable(true);
  return s;
}

// Every progress event carries a health sample of its own step.
double maxNoiseGrowth(const std::vector<v1::JobEvent>& events) {
  double worst = 0;
  int progress = 0;
  for (const v1::JobEvent& e : events) {
    if (!e.has_progress()) continue;
    ++progress;
    EXPECT_TRUE(e.progress().has_health());
    EXPECT_LE(e.progress().health().step(), e.progress().step());  // the newest sample (job_runner.cpp)
    EXPECT_GT(e.progress().health().initial_density_noise(), 0.0);
    EXPECT_FALSE(e.progress().health().has_bonds());  // a fluid
    worst = std::max(worst, e.progress().health().noise_growth());
  }
  EXPECT_GT(progress, 0);
  return worst;
}

// The full case, to t = 10 (about 8000 steps, 5.4 CPU-s): the noise crosses 100x near t = 1.1 to
// 1.9 (docs/service.md, "Run health") and the clumps then collide.
TEST(HealthIntegration, TensileInstabilityEndsSucceededWithAWarningThatSurvivesARestart) {
  TempDir tmp;
  std::string id;
  {
    Server s(options(tmp.path()));
    id = submit(*s.stub, cubicWave(10.0, 1.0)).id();
    const double worst = maxNoiseGrowth(watchAll(*s.stub, id));
    EXPECT_GT(worst, 100.0);
    const v1::Job j = getJob(*s.stub, id);
    EXPECT_EQ(j.state(), v1::JOB_STATE_SUCCEEDED);
    EXPECT_EQ(j.final_verdict().rfind("SUCCEEDED \u2014 warning: short-wavelength density noise grew ", 0), 0u)
        << j.final_verdict();
    EXPECT_NE(j.final_verdict().find("tensile instability"), std::string::npos) << j.final_verdict();
    ASSERT_GE(j.health_warnings_size(), 1);
  }
  Server again(options(tmp.path()));  // the verdict is stored in jobs.db
  const v1::Job j = getJob(*again.stub, id);
  EXPECT_EQ(j.final_verdict().rfind("SUCCEEDED \u2014 warning: short-wavelength density noise grew ", 0), 0u);
  EXPECT_GE(j.health_warnings_size(), 1);
}

TEST(HealthIntegration, StopOnInstabilityEndsFailedBeforeT3WithItsSnapshots) {
  TempDir tmp;
  Server s(options(tmp.path()));
  v1::JobSpec spec = cubicWave(10.0, 0.5);
  spec.set_stop_on_instability(true);
  const std::string id = submit(*s.stub, spec).id();
  const auto events = watchAll(*s.stub, id);
  const v1::Job j = getJob(*s.stub, id);
  ASSERT_EQ(j.state(), v1::JOB_STATE_FAILED) << j.message();
  EXPECT_LT(j.failure_time(), 3.0);
  EXPECT_GT(j.failure_time(), 0.5);  // the noise is below 100x until about t = 1 (docs/service.md)
  EXPECT_NE(j.message().find("stop_on_instability"), std::string::npos) << j.message();
  EXPECT_NE(j.message().find("health_thresholds.max_noise_growth"), std::string::npos) << j.message();
  EXPECT_EQ(j.final_verdict().rfind("FAILED \u2014 stopped (stop_on_instability)", 0), 0u) << j.final_verdict();
  // The last progress is the step it stopped at, its noise above the threshold.
  const v1::Progress* last = nullptr;
  for (const auto& e : events)
    if (e.has_progress()) last = &e.progress();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->step(), j.failure_step());
  EXPECT_GT(last->health().noise_growth(), 100.0);
  // Snapshots at t = 0, 0.5, ... before the stop and one of the moment it stopped; no checkpoint.
  std::vector<std::string> h5;
  for (const auto& f : j.result_files())
    if (fs::path(f).extension() == ".h5") h5.push_back(f);
  ASSERT_GE(h5.size(), 3u);
  const fs::path dir = s.manager().resultDir(id);
  for (std::size_t k = 0; k + 1 < h5.size(); ++k) EXPECT_NEAR(io::readHeader(dir / h5[k]).time, 0.5 * double(k), 1e-12);
  const io::SnapshotHeader lastSnap = io::readHeader(dir / h5.back());
  EXPECT_EQ(lastSnap.step, j.failure_step());
  EXPECT_DOUBLE_EQ(lastSnap.time, j.failure_time());
  EXPECT_FALSE(fs::exists(dir / kCheckpointName));
}

TEST(HealthIntegration, OfflineRunHonoursStopOnInstability) {
  TempDir tmp;
  v1::JobSpec spec = cubicWave(10.0, 0.5);
  spec.set_stop_on_instability(true);
  const RunResult r = offlineRun(spec, tmp.path());
  EXPECT_EQ(r.end, RunEnd::Unhealthy);
  EXPECT_LT(r.time, 3.0);
  EXPECT_TRUE(r.health.noise.crossed);
  std::string newest;  // the snapshot of the moment it stopped (an output time's own when it stopped there)
  for (const std::string& f : resultFiles(tmp.path()))
    if (fs::path(f).extension() == ".h5") newest = f;
  EXPECT_EQ(io::readHeader(tmp.path() / newest).step, r.step);
  EXPECT_FALSE(fs::exists(tmp.path() / kCheckpointName));
}

TEST(HealthIntegration, StableAutoWaveEndsWithoutWarning) {
  TempDir tmp;
  Server s(options(tmp.path()));
  const std::string id = submit(*s.stub, soundSpec(100, 10.0, 0)).id();  // auto, P0 = -0.5
  // A stable scheme amplifies no mode: the noise of the damped wave only decays.
  EXPECT_LT(maxNoiseGrowth(watchAll(*s.stub, id)), 2.0);
  const v1::Job j = getJob(*s.stub, id);
  EXPECT_EQ(j.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(j.final_verdict(), "SUCCEEDED");
  EXPECT_EQ(j.health_warnings_size(), 0);
}

TEST(HealthIntegration, ThresholdsOutOfRangeAreRefusedNamingTheField) {
  TempDir tmp;
  Server s(options(tmp.path()));
  struct Case {
    const char* field;
    double value;
  };
  for (const Case c : {Case{"max_noise_growth", 1.5}, Case{"max_bond_stretch", 0.5}, Case{"min_pair_distance_over_dx", 2}}) {
    v1::JobSpec spec = soundSpec(100, 0.1, 0);
    spec.set_stop_on_instability(true);
    auto* h = spec.mutable_health_thresholds();
    if (std::string(c.field) == "max_noise_growth") h->set_max_noise_growth(c.value);
    if (std::string(c.field) == "max_bond_stretch") h->set_max_bond_stretch(c.value);
    if (std::string(c.field) == "min_pair_distance_over_dx") h->set_min_pair_distance_over_dx(c.value);
    grpc::Status st;
    submit(*s.stub, spec, &st);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_NE(st.error_message().find(std::string("health_thresholds.") + c.field), std::string::npos) << st.error_message();
    EXPECT_NE(st.error_message().find("allowed range"), std::string::npos) << st.error_message();
  }
}

// One dry run at a time (ManagerConfig::maxDryRuns = 1): while one is held inside its slot, a
// second is refused with RESOURCE_EXHAUSTED naming dry_run; once it ends, the next one runs.
TEST(HealthIntegration, DryRunsBeyondTheLimitAreRefused) {
  TempDir tmp;
  std::mutex m;
  std::condition_variable cv;
  bool entered = false, released = false;
  ServerOptions o = options(tmp.path());
  o.manager.maxDryRuns = 1;
  o.manager.dryRunHook = [&] {
    std::unique_lock l(m);
    entered = true;
    cv.notify_all();
    cv.wait(l, [&] { return released; });
  };
  Server s(o);
  v1::SubmitJobRequest dry;
  *dry.mutable_spec() = soundSpec(100, 0.1, 0);
  dry.set_dry_run(true);
  auto call = [&](grpc::Status* st) {
    grpc::ClientContext ctx;
    v1::Job out;
    *st = s.stub->SubmitJob(&ctx, dry, &out);
  };
  grpc::Status first, second, third;
  std::thread held([&] { call(&first); });
  {
    std::unique_lock l(m);
    ASSERT_TRUE(cv.wait_for(l, std::chrono::seconds(60), [&] { return entered; }));  // a hang guard
  }
  call(&second);
  EXPECT_EQ(second.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_NE(second.error_message().find("dry_run"), std::string::npos) << second.error_message();
  {
    std::lock_guard l(m);
    released = true;
    cv.notify_all();
  }
  held.join();
  EXPECT_TRUE(first.ok()) << first.error_message();
  call(&third);
  EXPECT_TRUE(third.ok()) << third.error_message();
}

}  // namespace
}  // namespace gsph::server
