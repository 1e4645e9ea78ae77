// The gsph CLI against an in-process server: subcommands, output and exit codes.
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "cli.hpp"
#include "cli_run.hpp"
#include "gsph/scenes/scene.hpp"
#include "gsph/schemes/scheme_registry.hpp"
#include "server_app.hpp"
#include "test_util.hpp"

namespace gsph::client {
namespace {

namespace fs = std::filesystem;
using gsph::testing::TempDir;

std::unique_ptr<server::ServerApp> startServer(const fs::path& data, const std::string& token = "") {
  server::ServerOptions o;
  o.address = "127.0.0.1:0";
  o.token = token;
  o.manager.dataDir = data;
  o.manager.workers = 1;
  o.manager.maxParticles = 20000;
  o.manager.progressPeriod = 0.02;
  return std::make_unique<server::ServerApp>(o);
}

std::string writeSpec(const fs::path& dir, const std::string& json) {
  const fs::path p = dir / "spec.json";
  std::ofstream(p) << json;
  return p.string();
}

std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

class ClientIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("GSPH_SERVER");
    unsetenv("GSPH_TOKEN");
  }
  TempDir tmp;
};

TEST_F(ClientIntegration, SubmitWatchStatusFetchList) {
  auto server = startServer(tmp.path() / "data");
  const std::string addr = "127.0.0.1:" + std::to_string(server->port());
  const std::string spec = writeSpec(
      tmp.path(), R"({"scene": "sound_wave", "sceneParameters": {"n": 100}, "tEnd": 0.05, "outputInterval": 0.025})");
  const Cli sub = run({"--server", addr, "submit", spec, "--watch"});
  ASSERT_EQ(sub.code, kOk) << sub.err;
  const std::string id = firstLine(sub.out);
  EXPECT_EQ(id.rfind("job-", 0), 0u) << sub.out;
  EXPECT_NE(sub.out.find("SUCCEEDED"), std::string::npos) << sub.out;
  EXPECT_NE(sub.out.find("100.0%"), std::string::npos) << sub.out;  // the bar reached the end

  setenv("GSPH_SERVER", addr.c_str(), 1);  // the environment works like --server
  const Cli st = run({"status", id, "--json"});
  ASSERT_EQ(st.code, kOk) << st.err;
  EXPECT_NE(st.out.find("\"state\":\"JOB_STATE_SUCCEEDED\""), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("snapshot_000002.h5"), std::string::npos) << st.out;

  const Cli fe = run({"fetch", id, "-o", (tmp.path() / "got").string()});
  ASSERT_EQ(fe.code, kOk) << fe.err;
  for (const auto& f : server::resultFiles(tmp.path() / "data" / "jobs" / id))
    EXPECT_EQ(gsph::testing::readBytes(tmp.path() / "got" / f),
              gsph::testing::readBytes(tmp.path() / "data" / "jobs" / id / f))
        << f;

  // An ended job: its last progress, then its final state, and the stream closes.
  const Cli w = run({"watch", id, "--json"});
  EXPECT_EQ(w.code, kOk);
  std::istringstream lines(w.out);
  std::string progressLine, stateLine, extra;
  std::getline(lines, progressLine);
  std::getline(lines, stateLine);
  EXPECT_FALSE(std::getline(lines, extra)) << w.out;
  EXPECT_NE(progressLine.find("\"progress\":"), std::string::npos) << w.out;
  EXPECT_NE(progressLine.find("\"t\":0.05"), std::string::npos) << w.out;
  EXPECT_NE(stateLine.find("JOB_STATE_SUCCEEDED"), std::string::npos) << w.out;
  const Cli wText = run({"watch", id});  // the bar at its end
  EXPECT_NE(wText.out.find("100.0%"), std::string::npos) << wText.out;

  const Cli ls = run({"list", "--state", "succeeded"});
  EXPECT_EQ(ls.code, kOk);
  EXPECT_NE(ls.out.find(id), std::string::npos);
  const Cli lsq = run({"list", "--state", "queued"});
  EXPECT_EQ(lsq.out.find(id), std::string::npos);

  const Cli sc = run({"scenes"});
  EXPECT_EQ(sc.code, kOk);
  for (const auto& s : sceneTable()) EXPECT_NE(sc.out.find(std::string(s.info.name) + ":"), std::string::npos);
  const Cli sh = run({"schemes", "--json"});
  EXPECT_EQ(sh.code, kOk);
  for (const auto& m : schemeRegistry()) EXPECT_NE(sh.out.find("\"" + std::string(m.name) + "\""), std::string::npos);
  const Cli he = run({"health"});
  EXPECT_EQ(he.code, kOk);
  EXPECT_EQ(firstLine(he.out), "SERVING");
  const Cli stab = run({"stability", "--dim", "1", "--method", "godunov", "--interpolation", "cubic", "--samples", "16"});
  EXPECT_EQ(stab.code, kOk) << stab.err;
  EXPECT_NE(stab.out.find("godunov_cubic"), std::string::npos) << stab.out;
}

TEST_F(ClientIntegration, ExitCodesSeparateUsageRejectionFailureAndUnreachable) {
  auto server = startServer(tmp.path() / "data");
  const std::string addr = "127.0.0.1:" + std::to_string(server->port());
  EXPECT_EQ(run({}).code, kUsage);
  EXPECT_EQ(run({"frobnicate"}).code, kUsage);
  EXPECT_EQ(run({"--server", addr, "submit"}).code, kUsage);  // neither spec nor --scene
  EXPECT_EQ(run({"--server", addr, "submit", writeSpec(tmp.path(), "{\"scene\": ")}).code, kUsage);
  EXPECT_EQ(run({"--server", addr, "submit", "--scene", "sound_wave", "-p", "n"}).code, kUsage);
  EXPECT_EQ(run({"--help"}).code, kOk);
  EXPECT_EQ(run({"submit", "--help"}).code, kOk);

  const Cli bad = run({"--server", addr, "submit", "--scene", "sound_wave", "-p", "n=3"});
  EXPECT_EQ(bad.code, kRejected);
  EXPECT_NE(bad.err.find("scene_parameters.n"), std::string::npos) << bad.err;
  EXPECT_EQ(run({"--server", addr, "status", "job-404"}).code, kRejected);

  const Cli longJob = run({"--server", addr, "submit", "--scene", "sound_wave", "-p", "n=1000", "--t-end", "50"});
  ASSERT_EQ(longJob.code, kOk) << longJob.err;
  const std::string id = firstLine(longJob.out);
  EXPECT_EQ(run({"--server", addr, "cancel", id}).code, kOk);
  const Cli w = run({"--server", addr, "watch", id});
  EXPECT_EQ(w.code, kJobFailed) << w.out;
  EXPECT_NE(w.out.find("CANCELLED"), std::string::npos) << w.out;

  server.reset();
  EXPECT_EQ(run({"--server", addr, "--timeout", "2", "health"}).code, kUnreachable);
}

TEST_F(ClientIntegration, TokenFromFlagOrEnvironment) {
  auto server = startServer(tmp.path() / "data", "tok-123");
  const std::string addr = "127.0.0.1:" + std::to_string(server->port());
  EXPECT_EQ(run({"--server", addr, "scenes"}).code, kRejected);
  EXPECT_EQ(run({"--server", addr, "--token", "nope", "scenes"}).code, kRejected);
  EXPECT_EQ(run({"--server", addr, "--token", "tok-123", "scenes"}).code, kOk);
  setenv("GSPH_TOKEN", "tok-123", 1);
  EXPECT_EQ(run({"--server", addr, "scenes"}).code, kOk);
  unsetenv("GSPH_TOKEN");
  EXPECT_EQ(run({"--server", addr, "health"}).code, kOk);  // health needs no token
}

// --param NAME=VALUE: a number goes to scene_parameters, a name to scene_options; `gsph scenes`
// lists the names of the choice options.
TEST_F(ClientIntegration, ParamNamesGoToSceneOptions) {
  auto server = startServer(tmp.path() / "data");
  const std::string addr = "127.0.0.1:" + std::to_string(server->port());
  const Cli sub = run({"--server", addr, "submit", "--scene", "plate", "--dim", "2", "-p", "n_thickness=4", "-p",
                       "gradient_correction=linear", "-p", "clamp_ghosts=1", "--interpolation", "linear", "--t-end",
                       "1e-4", "--json", "--watch"});
  ASSERT_EQ(sub.code, kOk) << sub.err;
  EXPECT_NE(sub.out.find(R"("scene_options":{"gradient_correction":"linear"})"), std::string::npos) << sub.out;
  EXPECT_NE(sub.out.find(R"("clamp_ghosts":1)"), std::string::npos) << sub.out;  // a number, in scene_parameters
  EXPECT_NE(sub.out.find("JOB_STATE_SUCCEEDED"), std::string::npos) << sub.out;

  const Cli bad = run({"--server", addr, "submit", "--scene", "plate", "--dim", "2", "-p", "gradient_correction=cubic"});
  EXPECT_EQ(bad.code, kRejected);
  EXPECT_NE(bad.err.find("scene_options.gradient_correction"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("sign_aware (3)"), std::string::npos) << bad.err;

  const Cli sc = run({"--server", addr, "scenes"});
  ASSERT_EQ(sc.code, kOk) << sc.err;
  EXPECT_NE(sc.out.find("names: plain (0) linear (1) quadratic (2) sign_aware (3) bilinear (4)"), std::string::npos)
      << sc.out;
  EXPECT_NE(sc.out.find("names: auto (-1) off (0) on (1)"), std::string::npos) << sc.out;
}

TEST_F(ClientIntegration, TlsWithCertificateAndCa) {
  const fs::path key = tmp.path() / "key.pem", cert = tmp.path() / "cert.pem";
  const std::string cmd = "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost -addext "
                          "subjectAltName=IP:127.0.0.1,DNS:localhost -keyout " + key.string() + " -out " +
                          cert.string() + " >/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) GTEST_SKIP() << "openssl cannot make a test certificate here";
  server::ServerOptions o;
  o.address = "127.0.0.1:0";
  o.tlsCert = cert.string();
  o.tlsKey = key.string();
  o.manager.dataDir = tmp.path() / "data";
  server::ServerApp app(o);
  const std::string addr = "127.0.0.1:" + std::to_string(app.port());
  const Cli ok = run({"--server", addr, "--ca-cert", cert.string(), "scenes"});
  EXPECT_EQ(ok.code, kOk) << ok.err;
  EXPECT_NE(ok.out.find("sound_wave"), std::string::npos);
  // A plaintext client gets no answer from a TLS server.
  EXPECT_EQ(run({"--server", addr, "--timeout", "2", "scenes"}).code, kUnreachable);
}

}  // namespace
}  // namespace gsph::client
