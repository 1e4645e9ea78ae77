// The job manager (see job_manager.hpp).
#include "job_manager.hpp"

#include <algorithm>
#include <limits>
#include <set>
#include <utility>

#include <spdlog/spdlog.h>

#include "gsph/errors.hpp"
#include "gsph/setup/setup.hpp"
#include "final_verdict.hpp"
#include "input_store.hpp"
#include "job_channel.hpp"

namespace gsph::server {

namespace {
// Server-side input files live in DATA/inputs; a spec names them relative to it, or by the id of
// an uploaded one (input_store.hpp).
RunSpec resolveInput(RunSpec spec, const std::filesystem::path& dataDir) {
  if (spec.inputFile.empty()) return spec;
  if (spec.inputFile.rfind("sha256:", 0) == 0) {
    const std::filesystem::path file = inputPath(dataDir, spec.inputFile, "input_file");
    if (!std::filesystem::exists(file))
      throw InvalidArgument("input_file", "no uploaded input '" + spec.inputFile + "' on this server (gsph inputs lists them)");
    spec.inputFile = file.string();
    return spec;
  }
  const std::filesystem::path rel(spec.inputFile);
  bool ok = rel.is_relative();
  for (const auto& part : rel) ok = ok && part != "..";
  if (!ok)
    throw InvalidArgument("input_file", "'" + spec.inputFile +
                                            "' must be a relative path inside the server's input directory "
                                            "(DATA/inputs), without '..'");
  spec.inputFile = (dataDir / "inputs" / rel).string();
  return spec;
}

double unixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A state change that cannot be stored (disk full, data directory gone) is logged and kept in
// memory; the store keeps its last committed row (SQLite commits are atomic), so a restart
// sees an older but consistent state and resumes the job from its checkpoint.
void persist(JobStore& store, const JobRecord& r) {
  try {
    store.update(r);
  } catch (const std::exception& e) {
    spdlog::error("cannot store the state of {} ({}): {}", r.id, toString(r.state), e.what());
  }
}
}  // namespace


struct JobManager::Entry {
  JobRecord rec;
  std::shared_ptr<Channel> ch = std::make_shared<Channel>();
  std::stop_source stop;
  enum class StopWhy { None, Cancel, Shutdown };
  std::atomic<StopWhy> why{StopWhy::None};
  std::optional<AnySetup> setup;  // built at submission, handed to the run (jobs resumed at start-up build theirs)
};

JobManager::JobManager(ManagerConfig config)
    : cfg_(std::move(config)),
      store_((std::filesystem::create_directories(cfg_.dataDir), cfg_.dataDir / "jobs.db")) {
  std::filesystem::create_directories(cfg_.dataDir / "jobs");
  std::vector<std::shared_ptr<Entry>> resumed, queued;
  for (JobRecord& r : store_.loadAll()) {
    auto e = std::make_shared<Entry>();
    e->ch->capacity = cfg_.eventBuffer;
    const JobState stored = r.state;
    e->rec = std::move(r);
    if (!isTerminal(stored)) {
      try {
        e->rec.spec = resolveInput(cfg_.decodeSpec(e->rec.specJson), cfg_.dataDir);
      } catch (const std::exception& ex) {
        e->rec.state = JobState::Failed;
        e->rec.finished = unixNow();
        e->rec.message = std::string("cannot decode the stored spec after restart: ") + ex.what();
        store_.update(e->rec);
      }
    }
    if (e->rec.state == JobState::Running) {
      e->rec.state = JobState::Queued;  // until a worker picks it up again
      ++e->rec.resumes;
      store_.update(e->rec);
      resumed.push_back(e);
    } else if (e->rec.state == JobState::Queued) {
      queued.push_back(e);
    }
    if (isTerminal(e->rec.state)) {  // seq 1: the newest progress (none after a restart), 2: the final
      e->ch->ended = true;           // frame, 3: the final state (the first event of a watch)
      e->ch->finalProgressSeq = e->ch->nextSeq++;
      e->ch->finalFrameSeq = e->ch->nextSeq++;
      e->ch->nextSeq++;
    }
    jobs_[e->rec.id] = e;
    byNum_[e->rec.num] = e;
  }
  held_ = cfg_.holdStarts;
  for (auto& e : resumed) queue_.push_back(e);  // interrupted jobs first
  for (auto& e : queued) queue_.push_back(e);
  for (int i = 0; i < std::max(1, cfg_.workers); ++i)
    workers_.emplace_back([this](std::stop_token st) { workerLoop(st); });
}

JobManager::~JobManager() { shutdown(); }

std::filesystem::path JobManager::resultDir(const std::string& id) const {
  if (!isValidJobId(id)) throw NotFound("job_id: malformed job id");  // never a path outside dataDir/jobs
  return cfg_.dataDir / "jobs" / id;
}

void JobManager::withInputUnused(const std::filesystem::path& file, const std::function<void()>& action) {
  std::lock_guard lock(mu_);
  for (const auto& [id, e] : jobs_)
    if ((e->rec.state == JobState::Queued || e->rec.state == JobState::Running) &&
        std::filesystem::path(e->rec.spec.inputFile).lexically_normal() == file.lexically_normal())
      throw FailedPrecondition("input_id: job " + id + " (" + toString(e->rec.state) +
                               ") uses this input; cancel it or wait for it to end");
  action();
}

std::shared_ptr<JobManager::Entry> JobManager::find(const std::string& id) const {
  if (!isValidJobId(id)) throw NotFound("job_id: malformed job id (job- and 32 hex digits), no such job");
  auto it = jobs_.find(id);
  if (it == jobs_.end()) throw NotFound("job_id: no job '" + id + "'");
  return it->second;
}

JobRecord JobManager::snapshotRecord(const Entry& e) const {
  JobRecord r = e.rec;
  if (r.state == JobState::Running) {
    std::lock_guard l(e.ch->m);
    if (e.ch->latest && e.ch->latest->step > r.step) {
      r.step = e.ch->latest->step;
      r.t = e.ch->latest->t;
    }
  }
  return r;
}

void JobManager::setState(Entry& e, JobState s, const std::string& message) {
  e.rec.state = s;
  if (s == JobState::Running) e.rec.started = unixNow();
  if (isTerminal(s)) e.rec.finished = unixNow();
  if (!message.empty()) e.rec.message = message;
  if (isTerminal(s)) e.rec.finalVerdict = finalVerdict(e.rec);
  persist(store_, e.rec);
  std::lock_guard l(e.ch->m);
  JobEvent ev;
  ev.kind = JobEvent::Kind::State;
  ev.job = e.rec;
  if (isTerminal(s)) {  // the results are complete now
    e.ch->finalProgressSeq = e.ch->nextSeq++;
    e.ch->finalFrameSeq = e.ch->nextSeq++;
  }
  e.ch->push(std::move(ev));
  if (isTerminal(s)) {
    e.ch->ended = true;
    e.ch->cv.notify_all();
  }
}

std::pair<JobRecord, AnySetup> JobManager::prepare(const RunSpec& spec, const std::string& specJson,
                                                   double maxWallTime, bool strict) const {
  // Validation: the scene fields and the particle limit first (cheap), then the whole spec.
  const std::size_t n = particleCount(spec);
  if (n > cfg_.maxParticles)
    throw ResourceExhausted("scene_parameters", "the spec creates " + std::to_string(n) +
                                                    " particles; this server allows at most " +
                                                    std::to_string(cfg_.maxParticles));
  if (!(maxWallTime >= 0)) throw InvalidArgument("limits.max_wall_time_s", "must be >= 0");
  if (const std::string why = whyNoRanks(cfg_.mpi, spec.ranks); !why.empty()) throw FailedPrecondition("ranks: " + why);
  AnySetup setup = buildSetup(spec);
  // Scenes that know their size only once built (initial_conditions) are checked here.
  const std::size_t built = std::visit([](const auto& st) { return st.particles.size(); }, setup);
  if (built > cfg_.maxParticles)
    throw ResourceExhausted("input_file", "the initial conditions hold " + std::to_string(built) +
                                              " particles; this server allows at most " + std::to_string(cfg_.maxParticles));
  JobRecord r;
  r.specJson = specJson;
  r.spec = spec;
  r.state = JobState::Queued;
  r.tEnd = spec.tEnd;
  r.particles = built;
  r.dimension = dimensionOf(setup);
  r.interpolation = std::visit([](const auto& st) { return st.scheme.interpolation; }, setup);
  r.verdict = runVerdict(setup, spec.interpolation, initialPressureSigns(setup));  // analysis/run_verdict.hpp
  if (strict && r.verdict->warns())
    throw InvalidArgument(r.verdict->field, r.verdict->warning() + " (refused: strict)");
  const double limit = cfg_.maxWallTime;
  r.maxWallTime = maxWallTime > 0 && limit > 0 ? std::min(maxWallTime, limit) : std::max(maxWallTime, limit);
  return {std::move(r), std::move(setup)};
}

JobRecord JobManager::dryRun(const RunSpec& given, const std::string& specJson, double maxWallTime, bool strict) {
  // Dry runs build the setup and time a few steps on the calling (RPC) thread: at most
  // maxDryRuns at once, beyond that RESOURCE_EXHAUSTED at once rather than a queue of CPU work.
  struct Slot {
    std::atomic<int>& n;
    ~Slot() { --n; }
  };
  const int limit = std::max(1, cfg_.maxDryRuns);
  if (++dryRuns_ > limit) {
    --dryRuns_;
    throw ResourceExhausted("dry_run", std::to_string(limit) + " dry run" + (limit == 1 ? " is" : "s are") +
                                           " in progress, the server's limit (--max-dry-runs); retry later");
  }
  const Slot slot{dryRuns_};
  if (cfg_.dryRunHook) cfg_.dryRunHook();
  const RunSpec spec = resolveInput(given, cfg_.dataDir);
  auto [r, setup] = prepare(spec, specJson, maxWallTime, strict);
  r.state = JobState::Queued;
  r.estimate = costs_.estimate(setup, spec);
  return r;
}

JobRecord JobManager::submit(const RunSpec& given, const std::string& specJson, const std::string& requestId,
                             double maxWallTime, bool strict) {
  const RunSpec spec = resolveInput(given, cfg_.dataDir);
  {
    std::lock_guard lock(mu_);
    if (!requestId.empty())
      for (const auto& [id, e] : jobs_)
        if (e->rec.requestId == requestId) return snapshotRecord(*e);
  }
  auto [prepared, setup] = prepare(spec, specJson, maxWallTime, strict);

  std::lock_guard lock(mu_);
  if (!accepting_) throw Unavailable("the server is shutting down");
  if (!requestId.empty())  // a concurrent retry may have won the race
    for (const auto& [id, e] : jobs_)
      if (e->rec.requestId == requestId) return snapshotRecord(*e);
  if (!spec.inputFile.empty() && !std::filesystem::exists(spec.inputFile))  // deleted since it was read
    throw InvalidArgument("input_file", "'" + given.inputFile + "' was deleted while the job was submitted");
  if (queue_.size() >= cfg_.queueLimit)
    throw ResourceExhausted("queue", "the queue holds " + std::to_string(queue_.size()) + " jobs, the limit is " +
                                         std::to_string(cfg_.queueLimit) + "; retry later");
  auto e = std::make_shared<Entry>();
  e->ch->capacity = cfg_.eventBuffer;
  JobRecord& r = e->rec;
  r = std::move(prepared);
  r.requestId = requestId;
  r.created = unixNow();
  e->setup = std::move(setup);
  try {
    store_.insert(r);
  } catch (const std::exception& ex) {
    throw Unavailable(std::string("data directory: cannot store the new job: ") + ex.what());
  }
  jobs_[r.id] = e;
  byNum_[r.num] = e;
  queue_.push_back(e);
  queueCv_.notify_one();
  return r;
}

JobRecord JobManager::get(const std::string& id) const {
  std::lock_guard lock(mu_);
  return snapshotRecord(*find(id));
}

ListResult JobManager::list(std::size_t pageSize, const std::string& pageToken,
                            const std::vector<JobState>& states) const {
  if (pageSize == 0) pageSize = 50;
  pageSize = std::min<std::size_t>(pageSize, 1000);
  std::int64_t below = std::numeric_limits<std::int64_t>::max();
  if (!pageToken.empty()) {
    std::size_t used = 0;
    try {
      below = std::stoll(pageToken, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != pageToken.size()) throw InvalidArgument("page_token", "malformed page token '" + pageToken + "'");
  }
  std::lock_guard lock(mu_);
  ListResult out;
  for (auto it = std::make_reverse_iterator(byNum_.lower_bound(below)); it != byNum_.rend(); ++it) {
    const Entry& e = *it->second;
    if (!states.empty() && std::find(states.begin(), states.end(), e.rec.state) == states.end()) continue;
    if (out.jobs.size() == pageSize) {
      out.nextPageToken = std::to_string(out.jobs.back().num);
      break;
    }
    out.jobs.push_back(snapshotRecord(e));
  }
  return out;
}

JobRecord JobManager::cancel(const std::string& id) {
  std::lock_guard lock(mu_);
  auto e = find(id);
  if (e->rec.state == JobState::Queued) {
    queue_.erase(std::remove(queue_.begin(), queue_.end(), e), queue_.end());
    setState(*e, JobState::Cancelled, "cancelled before it started");
  } else if (e->rec.state == JobState::Running) {
    const JobRecord before = snapshotRecord(*e);  // the last step published before the request
    e->why = Entry::StopWhy::Cancel;
    e->stop.request_stop();
    return before;
  }
  return snapshotRecord(*e);
}

JobRecord JobManager::resume(const std::string& id) {
  std::lock_guard lock(mu_);
  auto e = find(id);
  if (e->rec.state != JobState::Failed)
    throw FailedPrecondition("job_id: job " + id + " is " + toString(e->rec.state) + "; only a FAILED job resumes");
  if (!std::filesystem::exists(resultDir(id) / kCheckpointName))
    throw FailedPrecondition("job_id: job " + id + " has no checkpoint to resume from");
  if (!accepting_) throw Unavailable("the server is shutting down");
  if (queue_.size() >= cfg_.queueLimit)
    throw ResourceExhausted("queue", "the queue holds " + std::to_string(queue_.size()) + " jobs; retry later");
  e->rec.spec = resolveInput(cfg_.decodeSpec(e->rec.specJson), cfg_.dataDir);  // terminal jobs keep no decoded spec
  if (const std::string why = whyNoRanks(cfg_.mpi, e->rec.spec.ranks); !why.empty()) throw FailedPrecondition("ranks: " + why);
  e->rec.state = JobState::Queued;
  e->rec.finished = 0;
  e->rec.message.clear();
  e->rec.finalVerdict.clear();
  e->rec.failureStep = 0;
  e->rec.failureTime = 0;
  ++e->rec.resumes;
  e->stop = std::stop_source{};
  e->why = Entry::StopWhy::None;
  e->ch = std::make_shared<Channel>();  // watchers of the failed run keep its ended channel
  e->ch->capacity = cfg_.eventBuffer;
  persist(store_, e->rec);
  queue_.push_back(e);
  queueCv_.notify_one();
  return snapshotRecord(*e);
}

std::vector<std::string> JobManager::resultFiles(const std::string& id) const {
  {
    std::lock_guard lock(mu_);
    find(id);
  }
  return server::resultFiles(resultDir(id));
}

std::unique_ptr<JobManager::Watch> JobManager::watch(const std::string& id, const WatchOptions& opts) {
  std::lock_guard lock(mu_);
  auto e = find(id);
  auto w = std::unique_ptr<Watch>(new Watch);
  w->ch_ = e->ch;
  w->opts_ = opts;
  w->opts_.fieldStride = std::max<std::uint32_t>(1, opts.fieldStride);
  if (!(w->opts_.fieldInterval > 0)) w->opts_.fieldInterval = 1.0;
  w->dir_ = resultDir(id);
  w->first_ = snapshotRecord(*e);
  std::lock_guard l(e->ch->m);
  w->lastSeq_ = e->ch->nextSeq - 1;
  if (opts.includeFields) {
    e->ch->fieldRequests.insert({w->opts_.fieldInterval, w->opts_.fieldStride});
    e->ch->updateFieldWants();
    e->ch->lastFrame = {};  // a new field watcher gets a frame at the next step
  }
  return w;
}

void JobManager::holdStarts(bool hold) {
  std::lock_guard lock(mu_);
  held_ = hold;
  if (!hold) queueCv_.notify_all();
}

void JobManager::workerLoop(std::stop_token stop) {
  while (true) {
    std::shared_ptr<Entry> e;
    {
      std::unique_lock lock(mu_);
      queueCv_.wait(lock, stop, [&] { return !queue_.empty() && !held_; });
      if (stop.stop_requested() || !accepting_) return;
      e = queue_.front();
      queue_.pop_front();
      setState(*e, JobState::Running);
    }
    runOne(e);
  }
}

void JobManager::runOne(const std::shared_ptr<Entry>& e) {
  const std::string id = e->rec.id;
  const RunSpec spec = e->rec.spec;
  const std::shared_ptr<Channel> channel = e->ch;  // resume() gives the entry a new one later
  Channel& ch = *channel;
  RunHooks hooks;
  hooks.threads = cfg_.threadsPerJob;
  hooks.checkpointInterval = std::chrono::duration<double>(cfg_.checkpointInterval);
  hooks.maxWallTime = std::chrono::duration<double>(e->rec.maxWallTime);
  hooks.progressPeriod = std::chrono::duration<double>(cfg_.progressPeriod);
  if (e->rec.health) hooks.health = *e->rec.health;  // a resumed run goes on with its summary
  const std::stop_token stop = e->stop.get_token();
  hooks.onProgress = [&](const ProgressInfo& p) { ch.pushProgress(p); };
  hooks.onStep = [&](const ProgressInfo& p) {
    if (cfg_.stepHook) cfg_.stepHook(id, p.step, stop);
  };
  hooks.wantFields = [&]() -> std::uint32_t {
    const std::uint32_t stride = ch.fieldStride.load(std::memory_order_relaxed);
    if (stride == 0) return 0;
    std::lock_guard l(ch.m);
    const auto now = std::chrono::steady_clock::now();
    if (now - ch.lastFrame < std::chrono::duration<double>(ch.fieldInterval)) return 0;
    ch.lastFrame = now;
    return ch.fieldStride;
  };
  hooks.onFields = [&](std::shared_ptr<const FieldFrameData> f) { ch.pushFields(std::move(f)); };
  hooks.onCheckpoint = [&](const ProgressInfo& p, const HealthSummary& health) {
    std::lock_guard lock(mu_);
    e->rec.step = p.step;
    e->rec.t = p.t;
    e->rec.health = health;
    persist(store_, e->rec);
  };

  RunResult r;
  try {
    std::optional<AnySetup> setup = std::exchange(e->setup, std::nullopt);
    if (!setup) {  // a job resumed after a restart, or run again: its setup is built here
      setup = buildSetup(spec);
      std::optional<RunVerdict> verdict;  // a job of a store from before verdicts were kept gets one now
      if (!e->rec.verdict) verdict = runVerdict(*setup, spec.interpolation, initialPressureSigns(*setup));
      std::lock_guard lock(mu_);
      e->rec.interpolation = std::visit([](const auto& st) { return st.scheme.interpolation; }, *setup);
      if (verdict) e->rec.verdict = std::move(verdict);
      persist(store_, e->rec);  // the rule and the verdict are kept with the job
    }
    if (spec.ranks > 1)  // gsph-mpi-worker under mpirun (mpi_launch.hpp); the setup was only for the verdict
      r = runSpecOnRanks(spec, e->rec.specJson, resultDir(id), /*resume=*/true, stop, hooks, cfg_.mpi,
                         [&id](const std::string& line) { spdlog::info("{}: {}", id, line); });
    else
      r = runSpec(spec, resultDir(id), /*resume=*/true, stop, hooks, std::move(setup));
  } catch (const std::exception& ex) {
    std::lock_guard lock(mu_);
    setState(*e, JobState::Failed, std::string(e->rec.resumes > 0 ? "cannot resume: " : "cannot start: ") + ex.what());
    return;
  }
  std::lock_guard lock(mu_);
  e->rec.step = r.step;
  e->rec.t = r.time;
  e->rec.health = r.health;
  switch (r.end) {
    case RunEnd::Completed:
      setState(*e, JobState::Succeeded);
      break;
    case RunEnd::Failed:
    case RunEnd::WallTimeExceeded:
    case RunEnd::Unhealthy:
      e->rec.failureStep = r.step;
      e->rec.failureTime = r.time;
      setState(*e, JobState::Failed, r.message);
      break;
    case RunEnd::Stopped:
      if (e->why == Entry::StopWhy::Shutdown) {
        persist(store_, e->rec);  // stays RUNNING with its checkpoint; resumes on the next start
        ch.close();
      } else {
        std::error_code ec;  // a cancelled job never resumes: its snapshots stay, its checkpoint goes
        std::filesystem::remove(resultDir(id) / kCheckpointName, ec);
        setState(*e, JobState::Cancelled, "cancelled at step " + std::to_string(r.step));
      }
      break;
  }
}

void JobManager::shutdown() {
  {
    std::lock_guard lock(mu_);
    if (!accepting_ && workers_.empty()) return;
    accepting_ = false;
    for (auto& [id, e] : jobs_)
      if (e->rec.state == JobState::Running) {
        e->why = Entry::StopWhy::Shutdown;
        e->stop.request_stop();
      }
  }
  for (auto& w : workers_) w.request_stop();
  workers_.clear();  // joins
  std::lock_guard lock(mu_);
  for (auto& [id, e] : jobs_) e->ch->close();
}

}  // namespace gsph::server
