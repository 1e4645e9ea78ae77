// One run across the ranks of an MPI communicator, bit-identical to Simulation<D> on one process
// (docs/scaling.md). Each rank owns the particles in its cells of a recursive bisection of a
// cell grid (mpi/cell_decomposition.hpp) and holds, besides them, a halo: every particle within
// depth x cut-off (plus twice the rebuild displacement) of an owned one. Local particles are kept
// in the order of their global index (their index in the single-process set), so the engine's
// per-particle sums, which run over each neighbour list in index order with pair terms taken
// lower index first, run over the same neighbours in the same order as on one process. The halo
// is deep enough that the owned particles' rho, grad V, ... of every pass come out exact from a
// plain ForceEvaluator on the local set; the halo state is refreshed from its owners after the
// drift and after S and rhoEvolved advance. When a particle has moved more than the rebuild
// displacement, the cells are re-balanced, particles migrate to their cells' owners and the halo
// is rebuilt.
#pragma once
#include <mpi.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "gsph/mpi/cell_decomposition.hpp"
#include "gsph/mpi/exchange.hpp"
#include "gsph/mpi/particle_records.hpp"
#include "gsph/diagnostics/run_health.hpp"
#include "gsph/simulation.hpp"

namespace gsph::mpi {

struct DistributedOptions {
  // Displacement (in units of the cut-off) after which particles migrate and the halo is rebuilt.
  double rebuildDisplacement = 0.1;
  // Cut-offs of halo around the owned particles; 0: what the scheme's passes need (docs/scaling.md).
  // Less gives wrong owned results near the cuts, which the tests use to show they can fail.
  int haloDepth = 0;
  // The passes work on the owned rows only and the results of each pass for the halo come from
  // their owners between the passes, so the halo is one cut-off deep (docs/scaling.md, "Per-pass
  // halo"). false: the deep halo, every pass on every local particle.
  bool perPassHalo = true;
  // What the bisection balances (docs/scaling.md, "Load balance"): the work of each particle,
  // counted as its neighbour-list entries of the last evaluation plus one (the first
  // decomposition, before any list, counts particles and is redone after the first evaluation
  // where that lowers the busiest rank's work by more than 2 %), or the particle count alone.
  enum class Balance { NeighbourEntries, Particles };
  Balance balance = Balance::NeighbourEntries;
};

// What the exchanges cost, summed over the run on this rank.
struct ExchangeCounters {
  std::uint64_t rebuilds = 0;         // decompositions (the first included)
  std::uint64_t migrated = 0;         // particles that changed owner at rebuilds (not the first)
  std::uint64_t ownedAtRebuilds = 0;  // owned particles, summed over rebuilds
  std::uint64_t haloAtRebuilds = 0;   // halo particles, summed over rebuilds
  std::uint64_t refreshes = 0;        // halo refreshes
  std::uint64_t bytesSent = 0;        // to other ranks, all exchanges but the output gather
  double evaluationCpuSeconds = 0;    // CPU time of this process in the force evaluations
  double exchangeWallSeconds = 0;     // wall time in the halo exchanges (refreshes and rebuilds)
  double exchangeCpuSeconds = 0;      // CPU time of this process in them (MPI progress included)
  double stepWallSeconds = 0;         // wall time of the steps (advance), exchanges and reductions included
  double stepExchangeWallSeconds = 0; // the part of it in the halo exchanges
};

template <int D>
class DistributedSimulation {
 public:
  // Collective. Every rank passes the same setup (buildSetup of the same spec).
  DistributedSimulation(SimulationSetup<D> setup, MPI_Comm comm, DistributedOptions options = {});
  ~DistributedSimulation();

  // One KDK step (collective), as Simulation<D>::advance; returns dt.
  double advance(double maxDt);
  // Run to tEnd landing on the output times, as Simulation<D>::run; onOutput is called on every
  // rank at each output time and may stop the run (returns false: RunStatus::Stopped). onStep is
  // called on every rank after each step (after its output, if any); it may make collective calls
  // and stop the run the same way, but every rank must return the same answer.
  using Callback = std::function<bool(const DistributedSimulation&)>;
  RunOutcome run(double tEnd, double outputInterval, const Callback& onOutput, const Callback& onStep = {});

  // Collective: the per-step diagnostics of Simulation<D>::diagnostics over all ranks' owned
  // particles (sums in another order than on one process: equal to round-off, not bit for bit);
  // pair evaluations are those of every rank's last acceleration pass, halo pairs included.
  Diagnostics diagnostics() const;

  // Collective: the particles of all ranks by global index at rank 0 (an empty set elsewhere).
  ParticleSet<D> gather() const;
  // Collective: rank r's block of the particles by global index, rows [blockStart(r),
  // blockStart(r + 1)) (about N / R on each rank): the rows each rank writes of a parallel file.
  ParticleSet<D> gatherBlock() const;
  std::uint64_t blockStart(int r) const;
  // One particle with the run's fields (which fields a snapshot holds).
  const ParticleSet<D>& shape() const { return shape_; }

  // Collective: the Godunov pairs of the last evaluation whose spline V went negative, each pair
  // counted by the owner of its lower-index particle, and the solid particles of the last rates
  // pass whose gradient correction fell below its order, each by its owner, summed over the
  // ranks (the single-process counts exactly).
  HealthFallbacks healthFallbacks() const;

  double time() const { return time_; }
  std::int64_t step() const { return step_; }
  double maxDivV() const { return maxDivV_; }
  double lastDt() const { return lastDt_; }  // of the last step (0 before the first)
  double stableTimeStep() const;
  const SimulationSetup<D>& setup() const { return setup_; }
  MPI_Comm communicator() const { return comm_; }
  int rank() const { return rank_; }
  int ranks() const { return ranks_; }
  std::size_t ownedCount() const { return ownedCount_; }
  std::size_t haloCount() const { return p_.size() - ownedCount_; }
  const ExchangeCounters& counters() const { return counters_; }
  // Pair evaluations of this rank's last step (its halo pairs included).
  std::uint64_t lastPairEvaluations() const { return lastStats_.pairEvaluations; }
  // Halo cells around the owned ones along each axis, and the cut-off depth they cover.
  const std::array<int, D>& haloReach() const { return reach_; }
  int haloDepth() const { return depth_; }
  bool perPassHalo() const { return perPass_; }

 private:
  // weight: the bisection's weight of every cell, summed over the ranks.
  void distribute(const ParticleSet<D>& held, const std::vector<std::uint64_t>& heldGid,
                  const std::vector<std::uint64_t>& weight);
  void assemble(const Received& owned, const Received& halo);
  ParticleSet<D> unpackRecords(const Received& r, std::uint64_t first, std::uint64_t count) const;
  // A per-particle array outside the ParticleSet (held by the evaluator) that a refresh carries.
  struct HaloArray {
    char* data;         // element i at data + i * bytes
    std::size_t bytes;  // per element
    template <class T>
    static HaloArray of(std::vector<T>& v) {
      return {reinterpret_cast<char*>(v.data()), sizeof(T)};
    }
  };
  // The halo's fields `which` from their owners, and the arrays `extra` (the velocity gradient of
  // second-order fluid states; a solid's Q_i and grad ln rho).
  void refreshHalo(Fields which, const std::vector<HaloArray>& extra = {});
  // The solid rates' outputs of the halo after S and rhoEvolved advance (per-pass halo).
  void refreshSolidRates();
  // Both solid halves with the refresh between them, at a set-up (Simulation<D>'s first evaluate).
  void evaluateFirst();
  // Per rank, the cells it holds besides its halo for the clamp ghosts near it (per-pass halo of
  // a solid; docs/scaling.md); empty for a rank far from them. Collective.
  std::vector<std::vector<std::uint8_t>> clampZoneCells(const std::vector<int>& owner, const ParticleSet<D>& held,
                                                         const std::vector<std::uint64_t>& heldGid) const;
  bool needsRebuild() const;
  void rebuild();
  void rebuild(const std::vector<std::uint64_t>& weight);
  // Collective: every cell's weight from the owned particles, each its neighbour-list entries plus
  // one (or one: Balance::Particles, or before any list), summed over the ranks.
  std::vector<std::uint64_t> ownedCellWeights() const;
  // Collective: after the first evaluation, the decomposition by the particles' measured work
  // where it lowers the busiest rank's work by more than 2 % (DistributedOptions::balance).
  void rebalanceByWork();
  void makeEvaluator();
  double ownedMaxDivV() const;
  std::uint64_t firstNonFiniteGid() const;  // over all ranks; UINT64_MAX if none

  MPI_Comm comm_;
  int rank_ = 0, ranks_ = 1;
  DistributedOptions options_;
  SimulationSetup<D> setup_;
  ParticleSet<D> shape_;  // one particle: which fields the run uses
  ParticleSet<D> p_;      // owned and halo particles, by global index
  std::vector<std::uint64_t> gid_;
  std::vector<std::uint8_t> owned_;
  std::vector<std::uint8_t> neededRows_;  // per-pass halo: owned, and the clamp ghosts and anchors
  std::size_t ownedCount_ = 0;
  std::vector<Vec<D>> xBuilt_;  // positions at the last rebuild (owned particles; others unused)
  DecompositionGrid<D> grid_;
  std::vector<int> owner_;  // rank of every cell, of the last decomposition
  std::array<int, D> reach_{};
  int depth_ = 2;
  bool perPass_ = false;
  std::vector<std::vector<std::uint32_t>> sendIdx_, recvSlot_;  // halo refresh plan, per rank
  std::unique_ptr<ForceEvaluator<D>> forces_;
  double cutoff_ = 0, lastDt_ = 0;
  ForceStats lastStats_;  // of this rank's last acceleration pass (diagnostics)
  double time_ = 0, maxDivV_ = 0;
  std::int64_t step_ = 0;
  ExchangeCounters counters_;
};

}  // namespace gsph::mpi
