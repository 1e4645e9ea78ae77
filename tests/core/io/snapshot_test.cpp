// HDF5 snapshots and checkpoints: the file holds the simulation's state; a run restarted from a
// checkpoint ends bit-identical to the uninterrupted run (fluid and elastic solid).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <stop_token>

#include "gsph/engine.hpp"
#include "gsph/io/snapshot.hpp"
#include "io_test_support.hpp"

namespace gsph {
namespace {

using testing::TempDir;

RunSpec soundWave(double tEnd) {
  RunSpec s;
  s.scene = "sound_wave";
  s.sceneParameters = {{"n", 64}};
  s.tEnd = tEnd;
  return s;
}

RunSpec plate2d(double tEnd) {
  RunSpec s;
  s.scene = "plate";
  s.dimension = 2;
  s.sceneParameters = {{"n_thickness", 4}};
  s.tEnd = tEnd;
  return s;
}

TEST(Snapshot, DatasetsHoldTheParticleState) {
  TempDir dir;
  const RunSpec spec = soundWave(0.01);
  Engine e = Engine::fromSpec(spec);
  e.visit([&](auto& s) { s.run(spec.tEnd, 0, {}, {}); });
  const auto path = dir.path() / "s.h5";
  io::writeSnapshot(path, e, spec, io::SnapshotKind::Snapshot, 3);
  const io::SnapshotHeader h = io::readHeader(path);
  EXPECT_EQ(h.dimension, 1);
  EXPECT_EQ(h.particleCount, 64);
  EXPECT_EQ(h.snapshotIndex, 3);
  EXPECT_EQ(h.step, e.step());
  EXPECT_EQ(h.time, e.time());
  e.visit([&](const auto& s) {
    const auto& p = s.particles();
    const io::Dataset x = io::readDataset(path, "position"), rho = io::readDataset(path, "density"),
                      ids = io::readDataset(path, "ids"), m = io::readDataset(path, "mass");
    ASSERT_EQ(x.shape, (std::vector<std::uint64_t>{64, 1}));
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_EQ(x.values[i], p.x[i][0]);
      EXPECT_EQ(rho.values[i], p.rho[i]);
      EXPECT_EQ(m.values[i], p.m[i]);
      EXPECT_EQ(ids.values[i], double(p.id[i]));
    }
  });
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "s.xmf"));
  const auto names = io::datasetNames(path);
  for (const char* n : {"position", "velocity", "density", "pressure", "mass", "h", "ids", "fixed"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  EXPECT_EQ(std::find(names.begin(), names.end(), "acceleration"), names.end());  // checkpoints only
}

TEST(Snapshot, EqualStatesGiveEqualFiles) {
  TempDir dir;
  const RunSpec spec = soundWave(0.01);
  Engine e = Engine::fromSpec(spec);
  io::writeSnapshot(dir.path() / "a.h5", e, spec, io::SnapshotKind::Snapshot, 0);
  io::writeSnapshot(dir.path() / "b.h5", e, spec, io::SnapshotKind::Snapshot, 0);
  EXPECT_EQ(testing::readBytes(dir.path() / "a.h5"), testing::readBytes(dir.path() / "b.h5"));
}

// Runs spec to tEnd; with stopAfter > 0 the run is stopped after that many steps (as a server
// shutdown does), checkpointed, rebuilt from the file and continued.
template <int D>
ParticleSet<D> runThrough(const RunSpec& spec, std::int64_t stopAfter, const std::filesystem::path& ckpt) {
  auto particles = [](const Engine& e) {
    return e.visit([](const auto& s) -> ParticleSet<D> {
      if constexpr (std::is_same_v<std::decay_t<decltype(s.particles())>, ParticleSet<D>>) return s.particles();
      else return {};
    });
  };
  Engine e = Engine::fromSpec(spec);
  if (stopAfter <= 0) {
    e.visit([&](auto& s) { s.run(spec.tEnd, 0, {}, {}); });
    return particles(e);
  }
  std::stop_source stop;
  e.visit([&](auto& s) {
    using S = std::decay_t<decltype(s)>;
    decltype(std::declval<S>().run(0, 0, {}, {})) outcome{};
    Observer<std::decay_t<decltype(s.particles().x[0])>::RowsAtCompileTime> obs;
    obs.onStep = [&](const StepReport& r) {
      if (r.step == stopAfter) stop.request_stop();
    };
    outcome = s.run(spec.tEnd, 0, stop.get_token(), obs);
    EXPECT_EQ(outcome.status, RunStatus::Stopped);
  });
  EXPECT_EQ(e.step(), stopAfter);
  io::writeSnapshot(ckpt, e, spec, io::SnapshotKind::Checkpoint, 0);
  Engine resumed(io::loadCheckpoint(ckpt, spec));
  EXPECT_EQ(resumed.step(), e.step());
  EXPECT_EQ(resumed.time(), e.time());
  resumed.visit([&](auto& s) { s.run(spec.tEnd, 0, {}, {}); });
  EXPECT_GT(resumed.step(), stopAfter);
  return particles(resumed);
}

template <class V>
void expectBitEqual(const std::vector<V>& a, const std::vector<V>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_EQ(std::memcmp(&a[i], &b[i], sizeof(V)), 0) << what << "[" << i << "]";
}

TEST(Checkpoint, FluidRestartIsBitIdentical) {
  TempDir dir;
  const RunSpec spec = soundWave(0.2);
  const ParticleSet<1> straight = runThrough<1>(spec, 0, {});
  const ParticleSet<1> restarted = runThrough<1>(spec, 25, dir.path() / "c.h5");
  ASSERT_EQ(straight.size(), 64u);
  expectBitEqual(straight.x, restarted.x, "x");
  expectBitEqual(straight.v, restarted.v, "v");
  expectBitEqual(straight.rho, restarted.rho, "rho");
}

TEST(Checkpoint, ElasticRestartIsBitIdentical) {
  TempDir dir;
  const RunSpec spec = plate2d(2e-3);
  const ParticleSet<2> straight = runThrough<2>(spec, 0, {});
  const ParticleSet<2> restarted = runThrough<2>(spec, 10, dir.path() / "c.h5");
  ASSERT_FALSE(straight.S.empty());
  expectBitEqual(straight.x, restarted.x, "x");
  expectBitEqual(straight.v, restarted.v, "v");
  expectBitEqual(straight.S, restarted.S, "S");
  expectBitEqual(straight.rhoEvolved, restarted.rhoEvolved, "rhoEvolved");
  const auto names = io::datasetNames(dir.path() / "c.h5");
  for (const char* n : {"stress_deviatoric", "density_evolved", "stress_rate", "density_rate", "acceleration"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

TEST(Checkpoint, RejectsAFileOfAnotherSpec) {
  TempDir dir;
  const RunSpec spec = soundWave(0.01);
  Engine e = Engine::fromSpec(spec);
  io::writeSnapshot(dir.path() / "c.h5", e, spec, io::SnapshotKind::Checkpoint, 0);
  RunSpec other = spec;
  other.sceneParameters["n"] = 80;
  EXPECT_THROW(io::loadCheckpoint(dir.path() / "c.h5", other), std::runtime_error);
  io::writeSnapshot(dir.path() / "s.h5", e, spec, io::SnapshotKind::Snapshot, 0);
  EXPECT_THROW(io::loadCheckpoint(dir.path() / "s.h5", spec), std::runtime_error);  // not a checkpoint
}

// gsphd writes its jobs' files from several threads: the HDF5 it is built with (gsph_core's, the
// serial libhdf5-dev) must serialise them (the parallel HDF5 of the MPI worker does not).
TEST(Snapshot, TheCoreHdf5IsThreadSafe) { EXPECT_TRUE(io::hdf5IsThreadSafe()); }

}  // namespace
}  // namespace gsph
