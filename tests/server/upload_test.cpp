// UploadInput, ListInputs, DeleteInput and JobSpec.input_file ids, through an in-process gsphd:
// an uploaded body runs and its results come back; the same bytes are stored once under their
// SHA-256 (checked against coreutils' sha256sum); every refused upload names its reason and
// leaves nothing in DATA/inputs.
#include <chrono>
#include <thread>

#include "gsph/io/snapshot.hpp"
#include "service_util.hpp"
#include "upload_rpc.hpp"
#include "upload_util.hpp"

namespace gsph::server::svctest {
namespace {

using gsph::testing::BodyFault;
using gsph::testing::filesUnder;
using gsph::testing::readBytes;
using gsph::testing::writeBody;

v1::JobSpec bodySpec(const std::string& inputFile) {
  v1::JobSpec s;
  s.set_scene("initial_conditions");
  s.set_input_file(inputFile);
  s.mutable_scheme()->set_interpolation("linear");
  s.set_t_end(0.01);
  return s;
}

class UploadIntegration : public ::testing::Test {
 protected:
  fs::path data() const { return tmp.path() / "data"; }
  fs::path inputs() const { return data() / "inputs"; }
  std::string body(const std::string& name, BodyFault fault = BodyFault::None, double shift = 0) {
    const fs::path p = tmp.path() / name;
    writeBody(p, fault, 16, shift);
    return readBytes(p);
  }
  // The refused upload's status carries code and reason, and DATA/inputs holds no file at all.
  void expectRefused(const Sent& s, grpc::StatusCode code, const std::string& reason) {
    EXPECT_EQ(s.status.error_code(), code) << s.status.error_message();
    EXPECT_NE(s.status.error_message().find(reason), std::string::npos) << s.status.error_message();
    EXPECT_EQ(filesUnder(inputs()), std::vector<std::string>{});
  }
  gsph::testing::TempDir tmp;
};

TEST_F(UploadIntegration, RoundTripUploadSubmitWatchFetch) {
  Server server(options(data()));
  const std::string bytes = body("body.h5");
  const Sent s = upload(*server.stub, "body.h5", bytes);
  ASSERT_TRUE(s.status.ok()) << s.status.error_message();
  const std::string hex = gsph::testing::sha256sum(tmp.path() / "body.h5");
  ASSERT_EQ(hex.size(), 64u) << "sha256sum unavailable";
  EXPECT_EQ(s.file.id(), "sha256:" + hex);
  EXPECT_EQ(s.file.size(), bytes.size());
  EXPECT_EQ(s.file.particle_count(), 16u);
  EXPECT_EQ(s.file.dimension(), 1u);
  EXPECT_EQ(s.file.display_name(), "body.h5");
  EXPECT_EQ(readBytes(inputs() / ("sha256-" + hex + ".h5")), bytes);  // stored as sent

  const v1::Job job = submit(*server.stub, bodySpec(s.file.id()));
  ASSERT_FALSE(job.id().empty());
  EXPECT_EQ(job.particle_count(), 16u);
  EXPECT_EQ(job.spec().input_file(), s.file.id());  // the job shows the id, not a server path
  watchAll(*server.stub, job.id());
  const v1::Job end = getJob(*server.stub, job.id());
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.message();
  // Fetch the final snapshot: the body's 16 particles with their ids.
  grpc::ClientContext ctx;
  v1::FetchResultRequest req;
  req.set_job_id(job.id());
  auto reader = server.stub->FetchResult(&ctx, req);
  std::map<std::string, std::string> files;
  v1::ResultChunk c;
  while (reader->Read(&c)) files[c.file_name()] += c.data();
  ASSERT_TRUE(reader->Finish().ok());
  std::string last;
  for (const auto& [name, content] : files)
    if (fs::path(name).extension() == ".h5") last = name;  // names sort by step
  ASSERT_FALSE(last.empty());
  const fs::path local = tmp.path() / "final.h5";
  std::ofstream(local, std::ios::binary) << files[last];
  const io::Dataset ids = io::readDataset(local, "ids");
  std::vector<double> sorted = ids.values;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(sorted.size(), 16u);
  for (int i = 0; i < 16; ++i) EXPECT_EQ(sorted[i], i);
}

TEST_F(UploadIntegration, SameContentTwiceIsStoredOnce) {
  Server server(options(data()));
  const std::string bytes = body("a.h5");
  const Sent a = upload(*server.stub, "first.h5", bytes), b = upload(*server.stub, "second.h5", bytes, -1, 333);
  ASSERT_TRUE(a.status.ok() && b.status.ok()) << a.status.error_message() << b.status.error_message();
  EXPECT_EQ(a.file.id(), b.file.id());
  const std::string hex = a.file.id().substr(7);
  std::vector<std::string> stored = filesUnder(inputs());
  std::sort(stored.begin(), stored.end());
  EXPECT_EQ(stored, (std::vector<std::string>{"sha256-" + hex + ".h5", "sha256-" + hex + ".meta"}));
  // Other content: another id and a second file.
  const Sent c = upload(*server.stub, "other.h5", body("c.h5", BodyFault::None, 0.01));
  ASSERT_TRUE(c.status.ok()) << c.status.error_message();
  EXPECT_NE(c.file.id(), a.file.id());
  const auto listed = listInputs(*server.stub);
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0].id(), a.file.id());
  EXPECT_EQ(listed[0].display_name(), "first.h5");  // the first upload names the content
  EXPECT_EQ(listed[0].particle_count(), 16u);
  EXPECT_EQ(listed[1].id(), c.file.id());
}

TEST_F(UploadIntegration, OversizedIsResourceExhausted) {
  ServerOptions o = options(data());
  const std::string bytes = body("big.h5");
  o.maxInputBytes = bytes.size() - 1;
  Server server(o);
  expectRefused(upload(*server.stub, "big.h5", bytes), grpc::StatusCode::RESOURCE_EXHAUSTED, "--max-input-bytes");
  // Announcing less than is sent is refused as soon as the bytes pass the announcement.
  expectRefused(upload(*server.stub, "big.h5", bytes, 200), grpc::StatusCode::INVALID_ARGUMENT,
                "more bytes than the announced");
}

TEST_F(UploadIntegration, TruncatedStreamIsRefused) {
  Server server(options(data()));
  const std::string bytes = body("t.h5");
  expectRefused(upload(*server.stub, "t.h5", bytes.substr(0, bytes.size() / 2), bytes.size()),
                grpc::StatusCode::INVALID_ARGUMENT, "truncated");
  // A client that cancels mid-stream: the server drops the temporary file once its handler ends.
  const Sent s = upload(*server.stub, "t.h5", bytes, -1, 100, 3);
  EXPECT_EQ(s.status.error_code(), grpc::StatusCode::CANCELLED);
  // The handler may still be starting when the client has given up (the file can appear after
  // a first empty look): the directory must be empty and stay empty for 1 s, within 10 s.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  auto emptySince = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < until) {
    const auto now = std::chrono::steady_clock::now();
    if (!filesUnder(inputs()).empty()) emptySince = now;
    else if (now - emptySince >= std::chrono::seconds(1)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(filesUnder(inputs()), std::vector<std::string>{});
  EXPECT_TRUE(listInputs(*server.stub).empty());
}

TEST_F(UploadIntegration, NotHdf5AndInvalidBodiesNameTheReason) {
  Server server(options(data()));
  const Sent junk = upload(*server.stub, "junk.h5", std::string(5000, 'x'));
  expectRefused(junk, grpc::StatusCode::INVALID_ARGUMENT, "'junk.h5' is not a readable HDF5 file");
  EXPECT_EQ(junk.status.error_message().find(".partial"), std::string::npos) << "names a server path";
  expectRefused(upload(*server.stub, "nan.h5", body("nan.h5", BodyFault::NanPosition)), grpc::StatusCode::INVALID_ARGUMENT,
                "input_file: dataset 'position' holds a non-finite value");
  expectRefused(upload(*server.stub, "dup.h5", body("dup.h5", BodyFault::DuplicateIds)),
                grpc::StatusCode::INVALID_ARGUMENT, "dataset 'ids' holds a duplicate id");
  expectRefused(upload(*server.stub, "shape.h5", body("shape.h5", BodyFault::WrongMassShape)),
                grpc::StatusCode::INVALID_ARGUMENT, "dataset 'mass' has shape [8, 2], expected [16]");
  // A stream without metadata first, and an empty announcement.
  grpc::ClientContext ctx;
  v1::InputFile out;
  auto w = server.stub->UploadInput(&ctx, &out);
  v1::UploadInputChunk c;
  c.set_data("abc");
  w->Write(c);
  w->WritesDone();
  expectRefused({w->Finish(), out}, grpc::StatusCode::INVALID_ARGUMENT, "metadata");
  expectRefused(upload(*server.stub, "empty.h5", ""), grpc::StatusCode::INVALID_ARGUMENT, "total_size: must be > 0");
}

TEST_F(UploadIntegration, PathLikeDisplayNameStaysInsideInputs) {
  Server server(options(data()));
  const Sent s = upload(*server.stub, "../x", body("x.h5"));
  ASSERT_TRUE(s.status.ok()) << s.status.error_message();
  EXPECT_EQ(s.file.display_name(), "x");
  EXPECT_FALSE(fs::exists(data() / "x"));
  EXPECT_FALSE(fs::exists(inputs() / "x"));
  const std::string hex = s.file.id().substr(7);
  std::vector<std::string> stored = filesUnder(inputs());
  std::sort(stored.begin(), stored.end());
  EXPECT_EQ(stored, (std::vector<std::string>{"sha256-" + hex + ".h5", "sha256-" + hex + ".meta"}));
  const Sent t = upload(*server.stub, "/etc/passwd", body("y.h5", BodyFault::None, 0.01));
  ASSERT_TRUE(t.status.ok()) << t.status.error_message();
  EXPECT_EQ(t.file.display_name(), "passwd");
  EXPECT_EQ(filesUnder(inputs()).size(), 4u);
}

TEST_F(UploadIntegration, InputIdsInSpecs) {
  Server server(options(data()));
  const Sent s = upload(*server.stub, "b.h5", body("b.h5"));
  ASSERT_TRUE(s.status.ok()) << s.status.error_message();
  // The stored file by its relative path (the older form) works too.
  EXPECT_FALSE(submit(*server.stub, bodySpec("sha256-" + s.file.id().substr(7) + ".h5")).id().empty());
  grpc::Status st;
  submit(*server.stub, bodySpec("sha256:" + std::string(64, '0')), &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("input_file: no uploaded input"), std::string::npos) << st.error_message();
  submit(*server.stub, bodySpec("sha256:../../etc"), &st);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("is not an input id"), std::string::npos) << st.error_message();
}

TEST_F(UploadIntegration, DeleteRefusedWhileAJobUsesIt) {
  ServerOptions o = options(data());
  o.manager.holdStarts = true;  // the job stays queued
  Server server(o);
  const Sent s = upload(*server.stub, "d.h5", body("d.h5"));
  ASSERT_TRUE(s.status.ok()) << s.status.error_message();
  const v1::Job job = submit(*server.stub, bodySpec(s.file.id()));
  ASSERT_FALSE(job.id().empty());
  grpc::Status st = deleteInput(*server.stub, s.file.id());
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(st.error_message().find(job.id()), std::string::npos) << st.error_message();
  EXPECT_EQ(listInputs(*server.stub).size(), 1u);
  cancelJob(*server.stub, job.id());
  st = deleteInput(*server.stub, s.file.id());
  EXPECT_TRUE(st.ok()) << st.error_message();
  EXPECT_EQ(filesUnder(inputs()), std::vector<std::string>{});
  EXPECT_EQ(deleteInput(*server.stub, s.file.id()).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(deleteInput(*server.stub, "body.h5").error_code(), grpc::StatusCode::INVALID_ARGUMENT);
}

TEST_F(UploadIntegration, TokenIsRequired) {
  ServerOptions o = options(data());
  o.token = "secret";
  Server server(o);
  const std::string bytes = body("k.h5");
  expectRefused(upload(*server.stub, "k.h5", bytes), grpc::StatusCode::UNAUTHENTICATED, "bearer token");
  const Sent ok = upload(*server.stub, "k.h5", bytes, -1, 100, 0, "secret");
  EXPECT_TRUE(ok.status.ok()) << ok.status.error_message();
  grpc::ClientContext ctx;
  v1::ListInputsResponse r;
  EXPECT_EQ(server.stub->ListInputs(&ctx, {}, &r).error_code(), grpc::StatusCode::UNAUTHENTICATED);
}

}  // namespace
}  // namespace gsph::server::svctest
