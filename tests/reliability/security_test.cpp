// Security: no token on a non-loopback address without --insecure, tokens never in the log,
// TLS with a self-signed certificate, random job ids and crafted ids that cannot reach files,
// message size and per-client stream limits.
#include <iostream>
#include <regex>
#include <set>

#include "reliability_support.hpp"

namespace gsph::reliability {
namespace {

grpc::Status listScenes(v1::Gsph::Stub& s, const std::string& token = "") {
  grpc::ClientContext ctx;
  deadline(ctx, 10s, token);
  v1::ListScenesRequest req;
  v1::ListScenesResponse resp;
  return s.ListScenes(&ctx, req, &resp);
}

TEST(SecurityIntegration, NonLoopbackAddressNeedsATokenOrInsecure) {
  TempDir tmp;
  {
    Server::Options o{tmp.path() / "a", {"--log-level", "warn"}};
    o.address = "0.0.0.0:0";
    Server server(o);
    EXPECT_FALSE(server.start()) << "started on 0.0.0.0 without a token";
    EXPECT_NE(server.exitCode(), 0);
    EXPECT_NE(server.log().find("refusing to listen"), std::string::npos) << server.log();
  }
  {
    Server::Options o{tmp.path() / "b", {"--log-level", "warn", "--insecure"}};
    o.address = "0.0.0.0:0";
    Server server(o);
    ASSERT_TRUE(server.start()) << server.log();
    auto s = stub(server.target());
    EXPECT_TRUE(listScenes(*s).ok());
    EXPECT_EQ(server.stop(), 0);
  }
  {
    Server::Options o{tmp.path() / "c", {"--log-level", "warn", "--token", "t0ken-for-all-interfaces"}};
    o.address = "0.0.0.0:0";
    Server server(o);
    ASSERT_TRUE(server.start()) << server.log();
    auto s = stub(server.target());
    EXPECT_EQ(listScenes(*s).error_code(), grpc::StatusCode::UNAUTHENTICATED);
    EXPECT_TRUE(listScenes(*s, "t0ken-for-all-interfaces").ok());
    EXPECT_EQ(server.stop(), 0);
  }
  {  // loopback needs neither
    Server server({tmp.path() / "d", {"--log-level", "warn"}});
    ASSERT_TRUE(server.start()) << server.log();
    EXPECT_EQ(server.stop(), 0);
  }
}

// The token, wrong tokens that contain it, and the calls they make never reach the log, even at
// trace level.
TEST(SecurityIntegration, TokensAreNeverLogged) {
  TempDir tmp;
  std::mt19937_64 rng(std::random_device{}());
  const std::string token = "tok-" + std::to_string(rng()) + std::to_string(rng());
  Server server({tmp.path() / "data", {"--log-level", "trace", "--token", token}});
  ASSERT_TRUE(server.start()) << server.log();
  auto s = stub(server.target());
  EXPECT_EQ(listScenes(*s).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(listScenes(*s, token + "x").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(listScenes(*s, token.substr(0, token.size() - 1)).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(listScenes(*s, token).ok());
  grpc::ClientContext ctx;
  deadline(ctx, 10s, token);
  v1::SubmitJobRequest req;
  *req.mutable_spec() = soundSpec(64, 0.05, 0);
  v1::Job job;
  ASSERT_TRUE(s->SubmitJob(&ctx, req, &job).ok());
  v1::Job j;
  EXPECT_EQ(getJob(*s, job.id(), &j, "").error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(getJob(*s, job.id(), &j, token).ok());
  EXPECT_EQ(server.stop(), 0);
  const std::string log = server.log();
  EXPECT_NE(log.find("without a valid token"), std::string::npos) << "the rejections are logged";
  EXPECT_EQ(log.find(token.substr(4)), std::string::npos) << "the token appears in the log:\n" << log;
}

std::string makeCert(const fs::path& dir, const std::string& name) {
  const fs::path key = dir / (name + ".key"), cert = dir / (name + ".pem");
  const int rc = runProgram({"/usr/bin/openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-keyout",
                             key.string(), "-out", cert.string(), "-days", "2", "-subj", "/CN=localhost", "-addext",
                             "subjectAltName=DNS:localhost,IP:127.0.0.1"},
                            dir / (name + ".log"), 60s);
  return rc == 0 ? cert.string() : "";
}

TEST(SecurityIntegration, TlsWithASelfSignedCertificate) {
  if (!fs::exists("/usr/bin/openssl")) GTEST_SKIP() << "openssl is not installed";
  TempDir tmp;
  const std::string cert = makeCert(tmp.path(), "server"), other = makeCert(tmp.path(), "other");
  ASSERT_FALSE(cert.empty());
  ASSERT_FALSE(other.empty());
  const std::string token = "tls-token";
  Server server({tmp.path() / "data",
                 {"--log-level", "warn", "--tls-cert", cert, "--tls-key", (tmp.path() / "server.key").string(),
                  "--token", token}});
  ASSERT_TRUE(server.start()) << server.log();
  grpc::SslCredentialsOptions good;
  good.pem_root_certs = readAll(cert);
  auto tls = stub(server.target(), 1, grpc::SslCredentials(good));
  EXPECT_TRUE(listScenes(*tls, token).ok());
  EXPECT_EQ(listScenes(*tls).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  grpc::ClientContext ctx;
  deadline(ctx, 10s, token);
  v1::SubmitJobRequest req;
  *req.mutable_spec() = soundSpec(64, 0.05, 0);
  v1::Job job;
  EXPECT_TRUE(tls->SubmitJob(&ctx, req, &job).ok());
  // Plaintext and a client that trusts another certificate cannot talk to it.
  auto plain = stub(server.target(), 2);
  EXPECT_FALSE(listScenes(*plain, token).ok());
  grpc::SslCredentialsOptions wrong;
  wrong.pem_root_certs = readAll(other);
  auto untrusted = stub(server.target(), 3, grpc::SslCredentials(wrong));
  EXPECT_EQ(listScenes(*untrusted, token).error_code(), grpc::StatusCode::UNAVAILABLE);
  EXPECT_EQ(server.stop(), 0);
}

// Ids are random; crafted ids (paths, "..", separators, huge) reach no file inside or outside the
// data directory; result file names outside the job's listing are refused.
TEST(SecurityIntegration, CraftedJobIdsCannotReachFiles) {
  TempDir tmp;
  const fs::path data = tmp.path() / "data";
  writeFile(tmp.path() / "secret.txt", "outside the data directory");
  Server server({data, {"--log-level", "warn"}});
  ASSERT_TRUE(server.start()) << server.log();
  auto s = stub(server.target());
  std::set<std::string> ids;
  const std::regex form("job-[0-9a-f]{32}");
  std::string done;
  for (int i = 0; i < 20; ++i) {
    grpc::ClientContext ctx;
    deadline(ctx, 10s);
    v1::SubmitJobRequest req;
    *req.mutable_spec() = soundSpec(32, 0.01, 0);
    v1::Job job;
    ASSERT_TRUE(s->SubmitJob(&ctx, req, &job).ok());
    EXPECT_TRUE(std::regex_match(job.id(), form)) << job.id();
    ids.insert(job.id());
    done = job.id();
  }
  EXPECT_EQ(ids.size(), 20u);
  ASSERT_EQ(waitDone(*s, done).state(), v1::JOB_STATE_SUCCEEDED);
  fs::create_directories(data / "jobs" / "job-x");
  writeFile(data / "jobs" / "job-x" / "snapshot_000000.h5", "planted");
  const std::vector<std::string> crafted = {"",
                                            "..",
                                            "../secret.txt",
                                            "../../secret.txt",
                                            "/etc/passwd",
                                            "jobs.db",
                                            "job-x",
                                            "job-../../secret.txt",
                                            done + "/..",
                                            done + "/../../jobs.db",
                                            done + "\n",
                                            "JOB-" + done.substr(4),
                                            done + "0",
                                            std::string(100000, 'a'),
                                            "job-%2e%2e",
                                            std::string("job-\0", 5) + "abc"};
  for (const std::string& id : crafted) {
    v1::Job j;
    EXPECT_EQ(getJob(*s, id, &j).error_code(), grpc::StatusCode::NOT_FOUND) << id.substr(0, 60);
    {
      grpc::ClientContext ctx;
      deadline(ctx, 10s);
      v1::CancelJobRequest req;
      req.set_job_id(id);
      EXPECT_EQ(s->CancelJob(&ctx, req, &j).error_code(), grpc::StatusCode::NOT_FOUND);
    }
    {
      grpc::ClientContext ctx;
      deadline(ctx, 10s);
      v1::FetchResultRequest req;
      req.set_job_id(id);
      auto reader = s->FetchResult(&ctx, req);
      v1::ResultChunk chunk;
      EXPECT_FALSE(reader->Read(&chunk)) << "bytes returned for the crafted id " << id.substr(0, 60);
      EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
    }
    {
      grpc::ClientContext ctx;
      deadline(ctx, 10s);
      v1::WatchJobRequest req;
      req.set_job_id(id);
      auto reader = s->WatchJob(&ctx, req);
      v1::JobEvent ev;
      EXPECT_FALSE(reader->Read(&ev));
      EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::NOT_FOUND);
    }
  }
  for (const char* file : {"../../jobs.db", "/etc/passwd", "../../../secret.txt", "snapshot_000000.h5/../../../../jobs.db",
                                  "checkpoint.h5", ".", ""}) {
    grpc::ClientContext ctx;
    deadline(ctx, 10s);
    v1::FetchResultRequest req;
    req.set_job_id(done);
    req.add_files(file);
    auto reader = s->FetchResult(&ctx, req);
    v1::ResultChunk chunk;
    EXPECT_FALSE(reader->Read(&chunk)) << "bytes returned for the file name " << file;
    EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::NOT_FOUND) << file;
  }
  EXPECT_TRUE(server.alive());
  EXPECT_EQ(server.stop(), 0);
}

// Requests over the message limit are refused by gRPC; more open streams than a client may hold
// give RESOURCE_EXHAUSTED; the server serves on.
TEST(SecurityIntegration, MessageSizeAndPerClientLimits) {
  TempDir tmp;
  Server server({tmp.path() / "data", {"--log-level", "warn", "--max-streams-per-client", "3",
                                       "--max-message-bytes", "65536"}});
  ASSERT_TRUE(server.start()) << server.log();
  auto s = stub(server.target());
  {
    grpc::ClientContext ctx;
    deadline(ctx, 10s);
    v1::SubmitJobRequest req;
    *req.mutable_spec() = soundSpec(64, 0.05, 0);
    req.set_request_id(std::string(100000, 'r'));
    v1::Job job;
    EXPECT_EQ(s->SubmitJob(&ctx, req, &job).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  grpc::ClientContext ctx;
  deadline(ctx, 10s);
  v1::SubmitJobRequest req;
  *req.mutable_spec() = soundSpec(2000, 1000, 0);  // runs until cancelled
  v1::Job job;
  ASSERT_TRUE(s->SubmitJob(&ctx, req, &job).ok());
  std::vector<std::unique_ptr<grpc::ClientContext>> ctxs;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::JobEvent>>> readers;
  for (int i = 0; i < 3; ++i) {
    ctxs.push_back(std::make_unique<grpc::ClientContext>());
    deadline(*ctxs.back(), 30s);
    v1::WatchJobRequest w;
    w.set_job_id(job.id());
    readers.push_back(s->WatchJob(ctxs.back().get(), w));
    v1::JobEvent ev;
    ASSERT_TRUE(readers.back()->Read(&ev)) << "watch " << i;
  }
  {
    grpc::ClientContext c4;
    deadline(c4, 10s);
    v1::WatchJobRequest w;
    w.set_job_id(job.id());
    auto fourth = s->WatchJob(&c4, w);
    v1::JobEvent ev;
    EXPECT_FALSE(fourth->Read(&ev));
    const grpc::Status st = fourth->Finish();
    EXPECT_EQ(st.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
    EXPECT_NE(st.error_message().find("streams"), std::string::npos) << st.error_message();
  }
  // Unary calls are not limited by the streams.
  EXPECT_TRUE(listScenes(*s).ok());
  ctxs[0]->TryCancel();
  (void)readers[0]->Finish();
  bool reopened = false;  // the server frees the slot once it notices the cancel (a moment, not at once)
  for (const auto end = Clock::now() + 30s; !reopened && Clock::now() < end;) {  // a hang guard
    grpc::ClientContext c5;
    deadline(c5, 10s);
    v1::WatchJobRequest w;
    w.set_job_id(job.id());
    auto again = s->WatchJob(&c5, w);
    v1::JobEvent ev;
    reopened = again->Read(&ev);
    c5.TryCancel();
    (void)again->Finish();
    if (!reopened) std::this_thread::sleep_for(50ms);
  }
  EXPECT_TRUE(reopened) << "a closed stream did not free its slot";
  for (std::size_t i = 1; i < ctxs.size(); ++i) {
    ctxs[i]->TryCancel();
    (void)readers[i]->Finish();
  }
  grpc::ClientContext cc;
  deadline(cc, 10s);
  v1::CancelJobRequest creq;
  creq.set_job_id(job.id());
  v1::Job after;
  EXPECT_TRUE(s->CancelJob(&cc, creq, &after).ok());
  EXPECT_EQ(waitDone(*s, job.id(), 60s).state(), v1::JOB_STATE_CANCELLED);
  EXPECT_EQ(server.stop(), 0);
}

}  // namespace
}  // namespace gsph::reliability
