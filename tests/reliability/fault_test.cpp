// Faults: kill -9 of the server at random moments with restarts on the same data directory
// (every job accounted for, resumed jobs bit-identical to uninterrupted runs, SQLite sound), an
// unwritable or full data directory, clients that vanish mid-stream, a job whose physics goes
// non-finite.
#include <google/protobuf/util/json_util.h>

#include <atomic>
#include <iostream>
#include <set>

#include "reliability_support.hpp"

namespace gsph::reliability {
namespace {

std::string toJson(const v1::JobSpec& spec) {
  std::string out;
  (void)google::protobuf::util::MessageToJsonString(spec, &out);
  return out;
}

// The snapshot files (.h5) of a result directory, sorted.
std::vector<std::string> snapshots(const fs::path& dir) {
  std::vector<std::string> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".h5" && e.path().filename().string().rfind("snapshot_", 0) == 0)
      out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Jobs of the kill test: sound waves of a few hundred particles, each a second or so of work.
v1::JobSpec killSpec(int k) { return soundSpec(300 + 50 * (k % 5), 1.5 + 0.25 * (k % 3), 0.5, 100 + k); }

void killAndRecover(int kills, int initialJobs, std::uint32_t seed) {
  TempDir tmp;
  const fs::path data = tmp.path() / "data";
  const std::vector<std::string> args = {"--workers", "2", "--threads-per-job", "1", "--checkpoint-interval",
                                         "0.05", "--progress-period", "0.05", "--log-level", "warn"};
  std::mt19937 rng(seed);
  std::cout << "kill -9 test: seed " << seed << ", " << kills << " kills\n";

  std::vector<std::string> requestIds;      // every request id ever sent (at most one job each)
  std::set<std::string> acknowledged;       // those whose SubmitJob returned OK
  auto submit = [&](v1::Gsph::Stub& s, int k) {
    v1::SubmitJobRequest req;
    *req.mutable_spec() = killSpec(k);
    req.set_request_id("kill-" + std::to_string(k));
    if (std::find(requestIds.begin(), requestIds.end(), req.request_id()) == requestIds.end())
      requestIds.push_back(req.request_id());
    grpc::ClientContext ctx;
    deadline(ctx, 5s);
    v1::Job j;
    const grpc::Status st = s.SubmitJob(&ctx, req, &j);
    if (st.ok()) acknowledged.insert(req.request_id());
    return st;
  };

  int nextJob = 0;
  int killsDone = 0;
  int checkpointsAtKill = 0;  // job directories holding a checkpoint when the server died
  for (int round = 0; round < kills; ++round) {
    Server server({data, args});
    ASSERT_TRUE(server.start()) << "restart " << round << ":\n" << server.log();
    auto s = stub(server.target(), round);
    if (round == 0) {
      for (; nextJob < initialJobs; ++nextJob) ASSERT_TRUE(submit(*s, nextJob).ok());
    }
    // Submissions racing the kill: a thread submits new jobs until the server dies.
    std::atomic<bool> stopSubmitting{false};
    std::thread racer;
    if (round % 3 == 1) {
      const int k = nextJob++;
      const auto delay = std::chrono::milliseconds(rng() % 200);
      racer = std::thread([&, k, delay] {
        auto rs = stub(server.target(), 1000 + round);
        std::this_thread::sleep_for(delay);
        if (!stopSubmitting) submit(*rs, k);
      });
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(150 + rng() % 600));
    server.kill9();
    stopSubmitting = true;
    if (racer.joinable()) racer.join();
    ++killsDone;
    if (fs::is_directory(data / "jobs"))
      for (const auto& d : fs::directory_iterator(data / "jobs")) checkpointsAtKill += fs::exists(d.path() / "checkpoint.h5");
    ASSERT_EQ(integrityCheck(data / "jobs.db"), "ok") << "after kill " << round;
    ASSERT_GE(jobRows(data / "jobs.db"), static_cast<long>(acknowledged.size())) << "an acknowledged job was lost";
  }

  // Final run: resubmit every request id (a stored one returns its job), let everything end.
  Server server({data, args});
  ASSERT_TRUE(server.start()) << server.log();
  auto s = stub(server.target(), 9999);
  for (int k = 0; k < nextJob; ++k) ASSERT_TRUE(submit(*s, k).ok()) << k;
  const std::vector<v1::Job> listed = listAll(*s);
  std::map<std::string, int> perRequest;
  for (const auto& j : listed) ++perRequest[j.request_id()];
  EXPECT_EQ(listed.size(), requestIds.size());
  for (const auto& r : requestIds) EXPECT_EQ(perRequest[r], 1) << r << ": jobs with this request id";

  int resumed = 0;
  for (const auto& listedJob : listed) {
    const v1::Job j = waitDone(*s, listedJob.id(), 300s);
    ASSERT_EQ(j.state(), v1::JOB_STATE_SUCCEEDED) << j.id() << ": " << j.message();
    resumed += j.resumes() > 0;
    // The uninterrupted run of the same spec, offline (same files as a job).
    const int k = std::stoi(j.request_id().substr(5));
    const fs::path ref = tmp.path() / ("ref-" + std::to_string(k));
    writeFile(tmp.path() / "spec.json", toJson(killSpec(k)));
    ASSERT_EQ(runProgram({GSPHD_PATH, "run", (tmp.path() / "spec.json").string(), "-o", ref.string(), "--threads", "1"},
                         tmp.path() / "ref.log"),
              0)
        << readAll(tmp.path() / "ref.log");
    const std::vector<std::string> got = snapshots(data / "jobs" / j.id()), want = snapshots(ref);
    ASSERT_EQ(got, want) << j.id();
    ASSERT_FALSE(want.empty());
    for (const auto& f : want)
      EXPECT_TRUE(readAll(data / "jobs" / j.id() / f) == readAll(ref / f))
          << j.id() << " (resumed " << j.resumes() << " times): " << f << " differs from the uninterrupted run";
  }
  EXPECT_EQ(server.stop(), 0);
  EXPECT_EQ(integrityCheck(data / "jobs.db"), "ok");
  EXPECT_GE(killsDone, kills);
  EXPECT_GT(resumed, 0) << "no job was interrupted: the kills missed every running job";
  EXPECT_GT(checkpointsAtKill, 0) << "no kill left a checkpoint to resume from";
  std::cout << "kill -9 test: " << killsDone << " kills, " << listed.size() << " jobs, " << resumed
            << " interrupted and resumed, " << checkpointsAtKill
            << " checkpoints on disk at the kills; every snapshot bit-identical to uninterrupted runs\n";
}

TEST(FaultIntegration, KillNineTenTimesLosesNothing) {
  killAndRecover(10, 3, static_cast<std::uint32_t>(envOr("GSPH_KILL_SEED", 7)));
}

TEST(FaultSlow, KillNineManyTimes) {
  killAndRecover(static_cast<int>(envOr("GSPH_KILLS", 30)), static_cast<int>(envOr("GSPH_KILL_JOBS", 6)),
                 static_cast<std::uint32_t>(envOr("GSPH_KILL_SEED", 11)));
}

TEST(FaultIntegration, UnwritableDataDirectoryIsAClearError) {
  TempDir tmp;
  writeFile(tmp.path() / "a-file", "x");
  {
    Server server({tmp.path() / "a-file" / "data", {}});
    EXPECT_FALSE(server.start());
    EXPECT_NE(server.exitCode(), 0);
    EXPECT_NE(server.log().find("data directory"), std::string::npos) << server.log();
    EXPECT_NE(server.log().find("cannot be created"), std::string::npos) << server.log();
  }
  if (geteuid() != 0) {  // permission bits do not stop root
    const fs::path ro = tmp.path() / "ro";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    Server server({ro, {}});
    EXPECT_FALSE(server.start());
    EXPECT_NE(server.log().find("is not writable"), std::string::npos) << server.log();
    EXPECT_FALSE(fs::exists(ro / "jobs.db"));
  }
}

// A disk that fills up (RLIMIT_FSIZE: writes past 200 kB fail with EFBIG): a job whose
// snapshot does not fit ends FAILED with the reason, the server keeps serving, small jobs still
// succeed, the store stays sound and a restart on a roomy disk shows the same states.
TEST(FaultIntegration, FullDataDirectoryFailsTheJobNotTheServer) {
  TempDir tmp;
  const fs::path data = tmp.path() / "data";
  std::string bigId, smallId;
  {
    Server server({data, {"--checkpoint-interval", "0", "--log-level", "warn"}, 200 * 1024});
    ASSERT_TRUE(server.start()) << server.log();
    auto s = stub(server.target());
    v1::SubmitJobRequest req;
    *req.mutable_spec() = soundSpec(20000, 1e-4, 0);  // each snapshot is a few MB
    grpc::ClientContext ctx;
    deadline(ctx, 20s);
    v1::Job big;
    ASSERT_TRUE(s->SubmitJob(&ctx, req, &big).ok());
    bigId = big.id();
    const v1::Job bigEnd = waitDone(*s, bigId, 120s);
    EXPECT_EQ(bigEnd.state(), v1::JOB_STATE_FAILED);
    EXPECT_FALSE(bigEnd.message().empty());
    std::cout << "full disk: job message: " << bigEnd.message() << "\n";
    EXPECT_TRUE(server.alive());
    grpc::ClientContext ctx2;
    deadline(ctx2, 20s);
    *req.mutable_spec() = soundSpec(64, 0.05, 0);
    v1::Job small;
    ASSERT_TRUE(s->SubmitJob(&ctx2, req, &small).ok());
    smallId = small.id();
    EXPECT_EQ(waitDone(*s, smallId, 120s).state(), v1::JOB_STATE_SUCCEEDED);
    for (const auto& f : fs::directory_iterator(data / "jobs" / bigId))
      EXPECT_NE(f.path().extension(), ".h5") << "a partial snapshot is left as a result: " << f.path();
    EXPECT_EQ(server.stop(), 0) << server.log();
  }
  EXPECT_EQ(integrityCheck(data / "jobs.db"), "ok");
  Server server({data, {"--log-level", "warn"}});
  ASSERT_TRUE(server.start()) << server.log();
  auto s = stub(server.target());
  v1::Job j;
  ASSERT_TRUE(getJob(*s, bigId, &j).ok());
  EXPECT_EQ(j.state(), v1::JOB_STATE_FAILED);
  ASSERT_TRUE(getJob(*s, smallId, &j).ok());
  EXPECT_EQ(j.state(), v1::JOB_STATE_SUCCEEDED);
  EXPECT_GE(j.result_files_size(), 2);  // initial and final snapshot
  EXPECT_EQ(server.stop(), 0);
}

// A `gsph watch --json` client of job on its own connection, output to out / err; the watcher
// is mid-stream once out holds its first event (the current state).
pid_t startWatcher(const std::string& target, const std::string& job, const fs::path& out, const fs::path& err) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fo = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), fe = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fo, 1), dup2(fe, 2);
    execl(GSPH_CLI_PATH, GSPH_CLI_PATH, "--server", target.c_str(), "watch", job.c_str(), "--json", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Clients killed with SIGKILL in the middle of a watch stream: the server notices, frees their
// stream slots, and the job and other clients are unaffected. Each round's watchers are killed
// only once they have received an event (not after a fixed sleep); a watcher that the server
// turns away because a killed client's slot is not freed yet (it notices within a moment, not
// at once) is started again, and the end of the test checks that every slot does come back.
TEST(FaultIntegration, VanishingClientsLeaveTheServerUnaffected) {
  TempDir tmp;
  Server server({tmp.path() / "data", {"--max-streams-per-client", "2", "--progress-period", "0.01", "--log-level", "warn"}});
  ASSERT_TRUE(server.start()) << server.log();
  auto s = stub(server.target());
  v1::SubmitJobRequest req;
  *req.mutable_spec() = soundSpec(2000, 1000, 0);  // runs until cancelled
  grpc::ClientContext ctx;
  deadline(ctx, 20s);
  v1::Job job;
  ASSERT_TRUE(s->SubmitJob(&ctx, req, &job).ok());
  int turnedAway = 0;
  for (int round = 0; round < 5; ++round) {
    std::vector<pid_t> pids;
    std::vector<fs::path> outs, errs;
    for (int c = 0; c < 2; ++c) {
      outs.push_back(tmp.path() / ("watch-" + std::to_string(c) + ".out"));
      errs.push_back(tmp.path() / ("watch-" + std::to_string(c) + ".err"));
      pids.push_back(startWatcher(server.target(), job.id(), outs[c], errs[c]));
    }
    // Both watchers mid-stream at once (both slots in use), then both killed.
    for (int c = 0; c < 2; ++c) {
      bool midStream = false;
      for (const auto end = Clock::now() + 60s; !midStream && Clock::now() < end;) {  // a hang guard
        midStream = readAll(outs[c]).find('\n') != std::string::npos;
        int status = 0;
        if (!midStream && waitpid(pids[c], &status, WNOHANG) == pids[c]) {
          const bool slotBusy = WIFEXITED(status) && WEXITSTATUS(status) == 3 &&
                                readAll(errs[c]).find("streams") != std::string::npos;
          ASSERT_TRUE(slotBusy) << "the watcher ended early: " << readAll(errs[c]);
          ++turnedAway;
          std::this_thread::sleep_for(10ms);
          pids[c] = startWatcher(server.target(), job.id(), outs[c], errs[c]);
        } else if (!midStream) {
          std::this_thread::sleep_for(5ms);
        }
      }
      ASSERT_TRUE(midStream) << "round " << round << ": no event within 60 s: " << readAll(errs[c]);
    }
    for (pid_t p : pids) {
      int status = 0;
      EXPECT_EQ(waitpid(p, &status, WNOHANG), 0) << "the watcher ended mid-stream";
      kill(p, SIGKILL);
      waitpid(p, &status, 0);
    }
  }
  std::cout << "vanishing clients: " << turnedAway << " watchers turned away while a killed client's slot was held\n";
  // Both slots are free again (within 10 s), and the limit still holds.
  std::vector<std::unique_ptr<grpc::ClientContext>> ctxs;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::JobEvent>>> readers;
  bool freed = false;
  for (int attempt = 0; attempt < 50 && !freed; ++attempt) {
    // Close the previous attempt's streams properly, so that they do not hold the slots
    // this attempt asks for (a dropped reader is released by the server only later).
    for (auto& c : ctxs) c->TryCancel();
    for (auto& r : readers) (void)r->Finish();
    ctxs.clear();
    readers.clear();
    freed = true;
    for (int c = 0; c < 2 && freed; ++c) {
      ctxs.push_back(std::make_unique<grpc::ClientContext>());
      deadline(*ctxs.back(), 20s);
      v1::WatchJobRequest w;
      w.set_job_id(job.id());
      readers.push_back(s->WatchJob(ctxs.back().get(), w));
      v1::JobEvent ev;
      freed = readers.back()->Read(&ev) && ev.has_job();
    }
    if (!freed) std::this_thread::sleep_for(200ms);
  }
  EXPECT_TRUE(freed) << "stream slots of the killed clients were not released";
  {
    grpc::ClientContext c3;
    deadline(c3, 5s);
    v1::WatchJobRequest w;
    w.set_job_id(job.id());
    auto third = s->WatchJob(&c3, w);
    v1::JobEvent ev;
    EXPECT_FALSE(third->Read(&ev));
    EXPECT_EQ(third->Finish().error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  }
  for (auto& c : ctxs) c->TryCancel();
  for (auto& r : readers) (void)r->Finish();
  v1::Job a, b;
  ASSERT_TRUE(getJob(*s, job.id(), &a).ok());
  for (const auto end = Clock::now() + 60s; b.step() <= a.step() && Clock::now() < end;) {  // a hang guard
    std::this_thread::sleep_for(10ms);
    ASSERT_TRUE(getJob(*s, job.id(), &b).ok());
  }
  EXPECT_EQ(b.state(), v1::JOB_STATE_RUNNING);
  EXPECT_GT(b.step(), a.step()) << "the job stopped progressing";
  grpc::ClientContext cc;
  deadline(cc, 10s);
  v1::CancelJobRequest creq;
  creq.set_job_id(job.id());
  v1::Job after;
  ASSERT_TRUE(s->CancelJob(&cc, creq, &after).ok());
  EXPECT_EQ(waitDone(*s, job.id(), 60s).state(), v1::JOB_STATE_CANCELLED);
  EXPECT_TRUE(server.alive());
  EXPECT_EQ(server.stop(), 0);
}

}  // namespace
}  // namespace gsph::reliability
