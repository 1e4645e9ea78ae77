// The service end to end: an in-process gsphd on 127.0.0.1 with an ephemeral port, driven
// through the generated gRPC stubs. The reference for every result is an offline run of the
// same spec (runSpec, as `gsphd run`), compared bit for bit. A test that needs a job queued or
// running when a call arrives holds it (holdStarts, StepGate: service_util.hpp), so that no
// assertion depends on how fast the machine is.
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>

#include "gsph/analysis/solid_stability_table.hpp"
#include "gsph/analysis/stability_table.hpp"
#include "gsph/scenes/scene.hpp"
#include "gsph/schemes/scheme_registry.hpp"
#include "grpc/health/v1/health.grpc.pb.h"
#include "service_util.hpp"
#include "status.hpp"

namespace gsph::server {
namespace {

using namespace svctest;

TEST(ServiceIntegration, SubmitWatchFetchMatchesOfflineRun) {
  TempDir tmp;
  ServerOptions o = options(tmp.path() / "data");
  o.manager.holdStarts = true;  // the job waits in the queue until the watcher is attached
  Server s(o);
  const v1::JobSpec spec = soundSpec(200, 0.2, 0.1);
  const v1::Job job = submit(*s.stub, spec);
  ASSERT_FALSE(job.id().empty());

  const auto events = watchFromQueued(s, job.id());
  ASSERT_GE(events.size(), 4u);  // queued, running, progress..., succeeded
  ASSERT_TRUE(events.front().has_job());  // the current state first
  EXPECT_EQ(events.front().job().id(), job.id());
  ASSERT_TRUE(events.back().has_job());  // ... and the stream ends with the final state
  EXPECT_EQ(events.back().job().state(), v1::JOB_STATE_SUCCEEDED);
  std::int64_t lastStep = -1;
  double lastT = -1;
  int progress = 0;
  for (std::size_t i = 1; i < events.size(); ++i) {
    EXPECT_GT(events[i].seq(), events[i - 1].seq());
    if (!events[i].has_progress()) continue;
    ++progress;
    EXPECT_GT(events[i].progress().step(), lastStep);
    EXPECT_GE(events[i].progress().t(), lastT);
    EXPECT_DOUBLE_EQ(events[i].progress().t_end(), 0.2);
    lastStep = events[i].progress().step();
    lastT = events[i].progress().t();
  }
  EXPECT_GE(progress, 1);

  const v1::Job done = getJob(*s.stub, job.id());
  EXPECT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(done.step(), lastStep);  // the last progress event is the last step
  // The status reports the interpolation rule of the job's setup (auto resolved).
  const InterpolationRule rule = std::visit([](const auto& st) { return st.scheme.interpolation; }, buildSetup(toRunSpec(spec)));
  ASSERT_TRUE(done.has_interpolation_rule());
  EXPECT_EQ(done.interpolation_rule().positive(), std::string(toString(rule.positive)));
  EXPECT_EQ(done.interpolation_rule().non_positive(), std::string(toString(rule.nonPositive)));
  EXPECT_EQ(done.interpolation_rule().safeguard(), rule.safeguard);

  const auto files = fetchAll(*s.stub, job.id(), tmp.path() / "fetched");
  const RunResult ref = offlineRun(spec, tmp.path() / "offline");
  ASSERT_EQ(ref.end, RunEnd::Completed);
  EXPECT_EQ(ref.step, done.step());
  EXPECT_EQ(files, resultFiles(tmp.path() / "offline"));
  ASSERT_EQ(files.size(), 6u);  // t = 0, 0.1, 0.2, each .h5 + .xmf
  for (const auto& f : files) {
    if (fs::path(f).extension() != ".h5") continue;
    const io::SnapshotHeader h = io::readHeader(tmp.path() / "fetched" / f);  // opens as HDF5
    EXPECT_EQ(h.particleCount, 200);
    testing::expectSameDatasets(tmp.path() / "fetched" / f, tmp.path() / "offline" / f);
    EXPECT_EQ(testing::readBytes(tmp.path() / "fetched" / f), testing::readBytes(tmp.path() / "offline" / f)) << f;
  }
}

TEST(ServiceIntegration, CancelStopsWithinOneStepAndKeepsSnapshots) {
  TempDir tmp;
  ServerOptions o = options(tmp.path() / "data");
  o.manager.progressPeriod = 0;  // every step published, so the last step before cancel is known
  o.manager.holdStarts = true;    // watched from the start: step 12 is always seen
  Server s(o);
  const v1::Job job = submit(*s.stub, soundSpec(1000, 10.0, 0.002));
  v1::Job before;
  const auto events = watchFromQueued(s, job.id(), nullptr, [&](const v1::JobEvent& e) {
    // ">=": a reader that fell behind the ring skips steps
    if (e.has_progress() && e.progress().step() >= 12 && before.id().empty()) before = cancelJob(*s.stub, job.id());
    return true;
  });
  ASSERT_FALSE(before.id().empty());
  ASSERT_TRUE(events.back().has_job());
  EXPECT_EQ(events.back().job().state(), v1::JOB_STATE_CANCELLED);
  const v1::Job done = getJob(*s.stub, job.id());
  EXPECT_EQ(done.state(), v1::JOB_STATE_CANCELLED);
  EXPECT_GE(done.step(), before.step());
  EXPECT_LE(done.step(), before.step() + 1);  // at most the step in flight completes
  const auto files = fetchAll(*s.stub, job.id(), tmp.path() / "fetched");
  int h5 = 0;
  for (const auto& f : files)
    if (fs::path(f).extension() == ".h5") {
      EXPECT_LE(io::readHeader(tmp.path() / "fetched" / f).step, done.step());
      ++h5;
    }
  EXPECT_GE(h5, 2);  // the initial state and at least one output before the cancel
}

TEST(ServiceIntegration, RestartResumesFromCheckpointBitIdentically) {
  TempDir tmp;
  const fs::path data = tmp.path() / "data";
  const v1::JobSpec quick = soundSpec(100, 0.05, 0);
  const v1::JobSpec longer = soundSpec(1000, 0.3, 0.1);
  std::string idA, idB, idC;
  std::map<std::string, std::string> filesA;
  {
    StepGate gate;  // holds B at step 40 until the shutdown stops it
    ServerOptions o = options(data);
    o.manager.stepHook = gate.hook();
    Server s(o);
    idA = submit(*s.stub, quick).id();
    ASSERT_EQ(waitDone(*s.stub, idA).state(), v1::JOB_STATE_SUCCEEDED);
    for (const auto& f : resultFiles(data / "jobs" / idA)) filesA[f] = testing::readBytes(data / "jobs" / idA / f);
    s.manager().holdStarts(true);  // B cannot pass step 40 before the gate is armed
    idB = submit(*s.stub, longer).id();
    idC = submit(*s.stub, quick).id();  // queued behind B (one worker)
    gate.arm(idB, 40);
    s.manager().holdStarts(false);
    ASSERT_TRUE(gate.waitHeld()) << "B never reached step 40";
    ASSERT_EQ(getJob(*s.stub, idB).state(), v1::JOB_STATE_RUNNING);
    ASSERT_EQ(getJob(*s.stub, idC).state(), v1::JOB_STATE_QUEUED);
    s.app->shutdown();  // as on SIGTERM: B checkpoints (at step 40) and stays RUNNING, C stays QUEUED
  }
  EXPECT_TRUE(fs::exists(data / "jobs" / idB / kCheckpointName));

  Server s(options(data));
  grpc::ClientContext ctx;
  v1::ListJobsResponse list;
  ASSERT_TRUE(s.stub->ListJobs(&ctx, v1::ListJobsRequest(), &list).ok());
  ASSERT_EQ(list.jobs_size(), 3);
  std::map<std::string, v1::Job> byId;
  for (const auto& j : list.jobs()) byId[j.id()] = j;
  EXPECT_EQ(byId[idA].state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_EQ(byId[idA].spec().scene_parameters().at("n"), 100);
  EXPECT_EQ(byId[idB].spec().scene_parameters().at("n"), 1000);
  EXPECT_EQ(byId[idB].spec().t_end(), 0.3);
  EXPECT_EQ(byId[idC].spec().scene(), "sound_wave");
  for (const auto& [f, bytes] : filesA) EXPECT_EQ(testing::readBytes(data / "jobs" / idA / f), bytes) << f;

  const v1::Job b = waitDone(*s.stub, idB);
  EXPECT_EQ(b.state(), v1::JOB_STATE_SUCCEEDED) << b.message();
  EXPECT_TRUE(b.has_interpolation_rule());  // built again by the restarted server
  EXPECT_EQ(b.resumes(), 1u);
  EXPECT_EQ(waitDone(*s.stub, idC).state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_FALSE(fs::exists(data / "jobs" / idB / kCheckpointName));

  const RunResult ref = offlineRun(longer, tmp.path() / "offline");
  EXPECT_EQ(ref.step, b.step());
  EXPECT_EQ(resultFiles(data / "jobs" / idB), resultFiles(tmp.path() / "offline"));
  for (const auto& f : resultFiles(tmp.path() / "offline"))
    if (fs::path(f).extension() == ".h5")
      testing::expectSameDatasets(data / "jobs" / idB / f, tmp.path() / "offline" / f);
}

TEST(ServiceIntegration, BadInputIsRejectedNamingTheField) {
  TempDir tmp;
  Server s(options(tmp.path() / "data"));
  struct Case {
    const char* what;
    std::function<void(v1::JobSpec&)> edit;
    grpc::StatusCode code;
    const char* field;
  };
  const std::vector<Case> cases = {
      {"unknown scene", [](v1::JobSpec& j) { j.set_scene("vortex"); }, grpc::StatusCode::INVALID_ARGUMENT, "scene"},
      {"missing scene", [](v1::JobSpec& j) { j.clear_scene(); }, grpc::StatusCode::INVALID_ARGUMENT, "scene"},
      {"unknown method", [](v1::JobSpec& j) { j.mutable_scheme()->set_method("sph2000"); },
       grpc::StatusCode::INVALID_ARGUMENT, "scheme.method"},
      {"unknown interpolation", [](v1::JobSpec& j) { j.mutable_scheme()->set_interpolation("septic"); },
       grpc::StatusCode::INVALID_ARGUMENT, "scheme.interpolation"},
      {"unknown parameter", [](v1::JobSpec& j) { (*j.mutable_scene_parameters())["zeta"] = 1; },
       grpc::StatusCode::INVALID_ARGUMENT, "scene_parameters.zeta"},
      {"out-of-range parameter", [](v1::JobSpec& j) { (*j.mutable_scene_parameters())["n"] = 4; },
       grpc::StatusCode::INVALID_ARGUMENT, "scene_parameters.n"},
      {"NaN", [](v1::JobSpec& j) { j.mutable_scheme()->set_cfl(std::nan("")); }, grpc::StatusCode::INVALID_ARGUMENT,
       "cfl"},
      {"negative t_end", [](v1::JobSpec& j) { j.set_t_end(-1); }, grpc::StatusCode::INVALID_ARGUMENT, "t_end"},
      {"wrong dimension", [](v1::JobSpec& j) { j.set_dimension(3); }, grpc::StatusCode::INVALID_ARGUMENT, "dimension"},
      {"too many particles", [](v1::JobSpec& j) { (*j.mutable_scene_parameters())["n"] = 100000; },
       grpc::StatusCode::RESOURCE_EXHAUSTED, "scene_parameters"},
  };
  for (const Case& c : cases) {
    v1::JobSpec spec = soundSpec(100, 0.01, 0);
    c.edit(spec);
    grpc::Status st;
    submit(*s.stub, spec, &st);
    EXPECT_EQ(st.error_code(), c.code) << c.what << ": " << st.error_message();
    EXPECT_EQ(st.error_message().rfind(std::string(c.field) + ":", 0), 0u) << c.what << ": " << st.error_message();
  }
  // Malformed JSON (the spec files of `gsph submit` and `gsphd run`).
  const grpc::Status js = guarded([] {
    specFromJson(R"({"scene": "sound_wave", "tEnd": })");
    return grpc::Status::OK;
  });
  EXPECT_EQ(js.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(js.error_message().rfind("spec:", 0), 0u) << js.error_message();
  const grpc::Status nanJson = guarded([] {
    toRunSpec(specFromJson(R"({"scene": "sound_wave", "sceneParameters": {"amplitude": "NaN"}})"));
    return grpc::Status::OK;
  });
  EXPECT_EQ(nanJson.error_code(), grpc::StatusCode::OK);  // names are checked here, values by the server:
  grpc::Status st;
  submit(*s.stub, specFromJson(R"({"scene": "sound_wave", "sceneParameters": {"amplitude": "NaN"}})"), &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(st.error_message().rfind("scene_parameters.amplitude:", 0), 0u) << st.error_message();

  grpc::ClientContext ctx;
  v1::GetJobRequest req;
  req.set_job_id("job-999");
  v1::Job none;
  EXPECT_EQ(s.stub->GetJob(&ctx, req, &none).error_code(), grpc::StatusCode::NOT_FOUND);

  // Still serving: a good spec runs.
  const v1::Job ok = submit(*s.stub, soundSpec(100, 0.01, 0));
  EXPECT_EQ(waitDone(*s.stub, ok.id()).state(), v1::JOB_STATE_SUCCEEDED);
}

TEST(ServiceIntegration, TokenIsRequiredExceptForHealth) {
  TempDir tmp;
  ServerOptions o = options(tmp.path() / "data");
  o.token = "s3cret-token";
  Server s(o);
  auto scenes = [&](const std::string& auth) {
    grpc::ClientContext ctx;
    if (!auth.empty()) ctx.AddMetadata("authorization", auth);
    v1::ListScenesResponse r;
    return s.stub->ListScenes(&ctx, v1::ListScenesRequest(), &r).error_code();
  };
  EXPECT_EQ(scenes(""), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(scenes("Bearer wrong-token!"), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(scenes("Bearer s3cret-toke"), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(scenes("s3cret-token"), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(scenes("Bearer s3cret-token"), grpc::StatusCode::OK);
  {
    grpc::ClientContext ctx;
    v1::SubmitJobRequest req;
    *req.mutable_spec() = soundSpec(100, 0.01, 0);
    v1::Job job;
    EXPECT_EQ(s.stub->SubmitJob(&ctx, req, &job).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  }
  auto health = grpc::health::v1::Health::NewStub(s.channel);
  for (const char* service : {"", "gsph.v1.Gsph"}) {
    grpc::ClientContext ctx;
    grpc::health::v1::HealthCheckRequest req;
    req.set_service(service);
    grpc::health::v1::HealthCheckResponse resp;
    ASSERT_TRUE(health->Check(&ctx, req, &resp).ok()) << service;
    EXPECT_EQ(resp.status(), grpc::health::v1::HealthCheckResponse::SERVING);
  }
}

TEST(ServiceIntegration, ConcurrentWatchersSeeTheSameEvents) {
  TempDir tmp;
  ServerOptions o = options(tmp.path() / "data");
  o.manager.holdStarts = true;
  Server s(o);
  const v1::Job job = submit(*s.stub, soundSpec(300, 0.1, 0.05));  // held in the queue
  std::vector<v1::JobEvent> a, b, early;
  std::atomic<int> attached{0};
  auto follow = [&](std::vector<v1::JobEvent>* out) {
    *out = watchAll(*s.stub, job.id(), [&](const v1::JobEvent& e) {
      if (e.has_job() && e.job().state() == v1::JOB_STATE_QUEUED) ++attached;
      return true;
    });
  };
  std::thread ta(follow, &a), tb(follow, &b);
  std::thread tc([&] {  // disconnects after the first progress event
    early = watchAll(*s.stub, job.id(), [&](const v1::JobEvent& e) {
      if (e.has_job() && e.job().state() == v1::JOB_STATE_QUEUED) ++attached;
      return !e.has_progress();
    });
  });
  while (attached < 3) std::this_thread::sleep_for(std::chrono::milliseconds(5));  // all three saw QUEUED
  s.manager().holdStarts(false);
  ta.join();
  tb.join();
  tc.join();
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 4u);  // queued, running, progress..., succeeded
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].seq(), b[i].seq());
    EXPECT_EQ(a[i].event_case(), b[i].event_case());
    if (a[i].has_progress()) {
      EXPECT_EQ(a[i].progress().SerializeAsString(), b[i].progress().SerializeAsString());
    }
    if (a[i].has_job()) {
      EXPECT_EQ(a[i].job().state(), b[i].job().state());
    }
  }
  EXPECT_EQ(a.back().job().state(), v1::JOB_STATE_SUCCEEDED);
  ASSERT_FALSE(early.empty());
  EXPECT_TRUE(early.back().has_progress());
  // The job itself was not disturbed: it ran to the end like an offline run.
  const RunResult ref = offlineRun(soundSpec(300, 0.1, 0.05), tmp.path() / "offline");
  EXPECT_EQ(getJob(*s.stub, job.id()).step(), ref.step);
  for (const auto& f : resultFiles(tmp.path() / "offline"))
    if (fs::path(f).extension() == ".h5")
      testing::expectSameDatasets(tmp.path() / "data" / "jobs" / job.id() / f, tmp.path() / "offline" / f);
}

TEST(ServiceIntegration, ListingsPagingIdempotencyAndFieldFrames) {
  TempDir tmp;
  ServerOptions o = options(tmp.path() / "data");
  o.manager.holdStarts = true;  // all three jobs wait until the field watcher of the third is attached
  Server s(o);
  v1::SubmitJobRequest req;
  *req.mutable_spec() = soundSpec(100, 0.01, 0);
  req.set_request_id("retry-me");
  v1::Job first, again;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(s.stub->SubmitJob(&ctx, req, &first).ok());
  }
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(s.stub->SubmitJob(&ctx, req, &again).ok());
  }
  EXPECT_EQ(first.id(), again.id());
  const v1::Job second = submit(*s.stub, soundSpec(100, 0.01, 0));
  // A watcher with fields: frames hold every 10th particle.
  v1::WatchJobRequest wr;
  wr.set_include_fields(true);
  wr.set_field_stride(10);
  wr.set_field_interval_s(1e-6);
  const v1::Job third = submit(*s.stub, soundSpec(200, 0.05, 0));
  const auto events = watchFromQueued(s, third.id(), &wr);
  int frames = 0;
  for (const auto& e : events)
    if (e.has_fields()) {
      ++frames;
      EXPECT_EQ(e.fields().ids_size(), 20);
      EXPECT_EQ(e.fields().position_size(), 20);
      EXPECT_EQ(e.fields().density_size(), 20);
    }
  EXPECT_GE(frames, 2);  // from the first step on, and of the final state
  ASSERT_GE(events.size(), 2u);
  ASSERT_TRUE(events.back().has_job());
  EXPECT_EQ(events.back().job().state(), v1::JOB_STATE_SUCCEEDED);
  auto last = std::find_if(events.rbegin(), events.rend(), [](const v1::JobEvent& e) { return e.has_fields(); });
  ASSERT_NE(last, events.rend());
  EXPECT_EQ(last->fields().step(), events.back().job().step());  // the newest frame is of the final state
  EXPECT_EQ(last->fields().t(), 0.05);
  waitDone(*s.stub, second.id());

  v1::ListJobsRequest lr;
  lr.set_page_size(2);
  v1::ListJobsResponse page1, page2;
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(s.stub->ListJobs(&ctx, lr, &page1).ok());
  }
  ASSERT_EQ(page1.jobs_size(), 2);
  EXPECT_EQ(page1.jobs(0).id(), third.id());  // newest first
  ASSERT_FALSE(page1.next_page_token().empty());
  lr.set_page_token(page1.next_page_token());
  {
    grpc::ClientContext ctx;
    ASSERT_TRUE(s.stub->ListJobs(&ctx, lr, &page2).ok());
  }
  ASSERT_EQ(page2.jobs_size(), 1);
  EXPECT_EQ(page2.jobs(0).id(), first.id());
  EXPECT_TRUE(page2.next_page_token().empty());
  lr.set_page_token("garbage");
  {
    grpc::ClientContext ctx;
    v1::ListJobsResponse r;
    EXPECT_EQ(s.stub->ListJobs(&ctx, lr, &r).error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  }

  grpc::ClientContext c1, c2;
  v1::ListScenesResponse scenes;
  ASSERT_TRUE(s.stub->ListScenes(&c1, {}, &scenes).ok());
  ASSERT_EQ(static_cast<std::size_t>(scenes.scenes_size()), sceneTable().size());
  EXPECT_EQ(scenes.scenes(0).name(), std::string(sceneTable()[0].info.name));
  EXPECT_EQ(static_cast<std::size_t>(scenes.scenes(0).parameters_size()), sceneTable()[0].info.parameters.size());
  v1::ListSchemesResponse schemes;
  ASSERT_TRUE(s.stub->ListSchemes(&c2, {}, &schemes).ok());
  EXPECT_EQ(static_cast<std::size_t>(schemes.methods_size()), schemeRegistry().size());
  ASSERT_EQ(static_cast<std::size_t>(schemes.schemes_size()), schemeRegistry().size());
  EXPECT_EQ(schemes.schemes(2).cutoff(), "kappa sqrt(2) h");
  EXPECT_EQ(schemes.schemes(1).aliases(0), "artificial_stress");
  EXPECT_EQ(static_cast<std::size_t>(schemes.interpolations_size()), interpolationTable().size());
}

}  // namespace
}  // namespace gsph::server

namespace gsph::server {
namespace {

TEST(ServiceIntegration, AnalyzeStabilityServesTheEngineTable) {
  TempDir tmp;
  Server s(options(tmp.path() / "data"));
  v1::AnalyzeStabilityRequest req;
  req.set_dimension(1);
  req.set_p0(0.5);
  req.set_samples(16);
  req.set_include_curves(true);
  req.mutable_scheme()->set_method("godunov");
  req.mutable_scheme()->set_interpolation("cubic");
  v1::AnalyzeStabilityResponse resp;
  {
    grpc::ClientContext ctx;
    const grpc::Status st = s.stub->AnalyzeStability(&ctx, req, &resp);
    ASSERT_TRUE(st.ok()) << st.error_message();
  }
  TableOptions o;
  o.p0 = 0.5;
  o.nk = 16;
  o.dimensions = {1};
  o.methods = {"godunov_cubic"};
  const StabilityTable ref = computeStabilityTable(o);
  ASSERT_EQ(static_cast<std::size_t>(resp.table_size()), ref.cells.size());
  ASSERT_EQ(resp.table_size(), 2);  // P0 > 0 and P0 < 0
  for (int i = 0; i < resp.table_size(); ++i) {
    EXPECT_EQ(resp.table(i).method(), "godunov_cubic");
    EXPECT_EQ(resp.table(i).sign(), ref.cells[i].sign);
    EXPECT_EQ(resp.table(i).stable(), ref.cells[i].stable);
    EXPECT_EQ(resp.table(i).min_omega2(), ref.cells[i].minOmega2);
  }
  ASSERT_GE(resp.curves_size(), 2);
  EXPECT_EQ(resp.curves(0).k_size(), 16);
  EXPECT_EQ(resp.curves(0).omega2_size(), 16);

  req.mutable_scheme()->set_interpolation("septic");
  grpc::ClientContext ctx;
  const grpc::Status bad = s.stub->AnalyzeStability(&ctx, req, &resp);
  EXPECT_EQ(bad.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(bad.error_message().rfind("scheme.method:", 0), 0u) << bad.error_message();
}

}  // namespace
}  // namespace gsph::server

namespace gsph::server {
namespace {

TEST(ServiceIntegration, WallTimeLimitEndsTheJobFailedWithItsReason) {
  TempDir tmp;
  Server s(options(tmp.path() / "data"));
  v1::JobSpec spec = soundSpec(1000, 50.0, 0.01);
  spec.mutable_limits()->set_max_wall_time_s(0.3);
  const v1::Job job = submit(*s.stub, spec);
  const v1::Job done = waitDone(*s.stub, job.id());
  EXPECT_EQ(done.state(), v1::JOB_STATE_FAILED);
  EXPECT_NE(done.message().find("wall time limit"), std::string::npos) << done.message();
  EXPECT_GT(done.failure_step(), 0);
  EXPECT_GT(done.failure_time(), 0);
  EXPECT_LT(done.finished_unix_s() - done.started_unix_s(), 5.0);
  const auto files = fetchAll(*s.stub, job.id(), tmp.path() / "fetched");
  EXPECT_GE(files.size(), 2u);  // the snapshots before the limit stay
}

}  // namespace
}  // namespace gsph::server

namespace gsph::server {
namespace {

TEST(ServiceIntegration, StalledWatcherNeverHoldsTheJobBack) {
  TempDir tmp;
  ServerOptions o = options(tmp.path() / "data");
  o.manager.progressPeriod = 0;  // an event every step
  o.manager.eventBuffer = 16;    // a reader more than 16 events behind skips to the newest
  o.manager.holdStarts = true;   // attached before the job starts
  Server s(o);
  const v1::Job job = submit(*s.stub, soundSpec(500, 0.2, 0));
  grpc::ClientContext ctx;
  v1::WatchJobRequest req;
  req.set_job_id(job.id());
  req.set_include_fields(true);  // ~20 kB frames every step: more than gRPC's flow-control window
  req.set_field_interval_s(1e-9);
  auto reader = s.stub->WatchJob(&ctx, req);
  v1::JobEvent ev;
  ASSERT_TRUE(reader->Read(&ev));  // the QUEUED state; then stop reading while the job runs
  ASSERT_TRUE(ev.has_job());
  ASSERT_EQ(ev.job().state(), v1::JOB_STATE_QUEUED);
  s.manager().holdStarts(false);
  v1::Job now;
  const auto limit = std::chrono::steady_clock::now() + std::chrono::seconds(120);  // a hang guard
  while (now.state() != v1::JOB_STATE_SUCCEEDED && std::chrono::steady_clock::now() < limit) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    now = getJob(*s.stub, job.id());
  }
  ASSERT_EQ(now.state(), v1::JOB_STATE_SUCCEEDED);  // finished with its watcher stalled
  std::vector<v1::JobEvent> rest;
  while (reader->Read(&ev)) rest.push_back(ev);
  EXPECT_TRUE(reader->Finish().ok());
  ASSERT_FALSE(rest.empty());
  ASSERT_TRUE(rest.back().has_job());
  EXPECT_EQ(rest.back().job().state(), v1::JOB_STATE_SUCCEEDED);  // state changes are never dropped
  int progress = 0, frames = 0;
  std::int64_t lastStep = 0;
  for (const auto& e : rest) {
    progress += e.has_progress();
    frames += e.has_fields();
    if (e.has_progress()) lastStep = e.progress().step();
  }
  EXPECT_GT(frames, 0);
  EXPECT_LT(progress, now.step());  // progress was coalesced ...
  EXPECT_EQ(lastStep, now.step());  // ... up to the newest
}

}  // namespace
}  // namespace gsph::server

namespace gsph::server {
namespace {

TEST(ServiceIntegration, FetchSendsLargeFilesInChunksOfAtMostOneMiB) {
  TempDir tmp;
  ServerOptions o = options(tmp.path() / "data");
  o.manager.maxParticles = 200000;
  Server s(o);
  const v1::Job job = submit(*s.stub, soundSpec(100000, 1e-7, 0));  // a few MiB per snapshot
  ASSERT_EQ(waitDone(*s.stub, job.id()).state(), v1::JOB_STATE_SUCCEEDED);
  const auto files = fetchAll(*s.stub, job.id(), tmp.path() / "fetched");  // checks chunk size and order
  ASSERT_EQ(files.size(), 4u);
  const fs::path dir = tmp.path() / "data" / "jobs" / job.id();
  EXPECT_GT(fs::file_size(dir / files[0]), 3u << 20);
  for (const auto& f : files)
    EXPECT_EQ(testing::readBytes(tmp.path() / "fetched" / f), testing::readBytes(dir / f)) << f;
}

// The solid table through the service equals the engine's (1-D, G = 4, mu = 0: a quick row set);
// a bad order is refused naming its field.
TEST(ServiceIntegration, AnalyzeStabilityServesTheSolidTable) {
  TempDir tmp;
  Server s(options(tmp.path() / "data"));
  v1::AnalyzeStabilityRequest req;
  req.set_solid(true);
  req.set_dimension(1);
  req.add_solid_mu(0.0);
  req.add_solid_corrections(4);
  v1::AnalyzeStabilityResponse resp;
  {
    grpc::ClientContext ctx;
    const grpc::Status st = s.stub->AnalyzeStability(&ctx, req, &resp);
    ASSERT_TRUE(st.ok()) << st.error_message();
  }
  SolidTableOptions o;
  o.dimensions = {1};
  o.mus = {0.0};
  o.corrections = {GradientCorrection::Bilinear};
  const SolidStabilityTable ref = computeSolidStabilityTable(o);
  ASSERT_EQ(static_cast<std::size_t>(resp.solid_table_size()), ref.rows.size());
  ASSERT_EQ(resp.solid_table_size(), 3);  // linear, cubic, quintic
  for (int i = 0; i < resp.solid_table_size(); ++i) {
    const auto& row = resp.solid_table(i);
    EXPECT_EQ(row.interpolation(), ref.rows[i].interpolation);
    EXPECT_EQ(row.gradient_correction(), 4u);
    EXPECT_EQ(row.stable_negative(), ref.rows[i].stableNegative);
    EXPECT_EQ(row.stable_positive(), ref.rows[i].stablePositive);
    EXPECT_EQ(row.growth_at_minus_half(), ref.rows[i].growthAtMinusHalf);
  }
  EXPECT_EQ(resp.table_size(), 0);

  req.add_solid_corrections(7);
  grpc::ClientContext ctx;
  const grpc::Status bad = s.stub->AnalyzeStability(&ctx, req, &resp);
  EXPECT_EQ(bad.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(bad.error_message().rfind("solid_corrections:", 0), 0u) << bad.error_message();
}

}  // namespace
}  // namespace gsph::server
