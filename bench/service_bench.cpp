// Service benchmark: (1) submit-to-running latency of an idle in-process gsphd (median, p99);
// (2) run time of one job offline vs through the service with no watcher, with a progress
// watcher, and with a field-frame watcher, interleaved over repetitions (medians reported).
//   gsph_service_bench [--latency-jobs N] [--reps R] [--n PARTICLES] [--t-end T]
#include <grpcpp/grpcpp.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "convert.hpp"
#include "gsph/v1/gsph.grpc.pb.h"
#include "server_app.hpp"

namespace {

using namespace gsph;
using namespace gsph::server;
namespace fs = std::filesystem;

double unixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// CPU seconds of the whole process (server, client and engine threads): the cost of streaming
// shows up here even when other load on the machine makes wall times noisy.
double cpuNow() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  return i + 1 < v.size() ? v[i] + (pos - i) * (v[i + 1] - v[i]) : v.back();
}

v1::JobSpec soundSpec(int n, double tEnd) {
  v1::JobSpec s;
  s.set_scene("sound_wave");
  (*s.mutable_scene_parameters())["n"] = n;
  s.set_t_end(tEnd);
  return s;
}

// Follows a job to its end; returns the number of events read.
int drain(v1::Gsph::Stub& stub, const std::string& id, const v1::WatchJobRequest* base = nullptr) {
  grpc::ClientContext ctx;
  v1::WatchJobRequest req;
  if (base) req = *base;
  req.set_job_id(id);
  auto r = stub.WatchJob(&ctx, req);
  v1::JobEvent ev;
  int n = 0;
  while (r->Read(&ev)) ++n;
  r->Finish();
  return n;
}

v1::Job get(v1::Gsph::Stub& stub, const std::string& id) {
  grpc::ClientContext ctx;
  v1::GetJobRequest req;
  req.set_job_id(id);
  v1::Job j;
  stub.GetJob(&ctx, req, &j);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  int latencyJobs = 200, reps = 5, n = 2000;
  double tEnd = 0.2;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--latency-jobs")) latencyJobs = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--reps")) reps = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--n")) n = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--t-end")) tEnd = std::atof(argv[i + 1]);
  }
  std::random_device rd;
  const fs::path tmp = fs::temp_directory_path() / ("gsph-bench-" + std::to_string(rd()));
  spdlog::set_level(spdlog::level::warn);
  ServerOptions o;
  o.address = "127.0.0.1:0";
  o.manager.dataDir = tmp / "data";
  o.manager.workers = 1;
  o.manager.threadsPerJob = 1;
  o.manager.queueLimit = 1000;
  o.manager.checkpointInterval = 0;
  ServerApp app(o);
  auto channel = grpc::CreateChannel("127.0.0.1:" + std::to_string(app.port()), grpc::InsecureChannelCredentials());
  auto stub = v1::Gsph::NewStub(channel);

  // (1) Submit-to-running: client clock before SubmitJob to the server's started stamp (same host).
  std::vector<double> latency;
  for (int i = 0; i < latencyJobs; ++i) {
    const double t0 = unixNow();
    grpc::ClientContext ctx;
    v1::SubmitJobRequest req;
    *req.mutable_spec() = soundSpec(16, 1e-3);
    v1::Job job;
    if (!stub->SubmitJob(&ctx, req, &job).ok()) return 1;
    drain(*stub, job.id());
    const v1::Job done = get(*stub, job.id());
    latency.push_back(done.started_unix_s() - t0);
  }
  std::printf("submit-to-running latency, idle server, %d jobs: median %.3f ms, p99 %.3f ms\n", latencyJobs,
              1e3 * quantile(latency, 0.5), 1e3 * quantile(latency, 0.99));

  // (2) Streaming overhead: the same spec offline (runSpec, as `gsphd run`) and as a job.
  const v1::JobSpec spec = soundSpec(n, tEnd);
  std::vector<double> offline, quiet, progress, fields;
  std::vector<double> cpuOffline, cpuQuiet, cpuProgress, cpuFields;
  std::int64_t steps = 0;
  for (int r = 0; r < reps; ++r) {
    {
      RunHooks hooks;
      hooks.threads = 1;
      const auto a = std::chrono::steady_clock::now();
      const double c0 = cpuNow();
      const RunResult res = runSpec(toRunSpec(spec), tmp / ("offline" + std::to_string(r)), false, {}, hooks);
      offline.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
      cpuOffline.push_back(cpuNow() - c0);
      steps = res.step;
    }
    for (int mode = 0; mode < 3; ++mode) {
      const double c0 = cpuNow();
      grpc::ClientContext ctx;
      v1::SubmitJobRequest req;
      *req.mutable_spec() = spec;
      v1::Job job;
      if (!stub->SubmitJob(&ctx, req, &job).ok()) return 1;
      v1::WatchJobRequest w;
      w.set_include_fields(mode == 2);
      w.set_field_stride(1);
      w.set_field_interval_s(0.1);
      if (mode == 0) {
        while (get(*stub, job.id()).state() < v1::JOB_STATE_SUCCEEDED)
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
      } else {
        drain(*stub, job.id(), &w);
      }
      const v1::Job done = get(*stub, job.id());
      const double run = done.finished_unix_s() - done.started_unix_s();
      (mode == 0 ? quiet : mode == 1 ? progress : fields).push_back(run);
      (mode == 0 ? cpuQuiet : mode == 1 ? cpuProgress : cpuFields).push_back(cpuNow() - c0);
    }
  }
  const double off = quantile(offline, 0.5);
  auto report = [&](const char* what, const std::vector<double>& v) {
    const double m = quantile(v, 0.5);
    std::printf("  %-34s median %.3f s (min %.3f, max %.3f)  %+.2f %% vs offline\n", what, m,
                *std::min_element(v.begin(), v.end()), *std::max_element(v.begin(), v.end()), 100 * (m - off) / off);
  };
  std::printf("run time, sound_wave n = %d, t_end = %g (%lld steps), %d repetitions, 1 thread:\n", n, tEnd,
              static_cast<long long>(steps), reps);
  std::printf("  %-34s median %.3f s (min %.3f, max %.3f)\n", "offline (gsphd run)", off,
              *std::min_element(offline.begin(), offline.end()), *std::max_element(offline.begin(), offline.end()));
  report("service, no watcher", quiet);
  report("service, progress watcher", progress);
  report("service, progress + fields 10/s", fields);
  const double cpuOff = quantile(cpuOffline, 0.5);
  std::printf("process CPU time per job (server + watcher + engine threads):\n  %-34s median %.3f s\n",
              "offline (gsphd run)", cpuOff);
  auto reportCpu = [&](const char* what, const std::vector<double>& v) {
    const double m = quantile(v, 0.5);
    std::printf("  %-34s median %.3f s  %+.2f %% vs offline\n", what, m, 100 * (m - cpuOff) / cpuOff);
  };
  reportCpu("service, no watcher (polling)", cpuQuiet);
  reportCpu("service, progress watcher", cpuProgress);
  reportCpu("service, progress + fields 10/s", cpuFields);
  app.shutdown();
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return 0;
}
