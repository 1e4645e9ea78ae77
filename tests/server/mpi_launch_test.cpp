// Multi-rank jobs without MPI: the worker's event lines read back exactly, mpirun's report of a
// dead rank turned into the job's message, the ranks field's range, and the refusals of a gsphd
// that cannot start ranks (the runs themselves: tests/mpi/service_ranks.sh).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <limits>

#include "convert.hpp"
#include "gsph/errors.hpp"
#include "mpi_launch.hpp"
#include "mpi_progress.hpp"

namespace gsph::server {
namespace {

TEST(WorkerLines, ProgressReadsBackBitForBit) {
  // 17 significant digits round-trip every double (IEEE 754 binary64), so the values gsphd
  // publishes are the worker's own: values with no short decimal form must come back unchanged.
  ProgressInfo p;
  p.step = 123456789012;
  p.t = 1.0 / 3.0;
  p.tEnd = 0.1;
  p.dt = std::nextafter(1e-5, 1.0);
  p.wallTime = 2.5;
  p.diagnostics.totalMass = 4.9999999999999876;
  p.diagnostics.momentum = {-5.8553527374797815e-4, std::sqrt(2.0), 0.0};
  p.diagnostics.kineticEnergy = std::exp(1.0);
  p.diagnostics.maxAcceleration = 1257.6505490355967;
  p.diagnostics.minDensity = 999.00517862027664;
  p.diagnostics.maxDensity = 1e300;
  p.diagnostics.minPairDistanceOverDx = 5e-324;  // the smallest subnormal
  p.diagnostics.pairEvaluations = 18446744073709551615ull;
  const auto e = parseWorkerLine(progressLine(p));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, WorkerEvent::Kind::Progress);
  const ProgressInfo& q = e->progress;
  EXPECT_EQ(q.step, p.step);
  EXPECT_EQ(q.t, p.t);
  EXPECT_EQ(q.tEnd, p.tEnd);
  EXPECT_EQ(q.dt, p.dt);
  EXPECT_EQ(q.wallTime, p.wallTime);
  EXPECT_EQ(q.diagnostics.totalMass, p.diagnostics.totalMass);
  EXPECT_EQ(q.diagnostics.momentum, p.diagnostics.momentum);
  EXPECT_EQ(q.diagnostics.kineticEnergy, p.diagnostics.kineticEnergy);
  EXPECT_EQ(q.diagnostics.maxAcceleration, p.diagnostics.maxAcceleration);
  EXPECT_EQ(q.diagnostics.minDensity, p.diagnostics.minDensity);
  EXPECT_EQ(q.diagnostics.maxDensity, p.diagnostics.maxDensity);
  EXPECT_EQ(q.diagnostics.minPairDistanceOverDx, p.diagnostics.minPairDistanceOverDx);
  EXPECT_EQ(q.diagnostics.pairEvaluations, p.diagnostics.pairEvaluations);
}

TEST(WorkerLines, SnapshotsCheckpointsAndRanks) {
  auto s = parseWorkerLine(snapshotLine(7, 350, 0.07));
  ASSERT_TRUE(s);
  EXPECT_EQ(s->kind, WorkerEvent::Kind::Snapshot);
  EXPECT_EQ(s->index, 7);
  EXPECT_EQ(s->progress.step, 350);
  EXPECT_EQ(s->progress.t, 0.07);
  auto c = parseWorkerLine(checkpointLine(8, 351, 0.0701));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, WorkerEvent::Kind::Checkpoint);
  EXPECT_EQ(c->index, 8);
  auto r = parseWorkerLine(ranksLine({4242, 4243, 17}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, WorkerEvent::Kind::Ranks);
  EXPECT_EQ(r->pids, (std::vector<long long>{4242, 4243, 17}));
}

TEST(WorkerLines, HealthRoundTripsEveryField) {
  HealthSample h;
  h.step = 1234;
  h.t = 1.1000000000000001;
  h.densityNoise = 0.012345678901234567;
  h.initialDensityNoise = 1.2345e-5;
  h.noiseGrowth = 123.45678901234567;
  h.hasBonds = true;
  h.maxBondStretch = 1.0000000000000002;
  h.minPairDistanceOverDx = std::numeric_limits<double>::infinity();  // no pair within the cut-off
  h.minPressure = -0.49999999999999994;
  h.negativeVolumePairs = 17;
  h.gradientOrderDrops = 18446744073709551615ull;
  const auto e = parseWorkerLine(healthLine(h));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->kind, WorkerEvent::Kind::Health);
  const HealthSample& g = e->health;
  EXPECT_EQ(g.step, h.step);
  EXPECT_EQ(g.t, h.t);
  EXPECT_EQ(g.densityNoise, h.densityNoise);
  EXPECT_EQ(g.initialDensityNoise, h.initialDensityNoise);
  EXPECT_EQ(g.noiseGrowth, h.noiseGrowth);
  EXPECT_EQ(g.hasBonds, h.hasBonds);
  EXPECT_EQ(g.maxBondStretch, h.maxBondStretch);
  EXPECT_EQ(g.minPairDistanceOverDx, h.minPairDistanceOverDx);
  EXPECT_EQ(g.minPressure, h.minPressure);
  EXPECT_EQ(g.negativeVolumePairs, h.negativeVolumePairs);
  EXPECT_EQ(g.gradientOrderDrops, h.gradientOrderDrops);
  h.hasBonds = false;
  EXPECT_FALSE(parseWorkerLine(healthLine(h))->health.hasBonds);
  EXPECT_FALSE(parseWorkerLine("gsph-health step=1 t=0 noise=0.1"));  // fields missing
}

TEST(WorkerLines, OtherLinesAreNoEvents) {
  for (const char* line : {"completed 51 steps to t = 0.0013 on 2 ranks; results in out", "", "gsph-progress",
                           "gsph-progress step=1 t=0.1", "gsph-snapshot index=x step=1 t=0", "gsph-unknown step=1 t=0",
                           "gsph-snapshot index=1 step=1 t"})
    EXPECT_FALSE(parseWorkerLine(line)) << line;
}

TEST(MpirunFailure, NamesTheRankAndTheSignal) {
  // Open MPI 4.1's report of a rank killed with kill -9 (its PID there is 0; the worker's list knows it).
  const std::vector<std::string> lines{
      "--------------------------------------------------------------------------",
      "Primary job  terminated normally, but 1 process returned",
      "mpiexec noticed that process rank 1 with PID 0 on node vm exited on signal 9 (Killed).",
  };
  const int status = 137 << 8;  // exited with 128 + 9
  EXPECT_EQ(mpirunFailure(lines, status, {4242, 4243}),
            "rank 1 (PID 4243 on vm) was killed by signal 9 (Killed); mpirun ended the other ranks");
  EXPECT_EQ(mpirunFailure({"mpirun noticed that process rank 0 with PID 77 on node n1 exited on signal 11 (Segmentation fault)."},
                          status),
            "rank 0 (PID 77 on n1) was killed by signal 11 (Segmentation fault); mpirun ended the other ranks");
}

TEST(MpirunFailure, FallsBackToTheWorkerLineAndTheExitStatus) {
  EXPECT_EQ(mpirunFailure({"gsph-mpi-worker (rank 1): cannot write out/snapshot_000001.h5", "MPI_ABORT was invoked"},
                          1 << 8),
            "mpirun exited with status 1: gsph-mpi-worker (rank 1): cannot write out/snapshot_000001.h5");
  EXPECT_EQ(mpirunFailure({}, SIGKILL), "mpirun was killed by signal 9");
}

TEST(Ranks, RangeIsOneTo256) {
  v1::JobSpec spec;
  spec.set_scene("sound_wave");
  EXPECT_EQ(toRunSpec(spec).ranks, 1);  // unset: one process
  for (unsigned bad : {0u, 257u, 100000u}) {
    spec.set_ranks(bad);
    try {
      toRunSpec(spec);
      ADD_FAILURE() << "ranks " << bad << " accepted";
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(e.field(), "ranks");
      EXPECT_NE(std::string(e.what()).find("allowed range [1, 256]"), std::string::npos) << e.what();
    }
  }
  for (unsigned ok : {1u, 2u, 256u}) {
    spec.set_ranks(ok);
    EXPECT_EQ(toRunSpec(spec).ranks, int(ok));
  }
  spec.set_stop_on_instability(true);  // the run health is sampled on ranks too (mpi_worker.cpp)
  EXPECT_TRUE(toRunSpec(spec).stopOnInstability);
  EXPECT_EQ(toRunSpec(spec).ranks, 256);
}

TEST(Ranks, RefusedWithoutMpiMpirunOrWorker) {
  MpiLaunch l;
  l.builtWithMpi = false;
  EXPECT_EQ(whyNoRanks(l, 1), "");  // one process needs nothing
  EXPECT_NE(whyNoRanks(l, 2).find("built without"), std::string::npos);
  l.builtWithMpi = true;
  l.mpirun = "/nonexistent/mpirun";
  EXPECT_NE(whyNoRanks(l, 2).find("'/nonexistent/mpirun' was not found"), std::string::npos);
  l.mpirun = "sh";  // found in PATH
  l.worker = "/nonexistent/gsph-mpi-worker";
  EXPECT_NE(whyNoRanks(l, 2).find("gsph-mpi-worker"), std::string::npos);
  EXPECT_EQ(findProgram("sh").empty(), false);
  EXPECT_EQ(findProgram("no-such-program-of-gsph"), "");
}

}  // namespace
}  // namespace gsph::server
