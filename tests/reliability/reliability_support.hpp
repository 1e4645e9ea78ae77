// Support for the reliability tests: gsphd as a child process on 127.0.0.1 with an ephemeral
// port (started, killed with SIGKILL or stopped with SIGTERM, always reaped), temporary
// directories, gRPC stubs with deadlines, latency statistics, files and SQLite checks.
#pragma once
#include <fcntl.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "gsph/v1/gsph.grpc.pb.h"

namespace gsph::reliability {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

inline std::string readAll(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}

// Integer from the environment (sizes of the slow runs), else the fallback.
inline long envOr(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : fallback;
}

class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "gsph-rel-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// Runs a program to completion (bounded), output to a file; returns the exit status or -1.
inline int runProgram(const std::vector<std::string>& args, const fs::path& log, std::chrono::seconds limit = 300s) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 1), dup2(fd, 2);
    execv(argv[0], argv.data());
    _exit(127);
  }
  const auto end = Clock::now() + limit;
  int status = 0;
  while (Clock::now() < end) {
    if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(10ms);
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

// gsphd in its own process. Always 127.0.0.1 unless args give another --address.
class Server {
 public:
  struct Options {
    Options(fs::path dir, std::vector<std::string> extra = {}, std::optional<rlim_t> fsize = {})
        : dataDir(std::move(dir)), args(std::move(extra)), fileSizeLimit(fsize) {}
    fs::path dataDir;
    std::vector<std::string> args;           // extra flags
    std::optional<rlim_t> fileSizeLimit;     // RLIMIT_FSIZE of the server (a "full" disk)
    std::string address = "127.0.0.1:0";
    std::chrono::seconds startLimit = 30s;
  };

  explicit Server(Options o) : o_(std::move(o)) {
    static int counter = 0;
    fs::path dir = o_.dataDir.parent_path();  // the nearest existing directory above the data directory
    while (!fs::is_directory(dir) && dir.has_parent_path() && dir != dir.parent_path()) dir = dir.parent_path();
    log_ = dir / ("gsphd-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + ".log");
  }
  ~Server() { kill9(); }
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Starts and waits for "listening on port N"; false if it exited or timed out (see log()).
  bool start() {
    std::vector<std::string> args = {GSPHD_PATH, "--address", o_.address, "--data-dir", o_.dataDir.string()};
    args.insert(args.end(), o_.args.begin(), o_.args.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int fd = open(log_.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const std::size_t logStart = fs::exists(log_) ? fs::file_size(log_) : 0;
    const std::optional<rlim_t> fsize = o_.fileSizeLimit;
    pid_ = fork();
    if (pid_ == 0) {
      if (fsize) {
        signal(SIGXFSZ, SIG_IGN);  // writes beyond the limit fail with EFBIG, as on a full disk
        rlimit r{*fsize, *fsize};
        setrlimit(RLIMIT_FSIZE, &r);
      }
      dup2(fd, 1);
      dup2(fd, 2);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fd);
    const auto end = Clock::now() + o_.startLimit;
    while (Clock::now() < end) {
      const std::string text = readAll(log_).substr(std::min(logStart, fs::file_size(log_)));
      const auto at = text.find("gsphd listening on port ");
      if (at != std::string::npos && text.find('\n', at) != std::string::npos) {
        port_ = std::stoi(text.substr(at + 24));
        return true;
      }
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        exitCode_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        pid_ = -1;
        return false;
      }
      std::this_thread::sleep_for(10ms);
    }
    kill9();
    return false;
  }

  void kill9() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
  }
  // SIGTERM (checkpoint and stop); SIGKILL after the limit. Returns the exit code.
  int stop(std::chrono::seconds limit = 30s) {
    if (pid_ <= 0) return exitCode_;
    kill(pid_, SIGTERM);
    const auto end = Clock::now() + limit;
    int status = 0;
    while (Clock::now() < end) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return exitCode_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(10ms);
    }
    kill9();
    return exitCode_ = -1;
  }
  bool alive() const { return pid_ > 0 && kill(pid_, 0) == 0; }
  // Waits for the process to exit by itself; its exit code or -1 on timeout.
  int waitExit(std::chrono::seconds limit) {
    const auto end = Clock::now() + limit;
    int status = 0;
    while (pid_ > 0 && Clock::now() < end) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return exitCode_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(10ms);
    }
    return pid_ > 0 ? -1 : exitCode_;
  }

  pid_t pid() const { return pid_; }
  int port() const { return port_; }
  std::string target() const { return "127.0.0.1:" + std::to_string(port_); }
  std::string log() const { return readAll(log_); }
  int exitCode() const { return exitCode_; }

  // Resident and peak resident memory (kB) from /proc; 0 if unavailable.
  std::pair<long, long> memoryKb() const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
    long rss = 0, hwm = 0;
    std::string key;
    while (in >> key) {
      if (key == "VmRSS:") in >> rss;
      else if (key == "VmHWM:") in >> hwm;
    }
    return {rss, hwm};
  }

 private:
  Options o_;
  fs::path log_;
  pid_t pid_ = -1;
  int port_ = 0;
  int exitCode_ = -1;
};

// A stub on its own connection (a distinct channel argument keeps channels from sharing one).
inline std::unique_ptr<v1::Gsph::Stub> stub(const std::string& target, int tag = 0,
                                            std::shared_ptr<grpc::ChannelCredentials> creds = nullptr,
                                            const std::string& sslTargetName = "") {
  grpc::ChannelArguments args;
  args.SetInt("gsph.test.connection", tag);
  args.SetMaxReceiveMessageSize(16 << 20);
  if (!sslTargetName.empty()) args.SetSslTargetNameOverride(sslTargetName);
  return v1::Gsph::NewStub(
      grpc::CreateCustomChannel(target, creds ? creds : grpc::InsecureChannelCredentials(), args));
}

inline void deadline(grpc::ClientContext& ctx, std::chrono::milliseconds d, const std::string& token = "") {
  ctx.set_deadline(std::chrono::system_clock::now() + d);
  if (!token.empty()) ctx.AddMetadata("authorization", "Bearer " + token);
}

inline v1::JobSpec soundSpec(int n, double tEnd, double outputInterval, std::uint32_t seed = 1) {
  v1::JobSpec s;
  s.set_scene("sound_wave");
  (*s.mutable_scene_parameters())["n"] = n;
  (*s.mutable_scene_parameters())["seed"] = seed;
  (*s.mutable_scene_parameters())["noise"] = 1e-3;
  s.set_t_end(tEnd);
  s.set_output_interval(outputInterval);
  return s;
}

inline grpc::Status getJob(v1::Gsph::Stub& s, const std::string& id, v1::Job* out, const std::string& token = "") {
  grpc::ClientContext ctx;
  deadline(ctx, 10s, token);
  v1::GetJobRequest req;
  req.set_job_id(id);
  return s.GetJob(&ctx, req, out);
}

inline bool isTerminal(v1::JobState s) {
  return s == v1::JOB_STATE_SUCCEEDED || s == v1::JOB_STATE_FAILED || s == v1::JOB_STATE_CANCELLED;
}

// Polls until the job ends or the limit passes; the last Job seen.
inline v1::Job waitDone(v1::Gsph::Stub& s, const std::string& id, std::chrono::seconds limit = 120s) {
  v1::Job j;
  const auto end = Clock::now() + limit;
  while (Clock::now() < end) {
    if (getJob(s, id, &j).ok() && isTerminal(j.state())) return j;
    std::this_thread::sleep_for(20ms);
  }
  return j;
}

// Every job of the server, by paging ListJobs.
inline std::vector<v1::Job> listAll(v1::Gsph::Stub& s, grpc::Status* st = nullptr) {
  std::vector<v1::Job> out;
  std::string token;
  for (int page = 0; page < 10000; ++page) {
    grpc::ClientContext ctx;
    deadline(ctx, 20s);
    v1::ListJobsRequest req;
    req.set_page_size(100);
    req.set_page_token(token);
    v1::ListJobsResponse resp;
    const grpc::Status status = s.ListJobs(&ctx, req, &resp);
    if (st) *st = status;
    if (!status.ok()) break;
    out.insert(out.end(), resp.jobs().begin(), resp.jobs().end());
    token = resp.next_page_token();
    if (token.empty()) break;
  }
  return out;
}

// PRAGMA integrity_check of an SQLite file (opened read-only): "ok" when sound.
inline std::string integrityCheck(const fs::path& db) {
  sqlite3* h = nullptr;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    sqlite3_close(h);
    return "cannot open";
  }
  std::string result;
  sqlite3_exec(
      h, "PRAGMA integrity_check",
      [](void* r, int, char** v, char**) {
        *static_cast<std::string*>(r) += v[0] ? v[0] : "";
        return 0;
      },
      &result, nullptr);
  sqlite3_close(h);
  return result;
}

// Count of rows in the jobs table, -1 on error.
inline long jobRows(const fs::path& db) {
  sqlite3* h = nullptr;
  long n = -1;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK)
    sqlite3_exec(
        h, "SELECT COUNT(*) FROM jobs",
        [](void* r, int, char** v, char**) {
          *static_cast<long*>(r) = std::strtol(v[0], nullptr, 10);
          return 0;
        },
        &n, nullptr);
  sqlite3_close(h);
  return n;
}

// Latency samples per RPC name, in milliseconds.
class Latencies {
 public:
  void add(const std::string& rpc, double ms) {
    std::lock_guard l(m_);
    s_[rpc].push_back(ms);
  }
  static double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0));
    return v[i];
  }
  std::string table() const {
    std::lock_guard l(m_);
    std::ostringstream o;
    o << "rpc            calls     p50_ms     p99_ms     max_ms\n";
    for (const auto& [name, v] : s_) {
      char line[160];
      std::snprintf(line, sizeof line, "%-12s %7zu %10.3f %10.3f %10.3f\n", name.c_str(), v.size(), quantile(v, 0.5),
                    quantile(v, 0.99), quantile(v, 1.0));
      o << line;
    }
    return o.str();
  }
  std::size_t count(const std::string& rpc) const {
    std::lock_guard l(m_);
    auto it = s_.find(rpc);
    return it == s_.end() ? 0 : it->second.size();
  }

 private:
  mutable std::mutex m_;
  std::map<std::string, std::vector<double>> s_;
};

inline double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace gsph::reliability
