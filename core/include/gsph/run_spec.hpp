// A run request in core types: scene and its parameters, scheme and its options, numerics.
// The service converts its protobuf JobSpec into this; validation happens in buildSetup().
#pragma once
#include <string>
#include <vector>

#include "gsph/diagnostics/health_thresholds.hpp"
#include "gsph/parameters.hpp"
#include "gsph/schemes/scheme_options.hpp"

namespace gsph {

struct RunSpec {
  std::string scene = "sound_wave";
  int dimension = 0;  // 0: the scene's default
  ParameterValues sceneParameters;
  Method method = Method::GodunovSPH;
  InterpolationChoice interpolation = InterpolationChoice::Auto;
  InterfacePressure interfacePressure = InterfacePressure::Riemann;
  Reconstruction reconstruction = Reconstruction::First;  // Riemann P* states (docs/equations.md (4.10))
  // false: `reconstruction` is the service's default for an empty scheme.reconstruction (second
  // for Godunov SPH with the Riemann P*), which buildSetup takes back to first for elastic solids.
  bool reconstructionGiven = true;
  bool artificialViscosity = false;
  // Kernel truncation in h; 0: the scene's default (SceneInfo::defaultKappa).
  double kappa = 0.0;
  // C_cfl of the time step (§8); 0: the scene's default (SceneInfo::defaultCfl).
  double cfl = 0.0;
  double tEnd = 1.0;             // end time
  double outputInterval = 0.0;   // 0: only the final state
  bool allowUnstable = false;    // run even if no interpolation is stable for these parameters
  std::string inputFile;         // HDF5 file of the initial_conditions scene (docs/elastic.md)
  // Run health (diagnostics/run_health.hpp): end the run FAILED when an indicator crosses its threshold.
  bool stopOnInstability = false;
  HealthThresholds healthThresholds;
  // Elastic solids: {low, high} of P / (rho Cs^2) the job can meet, in [-0.9, 0.9]; empty: the
  // initial pressures +- c_L max|v(0)| / Cs^2 (docs/solid_stability.md, "auto for solids").
  std::vector<double> pressureRange;
  // MPI ranks the service runs the job on (gsph-mpi-worker under mpirun); the results do not depend
  // on it (docs/scaling.md). The engine itself ignores it.
  int ranks = 1;
};

// Allowed ranges of the numerical fields (documented with the field names used in specs).
struct NumericLimits {
  static constexpr double kappaMin = 2.0, kappaMax = 8.0;
  static constexpr double cflMin = 1e-3, cflMax = 1.0;
  static constexpr double tEndMin = 1e-12, tEndMax = 1e9;
};

}  // namespace gsph
