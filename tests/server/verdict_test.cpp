// The stability verdict recorded at submission (kept in jobs.db across a restart, returned by
// GetJob), --strict refusing a job whose verdict warns, and dry runs: validated, not stored, with
// an estimate of the CPU time within a factor of 2 of the measured CPU time of the same run.
#include <sqlite3.h>
#include <sys/resource.h>

#include "gsph/analysis/run_verdict.hpp"
#include "gsph/setup/setup.hpp"
#include "service_util.hpp"

namespace gsph::server {
namespace {
using namespace svctest;

v1::SubmitJobRequest request(const v1::JobSpec& spec, bool strict, bool dryRun) {
  v1::SubmitJobRequest req;
  *req.mutable_spec() = spec;
  req.set_strict(strict);
  req.set_dry_run(dryRun);
  return req;
}

v1::Job call(v1::Gsph::Stub& stub, const v1::SubmitJobRequest& req, grpc::Status* status = nullptr) {
  grpc::ClientContext ctx;
  v1::Job job;
  const grpc::Status st = stub.SubmitJob(&ctx, req, &job);
  if (status)
    *status = st;
  else
    EXPECT_TRUE(st.ok()) << st.error_message();
  return job;
}

v1::JobSpec cubicWave() {
  v1::JobSpec s = soundSpec(100, 0.05, 0);  // P0 = -0.5 rho Cs^2 by default
  s.mutable_scheme()->set_interpolation("cubic");
  return s;
}

TEST(VerdictIntegration, UnstableExplicitChoiceWarnsAndStrictRefusesIt) {
  TempDir tmp;
  const fs::path data = tmp.path() / "data";
  std::string id;
  double rate = 0;
  {
    Server s(options(data));
    const v1::Job job = submit(*s.stub, cubicWave());
    ASSERT_TRUE(job.has_stability_verdict());
    const v1::StabilityVerdict& v = job.stability_verdict();
    EXPECT_EQ(v.field(), "scheme.interpolation");
    EXPECT_EQ(v.dimension(), 1u);
    ASSERT_EQ(v.signs_size(), 2);
    EXPECT_EQ(v.signs(1).sign(), -1);
    EXPECT_TRUE(v.signs(1).met());
    EXPECT_FALSE(v.signs(0).met());
    EXPECT_EQ(v.signs(1).interpolation(), "cubic");
    EXPECT_FALSE(v.signs(1).stable());
    EXPECT_GT(v.signs(1).growth_rate(), 0.1);
    EXPECT_NE(v.warning().find("cubic is predicted unstable for negative pressure"), std::string::npos) << v.warning();
    // The same verdict as the engine's for this spec.
    const AnySetup setup = buildSetup(toRunSpec(cubicWave()));
    const RunVerdict ref = runVerdict(setup, InterpolationChoice::Cubic, initialPressureSigns(setup));
    EXPECT_EQ(v.signs(1).growth_rate(), ref.signs[1].growthRate);
    id = job.id();
    rate = v.signs(1).growth_rate();
    EXPECT_EQ(waitDone(*s.stub, id).state(), v1::JOB_STATE_SUCCEEDED);  // warned, not refused

    grpc::Status st;
    call(*s.stub, request(cubicWave(), true, false), &st);
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_EQ(st.error_message().rfind("scheme.interpolation: ", 0), 0u) << st.error_message();
    EXPECT_NE(st.error_message().find("strict"), std::string::npos) << st.error_message();
    grpc::ClientContext ctx;
    v1::ListJobsResponse list;
    ASSERT_TRUE(s.stub->ListJobs(&ctx, v1::ListJobsRequest(), &list).ok());
    EXPECT_EQ(list.jobs_size(), 1);  // the refused job was not stored
  }
  Server s(options(data));  // the verdict is kept in jobs.db
  const v1::Job again = getJob(*s.stub, id);
  ASSERT_TRUE(again.has_stability_verdict());
  EXPECT_EQ(again.stability_verdict().signs(1).growth_rate(), rate);  // stored to 17 digits
  EXPECT_FALSE(again.stability_verdict().warning().empty());
  EXPECT_FALSE(again.stability_verdict().signs(1).stable());
}

TEST(VerdictIntegration, AutoRecordsItsChoicePerSignAndPassesStrict) {
  TempDir tmp;
  Server s(options(tmp.path()));
  const v1::Job job = call(*s.stub, request(soundSpec(100, 0.05, 0), true, false));
  ASSERT_TRUE(job.has_stability_verdict());
  const v1::StabilityVerdict& v = job.stability_verdict();
  EXPECT_TRUE(v.warning().empty()) << v.warning();
  ASSERT_EQ(v.signs_size(), 2);
  EXPECT_EQ(v.signs(0).interpolation(), job.interpolation_rule().positive());
  EXPECT_EQ(v.signs(1).interpolation(), job.interpolation_rule().non_positive());
  for (const auto& sv : v.signs()) {
    EXPECT_TRUE(sv.chosen_by_auto());
    EXPECT_TRUE(sv.stable());
  }
}

TEST(VerdictIntegration, DryRunValidatesAndStoresNothing) {
  TempDir tmp;
  Server s(options(tmp.path()));
  const v1::Job dry = call(*s.stub, request(cubicWave(), false, true));
  EXPECT_TRUE(dry.id().empty());
  EXPECT_EQ(dry.state(), v1::JOB_STATE_UNSPECIFIED);
  EXPECT_EQ(dry.particle_count(), 100u);
  ASSERT_TRUE(dry.has_estimate());
  EXPECT_EQ(dry.estimate().particle_count(), 100u);
  EXPECT_GT(dry.estimate().steps(), 0u);
  EXPECT_GT(dry.estimate().cpu_seconds(), 0.0);
  EXPECT_FALSE(dry.stability_verdict().warning().empty());
  grpc::Status st;
  call(*s.stub, request(cubicWave(), true, true), &st);  // a strict dry run refuses as submit would
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  v1::JobSpec bad = cubicWave();
  (*bad.mutable_scene_parameters())["n"] = 3;
  call(*s.stub, request(bad, false, true), &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("scene_parameters.n"), std::string::npos) << st.error_message();
  grpc::ClientContext ctx;
  v1::ListJobsResponse list;
  ASSERT_TRUE(s.stub->ListJobs(&ctx, v1::ListJobsRequest(), &list).ok());
  EXPECT_EQ(list.jobs_size(), 0);
  EXPECT_FALSE(fs::exists(tmp.path() / "jobs") && !fs::is_empty(tmp.path() / "jobs"));
}

// A job queued in a database from before verdicts were kept runs after the upgrade and gets its
// verdict when its setup is built.
TEST(VerdictIntegration, QueuedJobOfAnOlderStoreGetsItsVerdictWhenItRuns) {
  TempDir tmp;
  const fs::path data = tmp.path() / "data";
  fs::create_directories(data);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((data / "jobs.db").c_str(), &db), SQLITE_OK);
  const char* sql =
      "CREATE TABLE jobs ("
      " num INTEGER PRIMARY KEY, id TEXT UNIQUE NOT NULL, request_id TEXT NOT NULL, spec_json TEXT NOT NULL,"
      " state INTEGER NOT NULL, created REAL, started REAL, finished REAL, step INTEGER, t REAL, t_end REAL,"
      " particles INTEGER, dimension INTEGER, message TEXT, failure_step INTEGER, failure_time REAL,"
      " resumes INTEGER, max_wall_time REAL, interp_positive TEXT, interp_non_positive TEXT, interp_safeguard INTEGER);"
      "INSERT INTO jobs VALUES (1, 'job-00000000000000000000000000000003', '',"
      " '{\"scene\":\"sound_wave\",\"scene_parameters\":{\"n\":100},\"scheme\":{\"interpolation\":\"cubic\"},"
      "\"t_end\":0.05}', 1, 1.0, 0, 0, 0, 0, 0.05, 100, 1, '', 0, 0, 0, 0, NULL, NULL, NULL);";
  char* err = nullptr;
  ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_close(db);
  Server s(options(data));
  const v1::Job done = waitDone(*s.stub, "job-00000000000000000000000000000003");
  EXPECT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED) << done.message();
  ASSERT_TRUE(done.has_stability_verdict());
  EXPECT_FALSE(done.stability_verdict().signs(1).stable());
  EXPECT_FALSE(done.stability_verdict().warning().empty());
}

double processCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// The estimate of `target` after the kind was calibrated on `calibration` (a different size), and
// the CPU time of this process while the server runs target (one worker, one thread per job).
void expectEstimateWithinFactor2(const v1::JobSpec& calibration, const v1::JobSpec& target) {
  TempDir tmp;
  Server s(options(tmp.path()));
  const v1::Job cal = call(*s.stub, request(calibration, false, true));
  const v1::Job dry = call(*s.stub, request(target, false, true));
  ASSERT_TRUE(dry.has_estimate());
  EXPECT_EQ(dry.estimate().calibration(), cal.estimate().calibration());  // the kind's cost was reused
  const double before = processCpuSeconds();
  const v1::Job done = waitDone(*s.stub, submit(*s.stub, target).id());
  const double measured = processCpuSeconds() - before;
  ASSERT_EQ(done.state(), v1::JOB_STATE_SUCCEEDED) << done.message();
  const double estimated = dry.estimate().cpu_seconds();
  ::testing::Test::RecordProperty("estimated_cpu_s", std::to_string(estimated));
  ::testing::Test::RecordProperty("measured_cpu_s", std::to_string(measured));
  std::printf("%s: %llu steps estimated, %lld run; CPU %.3f s estimated, %.3f s measured\n", target.scene().c_str(),
              static_cast<unsigned long long>(dry.estimate().steps()), static_cast<long long>(done.step()), estimated,
              measured);
  EXPECT_GT(estimated, measured / 2);
  EXPECT_LT(estimated, measured * 2);
}

TEST(VerdictIntegration, DryRunEstimateOfThe2DPlateIsWithinAFactorOf2) {
  v1::JobSpec plate;
  plate.set_scene("plate");  // the default dimension: 2
  (*plate.mutable_scene_parameters())["n_thickness"] = 6;
  plate.set_t_end(0.02);
  v1::JobSpec small = plate;
  (*small.mutable_scene_parameters())["n_thickness"] = 4;
  expectEstimateWithinFactor2(small, plate);
}

TEST(VerdictIntegration, DryRunEstimateOfThe1DWaveIsWithinAFactorOf2) {
  expectEstimateWithinFactor2(soundSpec(100, 1.0, 0), soundSpec(400, 5.0, 0));
}

}  // namespace
}  // namespace gsph::server
