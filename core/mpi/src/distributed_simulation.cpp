// The distributed time loop (see mpi/distributed_simulation.hpp): Simulation<D>::advance and
// ::run with the halo exchanges between the steps' parts (docs/equations.md §8).
#include "gsph/mpi/distributed_simulation.hpp"

#include "gsph/output_times.hpp"
#include "gsph/cpu_time.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>

namespace gsph::mpi {


template <int D>
double DistributedSimulation<D>::stableTimeStep() const {
  const double h = setup_.kernel.h;
  const double c = setup_.signalSpeed > 0 ? setup_.signalSpeed : setup_.eos.Cs;
  return setup_.cfl * h / (c + h * maxDivV_);  // §8, with max|div v| over all ranks
}

template <int D>
double DistributedSimulation<D>::ownedMaxDivV() const {
  double m = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (owned_[i]) m = std::max(m, std::abs(p_.divV[i]));
  return m;
}

// The step of Simulation<D>::advance on the owned particles; the halo follows its owners.
template <int D>
double DistributedSimulation<D>::advance(double maxDt) {
  const double wall0 = MPI_Wtime(), exchange0 = counters_.exchangeWallSeconds;
  const double dt = std::min(stableTimeStep(), maxDt);
  lastDt_ = dt;
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!owned_[i] || p_.isFixed(i)) continue;
    p_.v[i] += (0.5 * dt) * p_.a[i];  // kick
    p_.x[i] += dt * p_.v[i];          // drift
    setup_.box.wrap(p_.x[i]);
  }
  if (needsRebuild()) rebuild();
  else refreshHalo(Fields::Motion);
  forces_->setTimeStep(dt);  // (4.10)
  auto timed = [&](auto&& evaluation) {  // CPU time of the passes alone, without the exchanges in them
    const double cpu0 = processCpuSeconds(), exchange0 = counters_.exchangeCpuSeconds;
    evaluation();
    counters_.evaluationCpuSeconds += processCpuSeconds() - cpu0 - (counters_.exchangeCpuSeconds - exchange0);
  };
  auto advanceRates = [&] {  // S and rhoEvolved as coordinates (Simulation<D>::advance)
    for (std::size_t i = 0; i < p_.S.size(); ++i) p_.S[i] += dt * p_.dSdt[i];
    for (std::size_t i = 0; i < p_.rhoEvolved.size(); ++i) p_.rhoEvolved[i] += dt * p_.drhodt[i];
  };
  if (p_.isSolid()) {
    ForceStats rates;
    timed([&] { rates = forces_->evaluateSolidRates(p_); });
    maxDivV_ = maxOverRanks(comm_, ownedMaxDivV());
    advanceRates();
    refreshSolidRates();
    timed([&] { lastStats_ = forces_->evaluateSolidForces(p_); });
    lastStats_.pairEvaluations += rates.pairEvaluations;
    lastStats_.gradientOrderDrops = rates.gradientOrderDrops;  // of the owned rows (setCountedRows)
  } else {
    if (p_.evolvesDensity()) {
      timed([&] { forces_->evaluate(p_); });
      advanceRates();
      refreshHalo(Fields::Evolved);
    }
    timed([&] { lastStats_ = forces_->evaluate(p_); });
    maxDivV_ = maxOverRanks(comm_, ownedMaxDivV());
  }
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (owned_[i] && !p_.isFixed(i)) p_.v[i] += (0.5 * dt) * p_.a[i];  // kick
  time_ += dt;
  ++step_;
  counters_.stepWallSeconds += MPI_Wtime() - wall0;
  counters_.stepExchangeWallSeconds += counters_.exchangeWallSeconds - exchange0;
  return dt;
}

template <int D>
std::uint64_t DistributedSimulation<D>::firstNonFiniteGid() const {
  std::uint64_t bad = std::numeric_limits<std::uint64_t>::max();
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (owned_[i] && (!p_.x[i].allFinite() || !p_.v[i].allFinite() || !std::isfinite(p_.rho[i]) || !p_.a[i].allFinite()))
      bad = std::min(bad, gid_[i]);
  return minOverRanks(comm_, bad);
}

template <int D>
RunOutcome DistributedSimulation<D>::run(double tEnd, double outputInterval, const Callback& onOutput,
                                         const Callback& onStep) {
  auto nextOutput = [&](double t) { return nextOutputTime(t, outputInterval, tEnd); };  // as Simulation<D>::run
  const double eps = 1e-12 * std::max(1.0, tEnd);
  double target = nextOutput(time_);
  while (time_ < tEnd - eps) {
    advance(target - time_);
    if (target - time_ <= eps) time_ = target;
    if (const std::uint64_t bad = firstNonFiniteGid(); bad != std::numeric_limits<std::uint64_t>::max()) {
      const auto& ids = setup_.particles.id;
      return {RunStatus::Failed, "non-finite particle state", step_, time_,
              ids.empty() ? std::int64_t(bad) : ids[bad]};
    }
    if (time_ >= target - eps) {
      if (onOutput && !onOutput(*this)) return {RunStatus::Stopped, "stopped after an output", step_, time_, -1};
      target = nextOutput(time_);
    }
    if (onStep && !onStep(*this)) return {RunStatus::Stopped, "stop requested", step_, time_, -1};
  }
  return {RunStatus::Completed, "", step_, time_, -1};
}

template <int D>
Diagnostics DistributedSimulation<D>::diagnostics() const {
  // Sums: mass, momentum (3), kinetic energy, pair evaluations; maxima: |a|, -rho_min, rho_max,
  // -min |x_ij| (Simulation<D>::diagnostics on the owned particles, then over the ranks).
  double sums[6] = {0, 0, 0, 0, 0, double(lastStats_.pairEvaluations)};
  double maxima[4] = {0, -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                      -lastStats_.minPairDistance};
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!owned_[i]) continue;
    sums[0] += p_.m[i];
    for (int k = 0; k < D; ++k) sums[1 + k] += p_.m[i] * p_.v[i][k];
    sums[4] += 0.5 * p_.m[i] * p_.v[i].squaredNorm();
    maxima[0] = std::max(maxima[0], p_.a[i].norm());
    maxima[1] = std::max(maxima[1], -p_.rho[i]);
    maxima[2] = std::max(maxima[2], p_.rho[i]);
  }
  MPI_Allreduce(MPI_IN_PLACE, sums, 6, MPI_DOUBLE, MPI_SUM, comm_);
  MPI_Allreduce(MPI_IN_PLACE, maxima, 4, MPI_DOUBLE, MPI_MAX, comm_);
  Diagnostics d;
  d.totalMass = sums[0];
  d.momentum = {sums[1], sums[2], sums[3]};
  d.kineticEnergy = sums[4];
  d.pairEvaluations = static_cast<std::uint64_t>(sums[5]);
  d.maxAcceleration = maxima[0];
  d.minDensity = -maxima[1];
  d.maxDensity = maxima[2];
  d.minPairDistanceOverDx = -maxima[3] / setup_.dx;
  return d;
}

template <int D>
ParticleSet<D> DistributedSimulation<D>::gather() const {
  std::vector<char> mine;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (owned_[i]) {
      const char* g = reinterpret_cast<const char*>(&gid_[i]);
      mine.insert(mine.end(), g, g + sizeof(std::uint64_t));
      appendRecord(p_, i, Fields::All, mine);
    }
  const Received r = gatherToRoot(comm_, mine);
  if (rank_ != 0) return ParticleSet<D>{};
  return unpackRecords(r, 0, setup_.particles.size());
}

// The (global index, record) pairs of r as the particles [first, first + count) by global index.
template <int D>
ParticleSet<D> DistributedSimulation<D>::unpackRecords(const Received& r, std::uint64_t first,
                                                       std::uint64_t count) const {
  const std::size_t stride = sizeof(std::uint64_t) + recordBytes(shape_, Fields::All);
  if (r.bytes.size() != count * stride)
    throw std::logic_error("distributed run: rank " + std::to_string(rank_) + " received " +
                           std::to_string(r.bytes.size() / stride) + " particles, not " + std::to_string(count));
  ParticleSet<D> set;
  resizeLike(set, shape_, count);
  for (std::size_t at = 0; at < r.bytes.size(); at += stride) {
    std::uint64_t g = 0;
    std::memcpy(&g, r.bytes.data() + at, sizeof g);
    readRecord(set, g - first, Fields::All, r.bytes.data() + at + sizeof g);
  }
  return set;
}

// Rank r's block of global indices: [N r / R, N (r + 1) / R).
template <int D>
std::uint64_t DistributedSimulation<D>::blockStart(int r) const {
  const std::uint64_t N = setup_.particles.size();
  return static_cast<std::uint64_t>((static_cast<unsigned __int128>(N) * static_cast<unsigned>(r)) /
                                    static_cast<unsigned>(ranks_));
}

template <int D>
ParticleSet<D> DistributedSimulation<D>::gatherBlock() const {
  std::vector<std::vector<char>> out(static_cast<std::size_t>(ranks_));
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (!owned_[i]) continue;
    // The block holding gid_[i]: the largest q with blockStart(q) <= gid (from an estimate).
    int q = static_cast<int>((static_cast<unsigned __int128>(gid_[i]) * static_cast<unsigned>(ranks_)) /
                             std::max<std::uint64_t>(setup_.particles.size(), 1));
    while (q + 1 < ranks_ && blockStart(q + 1) <= gid_[i]) ++q;
    while (q > 0 && blockStart(q) > gid_[i]) --q;
    const char* g = reinterpret_cast<const char*>(&gid_[i]);
    out[q].insert(out[q].end(), g, g + sizeof(std::uint64_t));
    appendRecord(p_, i, Fields::All, out[q]);
  }
  return unpackRecords(allToAll(comm_, out), blockStart(rank_), blockStart(rank_ + 1) - blockStart(rank_));
}

template <int D>
HealthFallbacks DistributedSimulation<D>::healthFallbacks() const {
  HealthFallbacks f;
  f.negativeVolumePairs = sumOverRanks(comm_, forces_->negativeVolumePairs(p_, owned_.data()));
  f.gradientOrderDrops = sumOverRanks(comm_, lastStats_.gradientOrderDrops);
  return f;
}

#define GSPH_INSTANTIATE(D)                                                                        \
  template double DistributedSimulation<D>::stableTimeStep() const;                                \
  template double DistributedSimulation<D>::ownedMaxDivV() const;                                  \
  template std::uint64_t DistributedSimulation<D>::firstNonFiniteGid() const;                      \
  template double DistributedSimulation<D>::advance(double);                                       \
  template RunOutcome DistributedSimulation<D>::run(double, double, const DistributedSimulation<D>::Callback&, \
                                                    const DistributedSimulation<D>::Callback&);                  \
  template Diagnostics DistributedSimulation<D>::diagnostics() const;                              \
  template ParticleSet<D> DistributedSimulation<D>::gather() const;                                \
  template std::uint64_t DistributedSimulation<D>::blockStart(int) const;                          \
  template ParticleSet<D> DistributedSimulation<D>::gatherBlock() const;                           \
  template HealthFallbacks DistributedSimulation<D>::healthFallbacks() const;
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph::mpi
