// HDF5 round trip of an elastic run: the stress and the continuity density are written, read
// back, and a run restarted from a checkpoint continues bit-identically (physics state + leapfrog).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "../engine_test_support.hpp"
#include "gsph/io/snapshot.hpp"
#include "gsph/scenes/scenes.hpp"

namespace gsph {
namespace {

TEST(PlateRestart, CheckpointRoundTripAndBitIdenticalRestart) {
  const RunSpec spec = testing::smallPlateSpec(0.04, 0.01);
  const auto path = std::filesystem::temp_directory_path() / ("gsph_plate_ckpt_" + std::to_string(::getpid()) + ".h5");
  Simulation<2> a(std::get<SimulationSetup<2>>(buildSetup(spec)));
  for (int n = 0; n < 15; ++n) a.advance();
  io::writeSnapshot<2>(path, a, spec, io::SnapshotKind::Checkpoint, 0);
  const ParticleSet<2> mid = a.particles();
  for (int n = 0; n < 15; ++n) a.advance();

  // Round trip of the elastic fields.
  const io::Dataset S = io::readDataset(path, "stress_deviatoric");
  ASSERT_EQ(S.shape, (std::vector<std::uint64_t>{mid.size(), 2, 2}));
  double maxS = 0;
  for (std::size_t i = 0; i < mid.size(); ++i)
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) {
        EXPECT_EQ(S.values[(i * 2 + r) * 2 + c], mid.S[i](r, c));
        maxS = std::max(maxS, std::abs(mid.S[i](r, c)));
      }
  EXPECT_GT(maxS, 0.0);  // the stress is not trivially zero after 15 steps
  const io::Dataset rho = io::readDataset(path, "density_evolved");
  for (std::size_t i = 0; i < mid.size(); ++i) EXPECT_EQ(rho.values[i], mid.rhoEvolved[i]);

  Simulation<2> b(std::get<SimulationSetup<2>>(io::loadCheckpoint(path, spec)));
  EXPECT_EQ(b.step(), 15);
  for (int n = 0; n < 15; ++n) b.advance();
  ASSERT_EQ(a.time(), b.time());
  const auto &pa = a.particles(), &pb = b.particles();
  for (std::size_t i = 0; i < pa.size(); ++i) {
    ASSERT_EQ(pa.x[i], pb.x[i]) << i;
    ASSERT_EQ(pa.v[i], pb.v[i]) << i;
    ASSERT_EQ(pa.S[i], pb.S[i]) << i;
    ASSERT_EQ(pa.rhoEvolved[i], pb.rhoEvolved[i]) << i;
  }
  std::filesystem::remove(path);
  std::filesystem::path xmf = path;
  std::filesystem::remove(xmf.replace_extension(".xmf"));
}

}  // namespace
}  // namespace gsph
