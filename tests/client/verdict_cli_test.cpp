// gsph submit: the stability warning, --strict, --dry-run; gsph status shows the verdict;
// gsph scenes says what the plate's 3-D variant adds.
#include <gtest/gtest.h>

#include <cstdlib>

#include "cli_run.hpp"
#include "server_app.hpp"
#include "test_util.hpp"

namespace gsph::client {
namespace {

namespace fs = std::filesystem;
using gsph::testing::TempDir;

class VerdictCliIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("GSPH_SERVER");
    unsetenv("GSPH_TOKEN");
    server::ServerOptions o;
    o.address = "127.0.0.1:0";
    o.manager.dataDir = tmp.path() / "data";
    o.manager.workers = 1;
    o.manager.maxParticles = 20000;
    server = std::make_unique<server::ServerApp>(o);
    addr = "127.0.0.1:" + std::to_string(server->port());
  }
  TempDir tmp;
  std::unique_ptr<server::ServerApp> server;
  std::string addr;
};

TEST_F(VerdictCliIntegration, UnstableChoiceWarnsAndStrictRefuses) {
  const std::vector<std::string> cubic = {"--server",        addr,    "submit",  "--scene", "sound_wave",
                                          "--interpolation", "cubic", "--t-end", "0.05"};
  const Cli warned = run(cubic);
  ASSERT_EQ(warned.code, kOk) << warned.err;
  EXPECT_EQ(warned.out.rfind("job-", 0), 0u) << warned.out;
  EXPECT_NE(warned.err.find("warning: scheme.interpolation: cubic is predicted unstable for negative pressure in 1-D"),
            std::string::npos)
      << warned.err;

  std::vector<std::string> strict = cubic;
  strict.push_back("--strict");
  const Cli refused = run(strict);
  EXPECT_EQ(refused.code, kRejected);
  EXPECT_NE(refused.err.find("scheme.interpolation: cubic is predicted unstable"), std::string::npos) << refused.err;

  const Cli autoJob = run({"--server", addr, "submit", "--scene", "sound_wave", "--t-end", "0.05", "--strict"});
  ASSERT_EQ(autoJob.code, kOk) << autoJob.err;
  EXPECT_EQ(autoJob.err.find("warning"), std::string::npos) << autoJob.err;
  const std::string id = autoJob.out.substr(0, autoJob.out.find('\n'));
  const Cli status = run({"--server", addr, "status", id});
  ASSERT_EQ(status.code, kOk) << status.err;
  EXPECT_NE(status.out.find("stability P* <= 0: quintic (auto), stable"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find("(not met by this run)"), std::string::npos) << status.out;  // P* > 0 at P0 = -0.5
}

TEST_F(VerdictCliIntegration, DryRunPrintsTheEstimateAndQueuesNothing) {
  const Cli dry = run({"--server", addr, "submit", "--scene", "plate", "-p", "n_thickness=4", "--dry-run"});
  ASSERT_EQ(dry.code, kOk) << dry.err;
  EXPECT_NE(dry.out.find("dry run: plate, 2-D, 200 particles"), std::string::npos) << dry.out;  // 2-D by default
  EXPECT_NE(dry.out.find("steps     ~"), std::string::npos) << dry.out;
  EXPECT_NE(dry.out.find("CPU time  ~"), std::string::npos) << dry.out;
  EXPECT_NE(dry.out.find("calibrated on plate, 2-D, 200 particles"), std::string::npos) << dry.out;
  const Cli list = run({"--server", addr, "list"});
  ASSERT_EQ(list.code, kOk) << list.err;
  EXPECT_EQ(list.out.find("job-"), std::string::npos) << list.out;
  const Cli json = run({"--server", addr, "submit", "--scene", "sound_wave", "--dry-run", "--json"});
  ASSERT_EQ(json.code, kOk) << json.err;
  EXPECT_NE(json.out.find(R"("estimate":{"particle_count":"100")"), std::string::npos) << json.out;
  EXPECT_EQ(run({"--server", addr, "submit", "--scene", "sound_wave", "--dry-run", "--watch"}).code, kUsage);
}

// gsph watch shows the run health on each progress line and the final verdict; gsph status the
// verdict. The cubic wave at P0 = -0.5 with first-order states grows its noise past 100x before
// t = 2 (docs/service.md).
TEST_F(VerdictCliIntegration, WatchShowsRunHealthAndStatusTheFinalVerdict) {
  const Cli stopped = run({"--server", addr, "submit", "--scene", "sound_wave", "--interpolation", "cubic",
                           "--reconstruction", "first", "--t-end", "10", "--output-interval", "0.5",
                           "--stop-on-instability", "--watch"});
  EXPECT_EQ(stopped.code, kJobFailed) << stopped.err << stopped.out;
  EXPECT_NE(stopped.out.find("  noise "), std::string::npos) << stopped.out;
  EXPECT_NE(stopped.out.find("x  min pair "), std::string::npos) << stopped.out;
  EXPECT_NE(stopped.out.find("verdict: FAILED \u2014 stopped (stop_on_instability)"), std::string::npos) << stopped.out;
  const std::string id = stopped.out.substr(0, stopped.out.find('\n'));
  const Cli status = run({"--server", addr, "status", id});
  EXPECT_NE(status.out.find("verdict: FAILED \u2014 stopped (stop_on_instability)"), std::string::npos) << status.out;

  const Cli healthy = run({"--server", addr, "submit", "--scene", "sound_wave", "--t-end", "1", "--watch"});
  EXPECT_EQ(healthy.code, kOk) << healthy.err;
  EXPECT_NE(healthy.out.find("verdict: SUCCEEDED\n"), std::string::npos) << healthy.out;
}

TEST_F(VerdictCliIntegration, ScenesSayWhatThePlatesThreeDAdds) {
  const Cli sc = run({"--server", addr, "scenes"});
  ASSERT_EQ(sc.code, kOk) << sc.err;
  const std::size_t plate = sc.out.find("plate: ");
  ASSERT_NE(plate, std::string::npos) << sc.out;
  EXPECT_NE(sc.out.find("dimensions: 2 3 (default 2)", plate), std::string::npos) << sc.out;
  EXPECT_NE(sc.out.find("3-D: adds the width direction", plate), std::string::npos) << sc.out;
}

}  // namespace
}  // namespace gsph::client
