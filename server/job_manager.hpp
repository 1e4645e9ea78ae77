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

#include "cost_model.hpp"
#include "job.hpp"
#include "job_runner.hpp"
#include "job_store.hpp"
#include "mpi_launch.hpp"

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
  bool holdStarts = false;  // begin with starts held (see JobManager::holdStarts)
  // Called by the worker after each step of a job, once its progress is published, with the
  // job's stop token (cancel, shutdown). Tests hold a job at a chosen step with it (waiting here
  // until they release it or the token stops); gsphd leaves it empty. Keep it cheap.
  std::function<void(const std::string& jobId, std::int64_t step, std::stop_token stop)> stepHook;
  int maxDryRuns = 2;  // dry runs at once (each takes an RPC thread and a core); beyond: RESOURCE_EXHAUSTED
  // Called inside a dry run's slot before its work; tests hold a dry run there. gsphd leaves it empty.
  std::function<void()> dryRunHook;
  // How jobs with ranks > 1 start (mpirun, hostfile, arguments, gsph-mpi-worker); the default
  // refuses them (builtWithMpi false).
  MpiLaunch mpi;
};

struct JobEvent {
  enum class Kind { State, Progress, Fields };
  std::uint64_t seq = 0;
  Kind kind = Kind::State;
  JobRecord job;  // Kind::State
  ProgressInfo progress;
  std::shared_ptr<const FieldFrameData> fields;  // Kind::Fields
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
  // The job's stability verdict is recorded with it; strict refuses a job whose verdict warns
  // (InvalidArgument naming the verdict's field).
  JobRecord submit(const RunSpec& spec, const std::string& specJson, const std::string& requestId,
                   double maxWallTime, bool strict = false);
  // Validates as submit does and returns what the job would be (no id, not stored), with its
  // verdict and its cost estimate (cost_model.hpp). ResourceExhausted (field dry_run) while
  // ManagerConfig::maxDryRuns others are in progress.
  JobRecord dryRun(const RunSpec& spec, const std::string& specJson, double maxWallTime, bool strict = false);
  JobRecord get(const std::string& id) const;
  ListResult list(std::size_t pageSize, const std::string& pageToken, const std::vector<JobState>& states) const;
  JobRecord cancel(const std::string& id);
  // Queues a FAILED job again to go on from the checkpoint in its result directory (resumes + 1);
  // FailedPrecondition (field job_id) for a job in another state or without a checkpoint.
  JobRecord resume(const std::string& id);
  std::vector<std::string> resultFiles(const std::string& id) const;
  std::filesystem::path resultDir(const std::string& id) const;

  // A subscription: the current state first, then events in order until the job ends, the last
  // one being its final state. With includeFields, the final state is preceded by a field frame
  // of the newest snapshot of the job (its final state when it succeeded) unless the watcher
  // already had a frame of that step or a later one; for a job that had ended before the watch,
  // that frame comes first, then the final state.
  class Watch {
   public:
    ~Watch();
    // Events not seen yet (waiting up to timeout); nullopt once the job ended and all were read.
    std::optional<std::vector<JobEvent>> next(std::chrono::milliseconds timeout);

   private:
    friend class JobManager;
    // Insert the newest progress (if this watcher has not had it) and the final frame (if due)
    // before the final state event at the end of out, in that order.
    void addFinalEvents(std::vector<JobEvent>& out);
    void addFinalProgress(std::vector<JobEvent>& out);
    void addFinalFrame(std::vector<JobEvent>& out);
    std::shared_ptr<Channel> ch_;
    WatchOptions opts_;
    std::filesystem::path dir_;  // the job's result directory
    std::optional<JobRecord> first_;
    std::uint64_t lastSeq_ = 0;
    std::int64_t lastFrameStep_ = -1;     // step of the newest frame delivered, -1: none
    std::int64_t lastProgressStep_ = -1;  // step of the newest progress delivered, -1: none
    bool done_ = false;
  };
  std::unique_ptr<Watch> watch(const std::string& id, const WatchOptions& opts);

  // Runs action (removing an input file) unless a queued or running job reads file, in which
  // case FailedPrecondition names the job; submissions wait meanwhile.
  void withInputUnused(const std::filesystem::path& file, const std::function<void()>& action);

  // While held, workers start no queued job (running jobs go on, submissions queue up); on
  // release they start the queue in order. Tests use it to watch or cancel a job known to be
  // queued; an operator can use it to drain the server.
  void holdStarts(bool hold);

  // Stops accepting jobs, stops running jobs with a checkpoint (they stay RUNNING in the store
  // and resume on the next start), joins the workers. Idempotent.
  void shutdown();

 private:
  void workerLoop(std::stop_token stop);
  void runOne(const std::shared_ptr<Entry>& e);
  // Validation shared by submit and dryRun: the record of the job (no id) and its setup.
  std::pair<JobRecord, AnySetup> prepare(const RunSpec& spec, const std::string& specJson, double maxWallTime,
                                         bool strict) const;
  void setState(Entry& e, JobState s, const std::string& message = "");  // needs mu_
  JobRecord snapshotRecord(const Entry& e) const;                       // needs mu_
  std::shared_ptr<Entry> find(const std::string& id) const;             // needs mu_

  ManagerConfig cfg_;
  JobStore store_;
  CostModel costs_;
  mutable std::mutex mu_;
  std::condition_variable_any queueCv_;
  std::map<std::string, std::shared_ptr<Entry>> jobs_;
  std::map<std::int64_t, std::shared_ptr<Entry>> byNum_;
  std::deque<std::shared_ptr<Entry>> queue_;
  bool accepting_ = true;
  bool held_ = false;  // holdStarts
  std::atomic<int> dryRuns_{0};  // dry runs in progress (dryRun)
  std::vector<std::jthread> workers_;
};

}  // namespace gsph::server
