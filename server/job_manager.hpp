// The gRPC-free job manager: queue, workers, cancellation, persistence, progress channels.
// Errors creating a job are thrown (gsph::InvalidArgument, gsph::ResourceExhausted, NotFound);
// errors while running are recorded on the job.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stop_token>
#include <thread>
#include <vector>

#include "job.hpp"
#include "job_runner.hpp"
#include "job_store.hpp"

namespace gsph::server {

struct ManagerConfig {
  std::filesystem::path dataDir;
  int workers = 1;
  int threadsPerJob = 1;
  std::size_t queueLimit = 64;
  std::uint64_t maxParticles = 1'000'000;
  double maxWallTime = 0;          // seconds per job, 0: unlimited
  double checkpointInterval = 30;  // wall seconds between checkpoints, 0: only at shutdown
  double progressPeriod = 0.1;     // wall seconds between published progress events
  std::size_t eventBuffer = 1024;  // progress / field events kept per job for watchers
  // Decodes a stored spec (specJson) back into a RunSpec on restart.
  std::function<RunSpec(const std::string&)> decodeSpec;
};

struct JobEvent {
  enum class Kind { State, Progress, Fields };
  std::uint64_t seq = 0;
  Kind kind = Kind::State;
  JobRecord job;  // Kind::State
  ProgressInfo progress;
  std::shared_ptr<const FieldFrameData> fields;
};

struct WatchOptions {
  bool includeFields = false;
  std::uint32_t fieldStride = 1;
  double fieldInterval = 1.0;
};

struct ListResult {
  std::vector<JobRecord> jobs;
  std::string nextPageToken;
};

class JobManager {
  struct Channel;
  struct Entry;

 public:
  explicit JobManager(ManagerConfig config);
  ~JobManager();  // shutdown()

  // Validates, stores and queues a job; a known non-empty requestId returns the existing job.
  JobRecord submit(const RunSpec& spec, const std::string& specJson, const std::string& requestId,
                   double maxWallTime);
  JobRecord get(const std::string& id) const;
  ListResult list(std::size_t pageSize, const std::string& pageToken, const std::vector<JobState>& states) const;
  JobRecord cancel(const std::string& id);
  std::vector<std::string> resultFiles(const std::string& id) const;
  std::filesystem::path resultDir(const std::string& id) const;

  // A subscription: the current state first, then events in order until the job ends.
  class Watch {
   public:
    ~Watch();
    // Events not seen yet (waiting up to timeout); nullopt once the job ended and all were read.
    std::optional<std::vector<JobEvent>> next(std::chrono::milliseconds timeout);

   private:
    friend class JobManager;
    std::shared_ptr<Channel> ch_;
    WatchOptions opts_;
    std::optional<JobRecord> first_;
    std::uint64_t lastSeq_ = 0;
    bool done_ = false;
  };
  std::unique_ptr<Watch> watch(const std::string& id, const WatchOptions& opts);

  // Stops accepting jobs, stops running jobs with a checkpoint (they stay RUNNING in the store
  // and resume on the next start), joins the workers. Idempotent.
  void shutdown();

 private:
  void workerLoop(std::stop_token stop);
  void runOne(const std::shared_ptr<Entry>& e);
  void setState(Entry& e, JobState s, const std::string& message = "");  // needs mu_
  JobRecord snapshotRecord(const Entry& e) const;                       // needs mu_
  std::shared_ptr<Entry> find(const std::string& id) const;             // needs mu_

  ManagerConfig cfg_;
  JobStore store_;
  mutable std::mutex mu_;
  std::condition_variable_any queueCv_;
  std::map<std::string, std::shared_ptr<Entry>> jobs_;
  std::map<std::int64_t, std::shared_ptr<Entry>> byNum_;
  std::deque<std::shared_ptr<Entry>> queue_;
  bool accepting_ = true;
  std::vector<std::jthread> workers_;
};

}  // namespace gsph::server
