// Helpers of the service tests: an in-process gsphd on 127.0.0.1 (ephemeral port) with stubs,
// spec builders, calls that check their status, and StepGate, which holds a job at a step.
// Tests that need a job to be queued (or running) when a call arrives hold it with
// ManagerConfig::holdStarts / JobManager::holdStarts or a StepGate, never with a sleep.
#pragma once
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <stop_token>
#include <string>
#include <vector>

#include "convert.hpp"
#include "gsph/v1/gsph.grpc.pb.h"
#include "server_app.hpp"
#include "test_util.hpp"

namespace gsph::server::svctest {

namespace fs = std::filesystem;
using gsph::testing::TempDir;

inline ServerOptions options(const fs::path& dataDir) {
  ServerOptions o;
  o.address = "127.0.0.1:0";
  o.manager.dataDir = dataDir;
  o.manager.workers = 1;
  o.manager.threadsPerJob = 1;
  o.manager.queueLimit = 16;
  o.manager.maxParticles = 20000;
  o.manager.checkpointInterval = 0.05;
  o.manager.progressPeriod = 0.02;
  return o;
}

struct Server {
  explicit Server(ServerOptions o) : app(std::make_unique<ServerApp>(std::move(o))) {
    channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(app->port()), grpc::InsecureChannelCredentials());
    stub = v1::Gsph::NewStub(channel);
  }
  JobManager& manager() { return app->manager(); }
  std::unique_ptr<ServerApp> app;
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::Gsph::Stub> stub;
};

inline v1::JobSpec soundSpec(int n, double tEnd, double outputInterval) {
  v1::JobSpec s;
  s.set_scene("sound_wave");
  (*s.mutable_scene_parameters())["n"] = n;
  s.mutable_scheme()->set_method("godunov");
  s.mutable_scheme()->set_interpolation("auto");
  s.set_t_end(tEnd);
  s.set_output_interval(outputInterval);
  return s;
}

inline v1::Job submit(v1::Gsph::Stub& stub, const v1::JobSpec& spec, grpc::Status* status = nullptr) {
  grpc::ClientContext ctx;
  v1::SubmitJobRequest req;
  *req.mutable_spec() = spec;
  v1::Job job;
  const grpc::Status st = stub.SubmitJob(&ctx, req, &job);
  if (status) *status = st;
  else EXPECT_TRUE(st.ok()) << st.error_message();
  return job;
}

inline v1::Job getJob(v1::Gsph::Stub& stub, const std::string& id) {
  grpc::ClientContext ctx;
  v1::GetJobRequest req;
  req.set_job_id(id);
  v1::Job job;
  EXPECT_TRUE(stub.GetJob(&ctx, req, &job).ok());
  return job;
}

inline v1::Job cancelJob(v1::Gsph::Stub& stub, const std::string& id) {
  grpc::ClientContext ctx;
  v1::CancelJobRequest req;
  req.set_job_id(id);
  v1::Job job;
  const grpc::Status st = stub.CancelJob(&ctx, req, &job);
  EXPECT_TRUE(st.ok()) << st.error_message();
  return job;
}

// Reads the whole watch stream (onEvent may stop it early by returning false).
inline std::vector<v1::JobEvent> watchAll(v1::Gsph::Stub& stub, const std::string& id,
                                          const std::function<bool(const v1::JobEvent&)>& onEvent = {},
                                          grpc::Status* status = nullptr, const v1::WatchJobRequest* request = nullptr) {
  grpc::ClientContext ctx;
  v1::WatchJobRequest req;
  if (request) req = *request;
  req.set_job_id(id);
  auto reader = stub.WatchJob(&ctx, req);
  std::vector<v1::JobEvent> events;
  v1::JobEvent ev;
  while (reader->Read(&ev)) {
    events.push_back(ev);
    if (onEvent && !onEvent(ev)) {
      ctx.TryCancel();
      while (reader->Read(&ev)) {
      }
      break;
    }
  }
  const grpc::Status st = reader->Finish();
  if (status) *status = st;
  return events;
}

// Watches a job that the server holds in its queue (ManagerConfig::holdStarts): releases the
// starts once the first event (the QUEUED state) arrived, so that the stream sees the whole run.
inline std::vector<v1::JobEvent> watchFromQueued(Server& s, const std::string& id, const v1::WatchJobRequest* request = nullptr,
                                                 const std::function<bool(const v1::JobEvent&)>& onEvent = {}) {
  bool first = true;
  return watchAll(
      *s.stub, id,
      [&](const v1::JobEvent& e) {
        if (first) {
          first = false;
          EXPECT_TRUE(e.has_job() && e.job().state() == v1::JOB_STATE_QUEUED) << e.DebugString();
          s.manager().holdStarts(false);
        }
        return onEvent ? onEvent(e) : true;
      },
      nullptr, request);
}

inline v1::Job waitDone(v1::Gsph::Stub& stub, const std::string& id) {
  const auto events = watchAll(stub, id);
  EXPECT_FALSE(events.empty());
  return getJob(stub, id);
}

// Downloads every result file of a job into dir; returns the file names.
inline std::vector<std::string> fetchAll(v1::Gsph::Stub& stub, const std::string& id, const fs::path& dir) {
  fs::create_directories(dir);
  grpc::ClientContext ctx;
  v1::FetchResultRequest req;
  req.set_job_id(id);
  auto reader = stub.FetchResult(&ctx, req);
  v1::ResultChunk c;
  std::map<std::string, std::string> files;
  while (reader->Read(&c)) {
    EXPECT_LE(c.data().size(), 1u << 20);
    std::string& f = files[c.file_name()];
    EXPECT_EQ(c.offset(), f.size());
    f += c.data();
    if (c.last()) {
      EXPECT_EQ(f.size(), c.file_size());
    }
  }
  EXPECT_TRUE(reader->Finish().ok());
  std::vector<std::string> names;
  for (const auto& [name, bytes] : files) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    names.push_back(name);
  }
  return names;
}

inline RunResult offlineRun(const v1::JobSpec& spec, const fs::path& dir) {
  RunHooks hooks;
  hooks.threads = 1;
  return runSpec(toRunSpec(spec), dir, false, {}, hooks);
}

// Holds the armed job at a step (ManagerConfig::stepHook = gate.hook()): its worker waits there,
// after the step's progress is published, until release() or the job's stop token (cancel,
// shutdown). Other jobs and other steps pass. The gate must outlive the server.
class StepGate {
 public:
  using Hook = std::function<void(const std::string&, std::int64_t, std::stop_token)>;
  Hook hook() {
    return [this](const std::string& id, std::int64_t step, std::stop_token stop) {
      std::unique_lock l(m_);
      if (id != armed_ || step != step_ || released_) return;
      held_ = true;
      cv_.notify_all();
      cv_.wait(l, stop, [&] { return released_; });
    };
  }
  void arm(const std::string& id, std::int64_t step) {
    std::lock_guard l(m_);
    armed_ = id;
    step_ = step;
  }
  // True once the armed job waits at its step; false after the limit (a hang guard, not a timing).
  bool waitHeld(std::chrono::seconds limit = std::chrono::seconds(120)) {
    std::unique_lock l(m_);
    return cv_.wait_for(l, limit, [&] { return held_; });
  }
  void release() {
    std::lock_guard l(m_);
    released_ = true;
    cv_.notify_all();
  }

 private:
  std::mutex m_;
  std::condition_variable_any cv_;
  std::string armed_;
  std::int64_t step_ = -1;
  bool held_ = false, released_ = false;
};

}  // namespace gsph::server::svctest
