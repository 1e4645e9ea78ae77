// Load: concurrent clients, each on its own connection, submit jobs (some retried with the same
// request id), watch them, poll them, cancel some, list and fetch, against one gsphd on
// 127.0.0.1. Pass: no lost or duplicated job, every job ends in the state that matches what
// was done to it, watch streams are ordered and end with the final state, the server stays up
// and its peak memory stays under a bound. Prints p50 / p99 latency per RPC and peak RSS.
#include <atomic>
#include <cmath>
#include <iostream>
#include <set>

#include "reliability_support.hpp"

namespace gsph::reliability {
namespace {

struct Submitted {
  std::string requestId;
  bool cancelled = false;
  v1::JobState stateAtCancel = v1::JOB_STATE_UNSPECIFIED;  // the state CancelJob returned
  bool watched = false;
  v1::JobState watchedFinal = v1::JOB_STATE_UNSPECIFIED;
};

struct LoadResult {
  std::size_t submissions = 0, jobs = 0;
  long peakRssKb = 0;
  double seconds = 0;
};

// Streams the job to its end; checks order and returns the final state seen. The stream starts
// with the job's state, or, for a job that had already ended when the watch began, with its
// newest progress (and final frame) right before the final state, its only state and last
// event (docs/service.md, WatchJob).
v1::JobState watchToEnd(v1::Gsph::Stub& s, const std::string& id, Latencies& lat, std::string* error) {
  grpc::ClientContext ctx;
  deadline(ctx, 300s);
  v1::WatchJobRequest req;
  req.set_job_id(id);
  const auto t0 = Clock::now();
  auto reader = s.WatchJob(&ctx, req);
  v1::JobEvent ev;
  std::uint64_t lastSeq = 0;
  bool first = true, lastWasState = false;
  int beforeFirstState = 0, states = 0;
  v1::JobState last = v1::JOB_STATE_UNSPECIFIED;
  while (reader->Read(&ev)) {
    if (first) {
      lat.add("WatchJob", msSince(t0));  // time to the first event
      first = false;
    } else if (ev.seq() <= lastSeq) {
      *error = "watch events of " + id + " out of order";
    }
    lastSeq = ev.seq();
    if (ev.has_job()) last = ev.job().state(), ++states;
    if (states == 0) ++beforeFirstState;
    lastWasState = ev.has_job();
  }
  if (beforeFirstState > 0 && !(states == 1 && lastWasState && isTerminal(last)))
    *error = "watch of " + id + " does not start with the job state, nor is it an ended job's progress and final state";
  const grpc::Status st = reader->Finish();
  if (!st.ok()) *error = "watch of " + id + " ended with " + st.error_message();
  if (!isTerminal(last)) *error = "watch of " + id + " closed before the job ended";
  return last;
}

LoadResult runLoad(int clients, int submissions, long memoryLimitKb) {
  TempDir tmp;
  Server server({tmp.path() / "data",
                 {"--workers", "2", "--threads-per-job", "1", "--queue-limit", std::to_string(submissions + 16),
                  "--checkpoint-interval", "0", "--progress-period", "0.02", "--log-level", "warn"}});
  EXPECT_TRUE(server.start()) << server.log();
  LoadResult res;
  if (!server.alive()) return res;

  std::atomic<bool> sampling{true};
  std::atomic<long> peakRss{0};
  std::thread sampler([&] {
    while (sampling) {
      peakRss = std::max(peakRss.load(), server.memoryKb().first);
      std::this_thread::sleep_for(50ms);
    }
  });

  Latencies lat;
  std::mutex mu;
  std::map<std::string, Submitted> jobs;  // by job id
  std::vector<std::string> errors;
  std::atomic<int> next{0};
  std::atomic<int> fetched{0};
  const auto t0 = Clock::now();
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      auto s = stub(server.target(), c + 1);
      std::mt19937 rng(1000 + c);
      auto fail = [&](const std::string& e) {
        std::lock_guard l(mu);
        errors.push_back(e);
      };
      for (int k; (k = next++) < submissions;) {
        v1::SubmitJobRequest req;
        const bool longJob = rng() % 10 == 0;
        *req.mutable_spec() = longJob ? soundSpec(400, 1.0, 0.25, k) : soundSpec(32 + rng() % 64, 0.05 + 0.01 * (rng() % 10), 0, k);
        req.set_request_id("load-" + std::to_string(k));
        v1::Job job;
        for (int attempt = 0; attempt < (rng() % 10 == 0 ? 2 : 1); ++attempt) {  // some retries
          grpc::ClientContext ctx;
          deadline(ctx, 20s);
          const auto ts = Clock::now();
          v1::Job got;
          const grpc::Status st = s->SubmitJob(&ctx, req, &got);
          lat.add("SubmitJob", msSince(ts));
          if (!st.ok()) {
            fail("SubmitJob " + req.request_id() + ": " + st.error_message());
            break;
          }
          if (attempt > 0 && got.id() != job.id()) fail("retry of " + req.request_id() + " created a second job");
          job = got;
        }
        if (job.id().empty()) continue;
        {
          std::lock_guard l(mu);
          if (jobs.count(job.id())) fail("job id " + job.id() + " returned for two request ids");
          jobs[job.id()].requestId = req.request_id();
        }
        const unsigned action = longJob && rng() % 2 ? 4 : rng() % 10;  // long jobs: often cancelled while running
        if (action < 4) {  // watch to the end
          std::string err;
          const v1::JobState last = watchToEnd(*s, job.id(), lat, &err);
          if (!err.empty()) fail(err);
          std::lock_guard l(mu);
          jobs[job.id()].watched = true;
          jobs[job.id()].watchedFinal = last;
        } else if (action < 6) {  // cancel after a short while
          std::this_thread::sleep_for(std::chrono::milliseconds(longJob ? 50 + rng() % 300 : rng() % 30));
          grpc::ClientContext ctx;
          deadline(ctx, 20s);
          v1::CancelJobRequest creq;
          creq.set_job_id(job.id());
          v1::Job after;
          const auto ts = Clock::now();
          const grpc::Status st = s->CancelJob(&ctx, creq, &after);
          lat.add("CancelJob", msSince(ts));
          if (!st.ok()) fail("CancelJob " + job.id() + ": " + st.error_message());
          std::lock_guard l(mu);
          jobs[job.id()].cancelled = true;
          jobs[job.id()].stateAtCancel = after.state();
        } else if (action < 9) {  // poll
          for (int i = 0; i < 2000; ++i) {
            v1::Job j;
            const auto ts = Clock::now();
            const grpc::Status st = getJob(*s, job.id(), &j);
            lat.add("GetJob", msSince(ts));
            if (!st.ok()) {
              fail("GetJob " + job.id() + ": " + st.error_message());
              break;
            }
            if (isTerminal(j.state())) {
              if (j.state() == v1::JOB_STATE_SUCCEEDED && fetched++ < 20) {  // fetch a few results
                grpc::ClientContext ctx;
                deadline(ctx, 30s);
                v1::FetchResultRequest freq;
                freq.set_job_id(job.id());
                const auto tf = Clock::now();
                auto reader = s->FetchResult(&ctx, freq);
                v1::ResultChunk chunk;
                std::uint64_t bytes = 0, expected = 0;
                while (reader->Read(&chunk)) {
                  bytes += chunk.data().size();
                  if (chunk.last()) expected += chunk.file_size();
                }
                const grpc::Status fs = reader->Finish();
                lat.add("FetchResult", msSince(tf));
                if (!fs.ok() || bytes != expected || bytes == 0) fail("FetchResult " + job.id() + " incomplete");
              }
              break;
            }
            std::this_thread::sleep_for(5ms);
          }
        }
        if (rng() % 5 == 0) {  // a page of the job list
          grpc::ClientContext ctx;
          deadline(ctx, 20s);
          v1::ListJobsRequest lreq;
          lreq.set_page_size(20);
          v1::ListJobsResponse resp;
          const auto ts = Clock::now();
          const grpc::Status st = s->ListJobs(&ctx, lreq, &resp);
          lat.add("ListJobs", msSince(ts));
          if (!st.ok()) fail("ListJobs: " + st.error_message());
        }
      }
    });
  }
  for (auto& t : threads) t.join();

  // Every job ends; the list holds each submitted job exactly once.
  auto s = stub(server.target(), 0);
  std::map<std::string, v1::Job> final;
  for (const auto& [id, sub] : jobs) final[id] = waitDone(*s, id, 300s);
  res.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  grpc::Status listStatus;
  const std::vector<v1::Job> listed = listAll(*s, &listStatus);
  EXPECT_TRUE(listStatus.ok()) << listStatus.error_message();
  std::multiset<std::string> listedIds;
  for (const auto& j : listed) listedIds.insert(j.id());
  std::set<std::string> requestIds;
  for (const auto& [id, sub] : jobs) {
    requestIds.insert(sub.requestId);
    EXPECT_EQ(listedIds.count(id), 1u) << id << " listed " << listedIds.count(id) << " times";
    const v1::Job& j = final[id];
    if (!isTerminal(j.state())) {
      ADD_FAILURE() << id << " did not end";
      continue;
    }
    if (sub.watched) {
      EXPECT_EQ(sub.watchedFinal, j.state()) << id << ": watch ended with another state";
    }
    if (!sub.cancelled) {
      EXPECT_EQ(j.state(), v1::JOB_STATE_SUCCEEDED) << id << ": " << j.message();
    } else if (sub.stateAtCancel == v1::JOB_STATE_CANCELLED || sub.stateAtCancel == v1::JOB_STATE_QUEUED) {
      EXPECT_EQ(j.state(), v1::JOB_STATE_CANCELLED) << id;  // cancelled while queued: at once
    } else if (sub.stateAtCancel == v1::JOB_STATE_RUNNING) {
      // Within one step: cancelled, or it had already taken its last step.
      EXPECT_TRUE(j.state() == v1::JOB_STATE_CANCELLED || (j.state() == v1::JOB_STATE_SUCCEEDED && j.t() == j.t_end()))
          << id << " " << v1::JobState_Name(j.state());
    } else {
      EXPECT_EQ(j.state(), sub.stateAtCancel) << id << ": cancel of an ended job changed it";
    }
    if (j.state() == v1::JOB_STATE_SUCCEEDED) {
      EXPECT_EQ(j.t(), j.t_end()) << id;
    }
  }
  EXPECT_EQ(listed.size(), jobs.size()) << "jobs listed vs jobs submitted";
  EXPECT_EQ(requestIds.size(), jobs.size());
  for (const auto& e : errors) ADD_FAILURE() << e;
  EXPECT_TRUE(server.alive()) << "the server died under load:\n" << server.log();

  sampling = false;
  sampler.join();
  const auto [rss, hwm] = server.memoryKb();
  res.peakRssKb = std::max(peakRss.load(), hwm);
  res.submissions = static_cast<std::size_t>(submissions);
  res.jobs = jobs.size();
  EXPECT_LT(res.peakRssKb, memoryLimitKb) << "peak RSS of the server";
  std::cout << "load: " << clients << " clients, " << submissions << " submissions, " << jobs.size() << " jobs, "
            << res.seconds << " s; server RSS now " << rss << " kB, peak " << res.peakRssKb << " kB\n"
            << lat.table();
  const long cancels = std::count_if(jobs.begin(), jobs.end(), [](const auto& p) { return p.second.cancelled; });
  const long cancelledRunning = std::count_if(jobs.begin(), jobs.end(), [&](const auto& p) {
    return p.second.cancelled && final[p.first].state() == v1::JOB_STATE_CANCELLED &&
           p.second.stateAtCancel == v1::JOB_STATE_RUNNING;
  });
  std::cout << "cancels: " << cancels << " (" << cancelledRunning << " while running)\n";
  EXPECT_EQ(server.stop(), 0) << server.log();
  return res;
}

// CI size: 20 clients, 120 submissions.
TEST(LoadIntegration, ConcurrentClientsLoseNothing) {
  runLoad(static_cast<int>(envOr("GSPH_LOAD_CLIENTS", 20)), static_cast<int>(envOr("GSPH_LOAD_CI_SUBMISSIONS", 120)),
          512 * 1024);
}

// Full size: 20 clients (GSPH_LOAD_CLIENTS), 500 submissions (GSPH_LOAD_SUBMISSIONS).
TEST(LoadSlow, FiveHundredSubmissions) {
  runLoad(static_cast<int>(envOr("GSPH_LOAD_CLIENTS", 20)), static_cast<int>(envOr("GSPH_LOAD_SUBMISSIONS", 500)),
          512 * 1024);
}

}  // namespace
}  // namespace gsph::reliability
