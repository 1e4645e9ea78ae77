// gsph upload / inputs / delete-input and submit --input against an in-process server: the id
// printed is the file's SHA-256 (coreutils' sha256sum), the same file is stored once, and an
// uploaded body runs to the end.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <sstream>

#include "cli.hpp"
#include "cli_run.hpp"
#include "server_app.hpp"
#include "test_util.hpp"
#include "upload_util.hpp"

namespace gsph::client {
namespace {

namespace fs = std::filesystem;
using gsph::testing::TempDir;

class UploadCliIntegration : public ::testing::Test {
 protected:
  void SetUp() override {
    unsetenv("GSPH_TOKEN");
    server::ServerOptions o;
    o.address = "127.0.0.1:0";
    o.manager.dataDir = tmp.path() / "data";
    o.manager.workers = 1;
    o.manager.progressPeriod = 0.02;
    app = std::make_unique<server::ServerApp>(o);
    setenv("GSPH_SERVER", ("127.0.0.1:" + std::to_string(app->port())).c_str(), 1);
  }
  void TearDown() override { unsetenv("GSPH_SERVER"); }
  std::size_t storedBodies() const {
    const auto files = gsph::testing::filesUnder(tmp.path() / "data" / "inputs");
    return static_cast<std::size_t>(
        std::count_if(files.begin(), files.end(), [](const std::string& f) { return fs::path(f).extension() == ".h5"; }));
  }
  TempDir tmp;
  std::unique_ptr<server::ServerApp> app;
};

TEST_F(UploadCliIntegration, UploadListSubmitWithInputDelete) {
  const fs::path body = tmp.path() / "body.h5";
  gsph::testing::writeBody(body);
  const std::string hex = gsph::testing::sha256sum(body);
  ASSERT_EQ(hex.size(), 64u) << "sha256sum unavailable";

  const Cli up = run({"upload", body.string()});
  ASSERT_EQ(up.code, kOk) << up.err;
  EXPECT_EQ(up.out, "sha256:" + hex + "\n");

  const Cli ls = run({"inputs"});
  ASSERT_EQ(ls.code, kOk) << ls.err;
  EXPECT_NE(ls.out.find("sha256:" + hex), std::string::npos) << ls.out;
  EXPECT_NE(ls.out.find("16 particles"), std::string::npos) << ls.out;
  EXPECT_NE(ls.out.find("body.h5"), std::string::npos) << ls.out;

  // submit --input uploads again (stored once) and runs the body with scene initial_conditions.
  const Cli sub = run({"submit", "--input", body.string(), "--interpolation", "linear", "--t-end", "0.01", "--watch"});
  ASSERT_EQ(sub.code, kOk) << sub.err << sub.out;
  EXPECT_NE(sub.out.find("SUCCEEDED"), std::string::npos) << sub.out;
  EXPECT_EQ(storedBodies(), 1u);
  const std::string jobId = sub.out.substr(0, sub.out.find('\n'));
  const Cli st = run({"status", jobId, "--json"});
  EXPECT_NE(st.out.find("\"input_file\":\"sha256:" + hex + "\""), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("\"scene\":\"initial_conditions\""), std::string::npos) << st.out;

  EXPECT_EQ(run({"submit", "--input", body.string(), "--scene", "sound_wave"}).code, kUsage);
  EXPECT_EQ(run({"upload", (tmp.path() / "absent.h5").string()}).code, kUsage);

  const Cli del = run({"delete-input", "sha256:" + hex});
  EXPECT_EQ(del.code, kOk) << del.err;
  EXPECT_EQ(storedBodies(), 0u);
  EXPECT_EQ(run({"delete-input", "sha256:" + hex}).code, kRejected);
}

TEST_F(UploadCliIntegration, DryRunWithInputLeavesNothingStored) {
  const fs::path body = tmp.path() / "body.h5";
  gsph::testing::writeBody(body);
  const std::string hex = gsph::testing::sha256sum(body);
  // A new file: validated on the server, then removed again.
  const Cli dry = run({"submit", "--input", body.string(), "--interpolation", "linear", "--t-end", "0.01", "--dry-run"});
  ASSERT_EQ(dry.code, kOk) << dry.err << dry.out;
  EXPECT_NE(dry.out.find("16 particles"), std::string::npos) << dry.out;
  EXPECT_EQ(storedBodies(), 0u);
  EXPECT_EQ(run({"inputs"}).out.find("sha256:" + hex), std::string::npos);
  // A refused dry run removes its upload too.
  EXPECT_EQ(run({"submit", "--input", body.string(), "--t-end", "-1", "--dry-run"}).code, kRejected);
  EXPECT_EQ(storedBodies(), 0u);
  // A file stored before the dry run stays stored.
  ASSERT_EQ(run({"upload", body.string()}).code, kOk);
  ASSERT_EQ(run({"submit", "--input", body.string(), "--interpolation", "linear", "--t-end", "0.01", "--dry-run"}).code, kOk);
  EXPECT_EQ(storedBodies(), 1u);
}

TEST_F(UploadCliIntegration, InvalidBodyIsRejectedWithTheReason) {
  const fs::path body = tmp.path() / "nan.h5";
  gsph::testing::writeBody(body, gsph::testing::BodyFault::NanPosition);
  const Cli up = run({"upload", body.string()});
  EXPECT_EQ(up.code, kRejected);
  EXPECT_NE(up.err.find("dataset 'position' holds a non-finite value"), std::string::npos) << up.err;
  EXPECT_EQ(storedBodies(), 0u);
  EXPECT_EQ(run({"submit", "--input", body.string()}).code, kRejected);
}

}  // namespace
}  // namespace gsph::client
