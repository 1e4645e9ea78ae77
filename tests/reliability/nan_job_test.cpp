// A job whose physics goes non-finite ends FAILED with the step, the time and the particle, and
// keeps the snapshots written before the failure (all finite). Through gsphd: the initial
// conditions lie in the server's input directory DATA/inputs.
//
// The set-up (2-D, standard SPH, h = 0.1, Cs = 1): two fixed particles A1, A2 of mass m_A at
// (0, -h/2) and (0, h/2) with m_A W(0) = 1.2e308 (their densities, m_A W(0) (1 + e^-1), are
// finite), and a light particle B at (-4h, 0) moving at 10 Cs towards their midpoint. Its
// kinetic energy beats the pressure repulsion (work ~ 2 Cs^2 (r1^2 - r0^2) / h^2 ~ 17.5 Cs^2 per
// unit mass), and its density sum 2 m_A W(|x_B - x_A|) passes DBL_MAX within |x| < 0.02 of the
// midpoint: rho_B = Inf, then P_B / rho_B^2 = NaN, at t ~ 0.038.
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <thread>


#include "gsph/io/snapshot.hpp"
#include "reliability_support.hpp"

namespace gsph::server {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

void writeDataset(hid_t file, const char* name, const std::vector<double>& v, std::vector<hsize_t> dims) {
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr);
  const hid_t ds = H5Dcreate2(file, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  H5Sclose(space);
}

void writeAttr(hid_t file, const char* name, double v) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(file, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  H5Sclose(space);
}

void writeCollision(const fs::path& path) {
  const double h = 0.1, W0 = 1.0 / (M_PI * h * h);  // 2-D Gaussian W(0)
  const double mA = 1.2e308 / W0;
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  writeAttr(f, "dimension", 2);
  writeDataset(f, "position", {0, -h / 2, 0, h / 2, -4 * h, 0}, {3, 2});
  writeDataset(f, "velocity", {0, 0, 0, 0, 10, 0}, {3, 2});
  writeDataset(f, "mass", {mA, mA, h * h}, {3});
  writeDataset(f, "ids", {0, 1, 2}, {3});
  writeDataset(f, "fixed", {1, 1, 0}, {3});
  writeAttr(f, "h", h);
  writeAttr(f, "dx", h);
  writeAttr(f, "cs", 1);
  writeAttr(f, "rho0_eos", 1);
  H5Fclose(f);
}

TEST(NanJobIntegration, NonFinitePhysicsFailsWithStepTimeAndParticle) {
  reliability::TempDir tmp;
  const fs::path data = tmp.path() / "data";
  fs::create_directories(data / "inputs");  // the server's input directory (input_file is relative to it)
  writeCollision(data / "inputs" / "collision.h5");
  reliability::Server server({data, {"--log-level", "warn", "--checkpoint-interval", "0.01"}});
  ASSERT_TRUE(server.start()) << server.log();
  auto stub = reliability::stub(server.target());
  v1::SubmitJobRequest req;
  v1::JobSpec& spec = *req.mutable_spec();
  spec.set_scene("initial_conditions");
  spec.set_input_file("collision.h5");
  spec.mutable_scheme()->set_method("standard");
  spec.mutable_scheme()->set_cfl(0.01);
  spec.mutable_scheme()->set_allow_unstable(true);
  spec.set_t_end(0.2);
  spec.set_output_interval(0.005);
  grpc::ClientContext ctx;
  reliability::deadline(ctx, 20s);
  v1::Job job;
  const grpc::Status st = stub->SubmitJob(&ctx, req, &job);
  ASSERT_TRUE(st.ok()) << st.error_message();
  const v1::Job end = reliability::waitDone(*stub, job.id(), 120s);
  ASSERT_EQ(end.state(), v1::JOB_STATE_FAILED) << v1::JobState_Name(end.state()) << " " << end.message();
  EXPECT_GT(end.failure_step(), 0);
  EXPECT_GT(end.failure_time(), 0);
  EXPECT_NE(end.message().find("step " + std::to_string(end.failure_step())), std::string::npos) << end.message();
  EXPECT_NE(end.message().find("non-finite"), std::string::npos) << end.message();
  // The first non-finite particle in index order: B, or A1 / A2 whose forces come from B's.
  const auto at = end.message().find("(particle ");
  ASSERT_NE(at, std::string::npos) << end.message();
  const int particle = std::stoi(end.message().substr(at + 10));
  EXPECT_TRUE(particle >= 0 && particle <= 2) << end.message();
  // B reaches |x| < 0.02 after about (4h - 0.02) / (10 Cs) = 0.038 (less the braking).
  EXPECT_GT(end.failure_time(), 0.03);
  EXPECT_LT(end.failure_time(), 0.06);
  // The snapshots before the failure are kept, all finite, all earlier than the failure.
  int kept = 0;
  double last = -1;
  for (const std::string& f : end.result_files()) {
    if (fs::path(f).extension() != ".h5") continue;
    const fs::path p = data / "jobs" / job.id() / f;
    const io::SnapshotHeader hdr = io::readHeader(p);
    EXPECT_LT(hdr.time, end.failure_time()) << f;
    EXPECT_LT(hdr.step, end.failure_step()) << f;
    last = std::max(last, hdr.time);
    for (const char* name : {"position", "velocity", "density"})
      for (double x : io::readDataset(p, name).values) ASSERT_TRUE(std::isfinite(x)) << f << " " << name;
    ++kept;
  }
  EXPECT_GE(kept, 3) << "snapshots before the failure";
  // The last one is at most one output interval before the failure.
  EXPECT_GT(last, end.failure_time() - spec.output_interval() - 1e-12);
  EXPECT_TRUE(server.alive());
  EXPECT_EQ(server.stop(), 0);
  std::cout << "NaN job: " << end.message() << "; failure_step " << end.failure_step() << ", failure_time "
            << end.failure_time() << ", " << kept << " snapshots kept, last at t = " << last << "\n";
}

}  // namespace
}  // namespace gsph::server
