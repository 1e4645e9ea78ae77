// Multi-rank jobs under mpirun (see mpi_launch.hpp).
#include "mpi_launch.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <optional>
#include <regex>

#include "convert.hpp"
#include "health_sampling.hpp"
#include "mpi_progress.hpp"

extern char** environ;

namespace gsph::server {

namespace fs = std::filesystem;

MpiLaunch defaultMpiLaunch(const fs::path& self, bool builtWithMpi) {
  MpiLaunch l;
  l.builtWithMpi = builtWithMpi;
  std::error_code ec;
  const fs::path exe = fs::canonical(self, ec);
  l.worker = (ec ? self : exe).parent_path() / "gsph-mpi-worker";
  l.asRoot = geteuid() == 0;
  return l;
}

std::string findProgram(const std::string& name) {
  if (name.empty()) return "";
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (std::size_t at = 0; at <= dirs.size();) {
    const std::size_t colon = std::min(dirs.find(':', at), dirs.size());
    const std::string dir = dirs.substr(at, colon - at);
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
    at = colon + 1;
  }
  return "";
}

std::string whyNoRanks(const MpiLaunch& l, int ranks) {
  if (ranks <= 1) return "";
  const std::string asked = "a job of " + std::to_string(ranks) + " ranks needs ";
  if (!l.builtWithMpi) return asked + "MPI, and this gsphd was built without it (GSPH_MPI=OFF)";
  if (findProgram(l.mpirun).empty()) return asked + "mpirun, and '" + l.mpirun + "' was not found (gsphd --mpirun)";
  if (access(l.worker.c_str(), X_OK) != 0)
    return asked + "gsph-mpi-worker, and '" + l.worker.string() + "' is not an executable (gsphd --mpi-worker)";
  return "";
}

std::string workerSpecJson(const std::string& specJson, const RunSpec& spec) {
  v1::JobSpec s = specFromJson(specJson);
  s.set_input_file(spec.inputFile);
  return specToJson(s);
}

std::string mpirunFailure(const std::vector<std::string>& lines, int status, const std::vector<long long>& pids) {
  static const std::regex died(R"(process rank (\d+) with PID (\d+) on node (\S+) exited on signal (\d+)(?: \(([^)]*)\))?)");
  std::smatch m;
  for (const std::string& line : lines)
    if (std::regex_search(line, m, died)) {
      // Open MPI 4 reports PID 0 for a rank it did not start itself; the worker's list knows it.
      std::string pid = m[2].str();
      const std::size_t rank = std::stoul(m[1].str());
      if (pid == "0" && rank < pids.size()) pid = std::to_string(pids[rank]);
      return "rank " + m[1].str() + " (PID " + pid + " on " + m[3].str() + ") was killed by signal " + m[4].str() +
             (m[5].matched ? " (" + m[5].str() + ")" : "") + "; mpirun ended the other ranks";
    }
  std::string worker;  // the worker's own error line (an exception on one rank: MPI_Abort)
  for (const std::string& line : lines)
    if (line.rfind("gsph-mpi-worker", 0) == 0) worker = line;
  std::string how = WIFSIGNALED(status) ? "mpirun was killed by signal " + std::to_string(WTERMSIG(status))
                                        : "mpirun exited with status " + std::to_string(WEXITSTATUS(status));
  return worker.empty() ? how : how + ": " + worker;
}

namespace {

using Clock = std::chrono::steady_clock;

void clearResults(const fs::path& dir) {
  for (const std::string& name : resultFiles(dir)) fs::remove(dir / name);
  fs::remove(dir / kCheckpointName);
}

// mpirun in its own process group, stdout and stderr into pipes, stdin from /dev/null.
struct Child {
  pid_t pid = -1;
  int out = -1, err = -1;
};

Child spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env) {
  int out[2], err[2];
  if (pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  if (pipe2(err, O_CLOEXEC) != 0) {
    close(out[0]), close(out[1]);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out[1], 1);
  posix_spawn_file_actions_adddup2(&fa, err[1], 2);
  posix_spawnattr_t at;
  posix_spawnattr_init(&at);
  sigset_t none, defaults;
  sigemptyset(&none);  // gsphd blocks SIGINT / SIGTERM for its sigwait; mpirun must get them
  sigemptyset(&defaults);
  for (int s : {SIGTERM, SIGINT, SIGHUP, SIGPIPE}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&at, &none);
  posix_spawnattr_setsigdefault(&at, &defaults);
  posix_spawnattr_setpgroup(&at, 0);
  posix_spawnattr_setflags(&at, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> a, e;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  for (const auto& s : env) e.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  e.push_back(nullptr);
  Child c;
  const int rc = posix_spawn(&c.pid, a[0], &fa, &at, a.data(), e.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&at);
  close(out[1]);
  close(err[1]);
  if (rc != 0) {
    close(out[0]), close(err[0]);
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  }
  c.out = out[0];
  c.err = err[0];
  return c;
}

// This process's environment, with Open MPI's run-as-root permission when asked.
std::vector<std::string> childEnvironment(bool asRoot) {
  std::vector<std::string> env;
  for (char** p = environ; *p; ++p) {
    const std::string v = *p;
    if (asRoot && (v.rfind("OMPI_ALLOW_RUN_AS_ROOT=", 0) == 0 || v.rfind("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=", 0) == 0))
      continue;
    env.push_back(v);
  }
  if (asRoot) {
    env.emplace_back("OMPI_ALLOW_RUN_AS_ROOT=1");
    env.emplace_back("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1");
  }
  return env;
}

// Splits what a pipe delivers into lines.
struct LineReader {
  int fd = -1;
  std::string partial;
  bool open() const { return fd >= 0; }
  template <class F>
  void read(F&& onLine) {
    char buf[4096];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) return;
    if (n <= 0) {
      if (!partial.empty()) onLine(partial);
      partial.clear();
      close(fd);
      fd = -1;
      return;
    }
    partial.append(buf, static_cast<std::size_t>(n));
    for (std::size_t nl; (nl = partial.find('\n')) != std::string::npos;) {
      onLine(partial.substr(0, nl));
      partial.erase(0, nl + 1);
    }
  }
};

}  // namespace

RunResult runSpecOnRanks(const RunSpec& spec, const std::string& specJson, const fs::path& dir, bool resume,
                         std::stop_token stop, const RunHooks& hooks, const MpiLaunch& launch,
                         const std::function<void(const std::string&)>& log) {
  auto say = [&](const std::string& line) {
    if (log) log(line);
  };
  if (const std::string why = whyNoRanks(launch, spec.ranks); !why.empty()) throw std::runtime_error("ranks: " + why);
  fs::create_directories(dir);
  const fs::path ckpt = dir / kCheckpointName, specFile = dir / "mpi_spec.json";
  const bool resuming = resume && fs::exists(ckpt);
  if (!resuming) clearResults(dir);
  {
    std::ofstream(specFile) << workerSpecJson(specJson, spec) << "\n";
  }
  std::vector<std::string> argv{findProgram(launch.mpirun), "-n", std::to_string(spec.ranks)};
  if (!launch.hostfile.empty()) argv.insert(argv.end(), {"--hostfile", launch.hostfile});
  argv.insert(argv.end(), launch.args.begin(), launch.args.end());
  argv.insert(argv.end(), {launch.worker.string(), specFile.string(), dir.string(), "--threads",
                           std::to_string(std::max(1, hooks.threads)), "--progress", "--progress-period",
                           std::to_string(hooks.progressPeriod.count())});
  if (hooks.checkpointInterval.count() > 0)
    argv.insert(argv.end(), {"--checkpoint-interval", std::to_string(hooks.checkpointInterval.count())});
  if (resuming) argv.insert(argv.end(), {"--checkpoint", ckpt.string()});
  Child child = spawn(argv, childEnvironment(launch.asRoot));
  say("started mpirun (PID " + std::to_string(child.pid) + ", its own process group) for " +
      std::to_string(spec.ranks) + " ranks" + (resuming ? ", from " + ckpt.string() : ""));

  const auto start = Clock::now();
  // The worker's samples (gsph-health lines), summed up as runSpec does its own.
  HealthSampling health(spec, resuming ? hooks.health : HealthSummary{}, start);
  std::optional<ProgressInfo> last;  // the newest progress, snapshot or checkpoint step
  std::optional<double> t0;          // the time of the run's first event (the ETA's rate) ...
  std::optional<Clock::time_point> firstEvent;  // ... and when it came
  std::vector<long long> rankPids;   // by rank (the worker's gsph-ranks line)
  std::deque<std::string> errLines;  // mpirun's standard error, the last 64 lines
  auto onOut = [&](const std::string& line) {
    const std::optional<WorkerEvent> ev = parseWorkerLine(line);
    if (!ev) return;
    if (ev->kind == WorkerEvent::Kind::Ranks) {
      rankPids = ev->pids;
      std::string pids;
      for (std::size_t r = 0; r < ev->pids.size(); ++r) {
        if (r) pids += ", ";
        pids += std::to_string(r) + ": " + std::to_string(ev->pids[r]);
      }
      say("ranks running, PIDs by rank {" + pids + "}");
      return;
    }
    if (ev->kind == WorkerEvent::Kind::Health) {
      health.at(ev->health.step, [&] { return ev->health; });
      return;
    }
    ProgressInfo p = ev->progress;
    if (ev->kind != WorkerEvent::Kind::Progress) {  // keep the newest diagnostics with a later step
      ProgressInfo q = last.value_or(ProgressInfo{});
      q.step = p.step;
      q.t = p.t;
      p = q;
    }
    p.tEnd = spec.tEnd;
    if (health.last()) p.health = *health.last();  // the newest sample, whose step says how old it is
    p.wallTime = std::chrono::duration<double>(Clock::now() - start).count();
    if (!t0) t0 = p.t, firstEvent = Clock::now();  // the rate leaves mpirun's start-up out
    const double running = std::chrono::duration<double>(Clock::now() - *firstEvent).count();
    if (p.t > *t0) p.eta = running * (p.tEnd - p.t) / (p.t - *t0);
    last = p;
    switch (ev->kind) {
      case WorkerEvent::Kind::Ranks:
      case WorkerEvent::Kind::Health:
        break;
      case WorkerEvent::Kind::Progress:
        if (hooks.onProgress) hooks.onProgress(p);
        break;
      case WorkerEvent::Kind::Snapshot:
        if (hooks.wantFields && hooks.onFields)
          if (const std::uint32_t stride = hooks.wantFields()) try {
              if (auto f = newestSnapshotFields(dir, stride)) hooks.onFields(f);
            } catch (const std::exception& e) {
              say(std::string("cannot read the new snapshot for a field frame: ") + e.what());
            }
        break;
      case WorkerEvent::Kind::Checkpoint:
        if (hooks.onCheckpoint) hooks.onCheckpoint(p, health.summary());
        break;
    }
  };
  auto onErr = [&](const std::string& line) {
    say("mpirun: " + line);
    errLines.push_back(line);
    if (errLines.size() > 64) errLines.pop_front();
  };

  LineReader out{child.out, {}}, err{child.err, {}};
  std::optional<Clock::time_point> termSent;
  bool killed = false, wallExceeded = false;
  int status = 0;
  bool exited = false;
  std::optional<Clock::time_point> exitedAt;
  while (true) {  // until mpirun ended and its pipes closed (or 2 s after it ended)
    pollfd fds[2];
    nfds_t n = 0;
    for (LineReader* r : {&out, &err})
      if (r->open()) fds[n++] = {r->fd, POLLIN, 0};
    if (poll(fds, n, 100) > 0)  // (no pipe left open: a 100 ms sleep)
      for (nfds_t i = 0; i < n; ++i)
        if (fds[i].revents) {
          if (fds[i].fd == out.fd) out.read(onOut);
          else err.read(onErr);
        }
    const auto now = Clock::now();
    if (!exited) {
      const pid_t w = waitpid(child.pid, &status, WNOHANG);
      if (w < 0 && errno == ECHILD) status = 255 << 8;  // reaped elsewhere: its status is lost
      if (w == child.pid || (w < 0 && errno == ECHILD)) exited = true, exitedAt = now;
    }
    // A rank left behind holding a pipe must not keep the job open: stop reading 2 s after mpirun ended.
    if (exitedAt && ((!out.open() && !err.open()) || now - *exitedAt > std::chrono::seconds(2))) break;
    if (exited) continue;
    const double wall = std::chrono::duration<double>(now - start).count();
    if (!termSent && hooks.maxWallTime.count() > 0 && wall > hooks.maxWallTime.count()) wallExceeded = true;
    if (!termSent && (stop.stop_requested() || wallExceeded)) {
      kill(-child.pid, SIGTERM);  // mpirun forwards it to the ranks: they checkpoint and stop
      termSent = now;
      say("sent SIGTERM to mpirun's process group");
    }
    if (termSent && !killed && now - *termSent > std::chrono::seconds(20)) {
      kill(-child.pid, SIGKILL);
      killed = true;
      say("mpirun did not end 20 s after SIGTERM: sent SIGKILL to its process group");
    }
  }
  if (out.open()) close(out.fd);
  if (err.open()) close(err.fd);
  std::error_code ec;
  fs::remove(specFile, ec);

  RunResult res;
  res.health = health.summary();
  if (last) res.step = last->step, res.time = last->t;
  const bool completed = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (completed) {
    res.end = RunEnd::Completed;
    fs::remove(ckpt, ec);
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 6 && !health.unhealthy().empty()) {
    res.end = RunEnd::Unhealthy;  // stop_on_instability: the worker kept the snapshot of the step, no checkpoint
    res.message = unhealthyMessage(res.step, health.unhealthy());
    fs::remove(ckpt, ec);
  } else if (termSent) {
    res.end = wallExceeded ? RunEnd::WallTimeExceeded : RunEnd::Stopped;
    if (wallExceeded)
      res.message = "wall time limit of " + std::to_string(hooks.maxWallTime.count()) + " s exceeded at step " +
                    std::to_string(res.step);
  } else {
    res.end = RunEnd::Failed;
    const std::vector<std::string> lines(errLines.begin(), errLines.end());
    std::string failed;  // the worker's own report of a failed run (exit status 4)
    for (const std::string& line : lines)
      if (line.rfind("gsph-mpi-worker: failed: ", 0) == 0) failed = line.substr(25);
    res.message = WIFEXITED(status) && WEXITSTATUS(status) == 4 && !failed.empty() ? failed : mpirunFailure(lines, status, rankPids);
  }
  return res;
}

}  // namespace gsph::server
