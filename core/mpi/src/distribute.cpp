// Decomposition, migration and halo of the distributed run (see mpi/distributed_simulation.hpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>

#include "gsph/cpu_time.hpp"
#include "gsph/mpi/distributed_simulation.hpp"
#include "gsph/schemes/scheme_registry.hpp"

namespace gsph::mpi {

namespace {

// Adds the wall and CPU time of its scope to the exchange counters.
struct ExchangeTimer {
  explicit ExchangeTimer(ExchangeCounters& c) : counters(c), wall0(MPI_Wtime()), cpu0(processCpuSeconds()) {}
  ~ExchangeTimer() {
    counters.exchangeWallSeconds += MPI_Wtime() - wall0;
    counters.exchangeCpuSeconds += processCpuSeconds() - cpu0;
  }
  ExchangeTimer(const ExchangeTimer&) = delete;
  ExchangeTimer& operator=(const ExchangeTimer&) = delete;
  ExchangeCounters& counters;
  double wall0, cpu0;
};

// Chained neighbour dependencies of one step on the fields the halo refresh brings: for fluids,
// a particle's force reads its neighbours' density-pass results (rho, grad V, grad grad V, the
// velocity gradient of the second-order states), which read theirs' positions: two cut-offs.
// Solids add the corrected gradient's weights Q_j to the force (three); clamp ghosts add the
// mirrored view, interpolated from the free particles around the mirror point, whose force goes
// back to those particles (four).
// With the per-pass halo (the default for every run), each pass's results of the halo (density
// pass; a solid's rates: L, Q, S, rhoEvolved; a continuity density's rhoEvolved) come from their
// owners between the passes, so a particle's force needs only its neighbours' positions and
// velocities: one cut-off. The clamp ghosts' views and their forces' scatter reach further; a rank
// near them holds the particles around the ghosts and their anchors and evaluates those rows
// itself (clampZoneCells).
template <int D>
int requiredHaloDepth(const SimulationSetup<D>& s, bool perPass) {
  if (perPass) return 1;
  if (s.particles.S.empty()) return 2;
  return s.clampGhosts.empty() ? 3 : 4;
}

}  // namespace

template <int D>
DistributedSimulation<D>::DistributedSimulation(SimulationSetup<D> setup, MPI_Comm comm, DistributedOptions options)
    : comm_(comm), options_(options), setup_(std::move(setup)), time_(setup_.time), step_(setup_.step) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &ranks_);
  if (!(options_.rebuildDisplacement > 0) || options_.rebuildDisplacement > 1)
    throw std::invalid_argument("rebuild displacement must be in (0, 1] cut-offs, got " +
                                std::to_string(options_.rebuildDisplacement));
  ParticleSet<D> all = setup_.particles;  // as Simulation<D>: derived arrays sized, positions wrapped
  all.resizeDerived();
  for (auto& x : all.x) setup_.box.wrap(x);
  resizeLike(shape_, all, 1);
  cutoff_ = cutoffRadius(setup_.scheme.method, setup_.kernel.h, setup_.kernel.kappa);
  lastDt_ = setup_.scheme.reconstructionDt;
  if (options_.haloDepth < 0 || options_.haloDepth > 16)
    throw std::invalid_argument("halo depth must be in [0, 16] cut-offs, got " + std::to_string(options_.haloDepth));
  perPass_ = options_.perPassHalo;
  depth_ = options_.haloDepth > 0 ? options_.haloDepth : requiredHaloDepth(setup_, perPass_);
  // Cells of half a cut-off over the box (open axes: the particles' extent and a margin of the
  // halo reach; particles that leave it are clamped into the edge cells, which stays correct).
  const double reach = depth_ * cutoff_ + 2.0 * options_.rebuildDisplacement * cutoff_;
  Vec<D> lo = Vec<D>::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& x : all.x) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  if (all.x.empty()) lo = hi = Vec<D>::Zero();
  grid_ = makeGrid<D>(setup_.box, lo.array() - reach, hi.array() + reach, 0.5 * cutoff_,
                      std::max<std::size_t>(64, 8 * all.size()));
  for (int k = 0; k < D; ++k) reach_[k] = static_cast<int>(std::ceil(reach / grid_.cell[k]));
  // Every rank starts with a contiguous block of global indices; distribute() sorts them out.
  const std::size_t N = all.size(), first = N * rank_ / ranks_, last = N * (rank_ + 1) / ranks_;
  ParticleSet<D> held;
  resizeLike(held, shape_, last - first);
  std::vector<std::uint64_t> heldGid(last - first);
  std::vector<char> rec;
  for (std::size_t i = first; i < last; ++i) {
    rec.clear();
    appendRecord(all, i, Fields::All, rec);
    readRecord(held, i - first, Fields::All, rec.data());
    heldGid[i - first] = i;
  }
  std::vector<std::uint64_t> count(grid_.count(), 0);  // no lists yet: one per particle
  for (const auto& x : held.x) ++count[grid_.cellOf(x)];
  sumOverRanks(comm_, count);
  distribute(held, heldGid, count);
  evaluateFirst();
  rebalanceByWork();
  maxDivV_ = maxOverRanks(comm_, ownedMaxDivV());
  // Restart state (SimulationSetup): by global index, as Simulation<D> takes it.
  const std::size_t n = p_.size();
  if (setup_.restartAcceleration.size() == N)
    for (std::size_t i = 0; i < n; ++i) p_.a[i] = setup_.restartAcceleration[gid_[i]];
  if (setup_.restartMaxDivV >= 0) maxDivV_ = setup_.restartMaxDivV;
  if (p_.isSolid() && setup_.restartStressRate.size() == N)
    for (std::size_t i = 0; i < n; ++i) p_.dSdt[i] = setup_.restartStressRate[gid_[i]];
  if (p_.evolvesDensity() && setup_.restartDensityRate.size() == N)
    for (std::size_t i = 0; i < n; ++i) p_.drhodt[i] = setup_.restartDensityRate[gid_[i]];
  setup_.restartAcceleration.clear();
  setup_.restartStressRate.clear();
  setup_.restartDensityRate.clear();
}

template <int D>
DistributedSimulation<D>::~DistributedSimulation() = default;

template <int D>
void DistributedSimulation<D>::distribute(const ParticleSet<D>& held, const std::vector<std::uint64_t>& heldGid,
                                          const std::vector<std::uint64_t>& weight) {
  std::optional<ExchangeTimer> timer(std::in_place, counters_);
  owner_ = bisectCells(grid_, weight, ranks_);  // the same weights and bisection on every rank
  const std::vector<int>& owner = owner_;
  // Migration: each particle to the owner of its cell, as (global index, record).
  std::vector<std::vector<char>> out(ranks_);
  for (std::size_t i = 0; i < held.size(); ++i) {
    auto& o = out[owner[grid_.cellOf(held.x[i])]];
    const char* g = reinterpret_cast<const char*>(&heldGid[i]);
    o.insert(o.end(), g, g + sizeof(std::uint64_t));
    appendRecord(held, i, Fields::All, o);
  }
  for (int q = 0; q < ranks_; ++q)
    if (q != rank_) counters_.bytesSent += out[q].size();
  const Received owned = allToAll(comm_, out);
  if (counters_.rebuilds > 0)
    counters_.migrated += (owned.bytes.size() - (owned.offset[rank_ + 1] - owned.offset[rank_])) /
                          (sizeof(std::uint64_t) + recordBytes(shape_, Fields::All));
  // Halo: every owned particle in another rank's halo cells goes to that rank.
  std::vector<std::vector<std::uint8_t>> halo(ranks_);
  for (int q = 0; q < ranks_; ++q) halo[q] = haloCells<D>(grid_, owner, q, reach_);
  if (perPass_ && !setup_.clampGhosts.empty()) {
    const std::vector<std::vector<std::uint8_t>> zone = clampZoneCells(owner, held, heldGid);
    for (int q = 0; q < ranks_; ++q)
      for (std::size_t c = 0; c < zone[q].size(); ++c) halo[q][c] |= zone[q][c];
  }
  const std::size_t stride = sizeof(std::uint64_t) + recordBytes(shape_, Fields::All);
  for (auto& o : out) o.clear();
  for (std::size_t at = 0; at < owned.bytes.size(); at += stride) {
    Vec<D> x;
    std::memcpy(x.data(), owned.bytes.data() + at + sizeof(std::uint64_t), sizeof(double) * D);  // x leads a record
    const std::size_t c = grid_.cellOf(x);
    for (int q = 0; q < ranks_; ++q)
      if (q != rank_ && halo[q][c]) out[q].insert(out[q].end(), owned.bytes.begin() + at, owned.bytes.begin() + at + stride);
  }
  for (int q = 0; q < ranks_; ++q)
    if (q != rank_) counters_.bytesSent += out[q].size();
  const Received ghosts = allToAll(comm_, out);
  assemble(owned, ghosts);
  // The refresh plan: owned particles in each other rank's halo cells, by global index (the
  // order in which that rank keeps them).
  sendIdx_.assign(ranks_, {});
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (owned_[i]) {
      const std::size_t c = grid_.cellOf(p_.x[i]);
      for (int q = 0; q < ranks_; ++q)
        if (q != rank_ && halo[q][c]) sendIdx_[q].push_back(static_cast<std::uint32_t>(i));
    }
  xBuilt_ = p_.x;
  ++counters_.rebuilds;
  counters_.ownedAtRebuilds += ownedCount_;
  counters_.haloAtRebuilds += p_.size() - ownedCount_;
  timer.reset();
  makeEvaluator();
}

template <int D>
void DistributedSimulation<D>::assemble(const Received& owned, const Received& halo) {
  const std::size_t stride = sizeof(std::uint64_t) + recordBytes(shape_, Fields::All);
  struct Entry {
    std::uint64_t gid;
    int source;  // rank that owns it (-1: this rank)
    const char* record;
  };
  std::vector<Entry> entries;
  entries.reserve((owned.bytes.size() + halo.bytes.size()) / stride);
  auto collect = [&](const Received& r, bool mine) {
    for (int q = 0; q < ranks_; ++q)
      for (std::size_t at = r.offset[q]; at < r.offset[q + 1]; at += stride) {
        Entry e{0, mine ? -1 : q, r.bytes.data() + at + sizeof(std::uint64_t)};
        std::memcpy(&e.gid, r.bytes.data() + at, sizeof e.gid);
        entries.push_back(e);
      }
  };
  collect(owned, true);
  collect(halo, false);
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.gid < b.gid; });
  const std::size_t n = entries.size();
  resizeLike(p_, shape_, n);
  gid_.resize(n);
  owned_.assign(n, 0);
  recvSlot_.assign(ranks_, {});
  ownedCount_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0 && entries[i].gid == entries[i - 1].gid)
      throw std::logic_error("distributed run: particle " + std::to_string(entries[i].gid) + " held twice");
    readRecord(p_, i, Fields::All, entries[i].record);
    gid_[i] = entries[i].gid;
    if (entries[i].source < 0) owned_[i] = 1, ++ownedCount_;
    else recvSlot_[entries[i].source].push_back(static_cast<std::uint32_t>(i));
  }
}

template <int D>
void DistributedSimulation<D>::refreshHalo(Fields which, const std::vector<HaloArray>& extra) {
  if (ranks_ == 1) return;
  const ExchangeTimer timer(counters_);
  std::size_t extraBytes = 0;  // the arrays' elements follow each record's fields
  for (const HaloArray& a : extra) extraBytes += a.bytes;
  std::vector<std::vector<char>> out(ranks_);
  for (int q = 0; q < ranks_; ++q)
    for (std::uint32_t i : sendIdx_[q]) {
      appendRecord(p_, i, which, out[q]);
      std::size_t at = out[q].size();
      out[q].resize(at + extraBytes);
      for (const HaloArray& a : extra) {
        std::memcpy(out[q].data() + at, a.data + i * a.bytes, a.bytes);
        at += a.bytes;
      }
    }
  for (int q = 0; q < ranks_; ++q) counters_.bytesSent += out[q].size();
  const Received in = allToAll(comm_, out);
  const std::size_t stride = recordBytes(shape_, which) + extraBytes;
  for (int q = 0; q < ranks_; ++q) {
    if (in.offset[q + 1] - in.offset[q] != stride * recvSlot_[q].size())
      throw std::logic_error("distributed run: halo refresh from rank " + std::to_string(q) + " has the wrong size");
    const char* at = in.bytes.data() + in.offset[q];
    for (std::uint32_t i : recvSlot_[q]) {
      at = readRecord(p_, i, which, at);
      for (const HaloArray& a : extra) {
        std::memcpy(a.data + i * a.bytes, at, a.bytes);
        at += a.bytes;
      }
    }
  }
  ++counters_.refreshes;
}

template <int D>
void DistributedSimulation<D>::refreshSolidRates() {
  if (!perPass_) {
    refreshHalo(Fields::Evolved);
    return;
  }
  const auto outputs = forces_->solidRateOutputs();
  std::vector<HaloArray> extra;
  if (outputs.correction->size() == p_.size()) extra.push_back(HaloArray::of(*outputs.correction));
  if (outputs.logDensityGradient->size() == p_.size()) extra.push_back(HaloArray::of(*outputs.logDensityGradient));
  refreshHalo(Fields::SolidRates, extra);
}

template <int D>
void DistributedSimulation<D>::evaluateFirst() {
  if (!p_.isSolid() || !perPass_) {
    forces_->evaluate(p_);
    return;
  }
  const ForceStats rates = forces_->evaluateSolidRates(p_);
  refreshSolidRates();
  lastStats_ = forces_->evaluateSolidForces(p_);
  lastStats_.pairEvaluations += rates.pairEvaluations;
  lastStats_.gradientOrderDrops = rates.gradientOrderDrops;
}

// The clamp ghosts each rank needs besides its halo (per-pass halo of a solid), as cells added
// to its halo: an owned free particle l reads a ghost g's view v_g where g is within r_c of l (its
// mirror point y_g is then within r_c of l too), and receives the force on the view of every ghost
// whose stencil holds l (|l - y_g| <= 3 h, y_g at 2 d from g, d < r_c for a ghost with free
// neighbours): so every ghost within 2 r_c + 3 h of the rank's cells, plus the rebuild margin 2 delta.
// The rank evaluates those ghosts' rows (their view forces) and their anchors' rows (the stencils
// come from the anchors' neighbour rows, elastic/clamp_ghost_field.cpp) itself, so it holds the
// particles within the halo reach of each such ghost, anchor and mirror point.
template <int D>
std::vector<std::vector<std::uint8_t>> DistributedSimulation<D>::clampZoneCells(
    const std::vector<int>& owner, const ParticleSet<D>& held, const std::vector<std::uint64_t>& heldGid) const {
  const ClampGhosts<D>& cg = setup_.clampGhosts;
  const std::size_t G = cg.ghost.size();
  std::vector<std::pair<std::uint64_t, std::size_t>> slotOf;  // (global index, 2 q) ghosts, (., 2 q + 1) anchors
  slotOf.reserve(2 * G);
  for (std::size_t q = 0; q < G; ++q) slotOf.emplace_back(cg.ghost[q], 2 * q), slotOf.emplace_back(cg.anchor[q], 2 * q + 1);
  std::sort(slotOf.begin(), slotOf.end());
  std::vector<std::uint64_t> cellPlusOne(2 * G, 0);  // of each ghost and anchor, from its holder
  for (std::size_t i = 0; i < held.size(); ++i) {
    auto it = std::lower_bound(slotOf.begin(), slotOf.end(), std::make_pair(heldGid[i], std::size_t{0}));
    for (; it != slotOf.end() && it->first == heldGid[i]; ++it) cellPlusOne[it->second] = grid_.cellOf(held.x[i]) + 1;
  }
  sumOverRanks(comm_, cellPlusOne);
  const double h = setup_.kernel.h;
  const double near = 2.0 * cutoff_ + ClampGhostField<D>::stencilRadius(h) + 2.0 * options_.rebuildDisplacement * cutoff_;
  std::array<int, D> nearReach;
  for (int k = 0; k < D; ++k) nearReach[k] = static_cast<int>(std::ceil(near / grid_.cell[k]));
  std::vector<std::vector<std::uint8_t>> zone(ranks_);
  for (int r = 0; r < ranks_; ++r) {
    const std::vector<std::uint8_t> nearCells = haloCells<D>(grid_, owner, r, nearReach);
    std::vector<int> marked(grid_.count(), -1);  // 0: a needed ghost's, anchor's or mirror point's cell
    bool any = false;
    for (std::size_t q = 0; q < G; ++q) {
      const std::size_t ghostCell = cellPlusOne[2 * q] - 1;
      if (!nearCells[ghostCell]) continue;
      marked[ghostCell] = marked[cellPlusOne[2 * q + 1] - 1] = marked[grid_.cellOf(cg.mirrorPoint[q])] = 0;
      any = true;
    }
    if (any) zone[r] = haloCells<D>(grid_, marked, 0, reach_);
  }
  return zone;
}

template <int D>
bool DistributedSimulation<D>::needsRebuild() const {
  const double limit = options_.rebuildDisplacement * cutoff_, limit2 = limit * limit;
  bool moved = false;
  for (std::size_t i = 0; !moved && i < p_.size(); ++i)
    moved = owned_[i] && setup_.box.minimumImage(p_.x[i] - xBuilt_[i]).squaredNorm() > limit2;
  return anyRank(comm_, moved);
}

template <int D>
void DistributedSimulation<D>::rebuild() {
  rebuild(ownedCellWeights());
}

template <int D>
void DistributedSimulation<D>::rebuild(const std::vector<std::uint64_t>& weight) {
  ParticleSet<D> held;
  resizeLike(held, shape_, ownedCount_);
  std::vector<std::uint64_t> heldGid;
  heldGid.reserve(ownedCount_);
  std::vector<char> rec;
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (owned_[i]) {
      rec.clear();
      appendRecord(p_, i, Fields::All, rec);
      readRecord(held, heldGid.size(), Fields::All, rec.data());
      heldGid.push_back(gid_[i]);
    }
  distribute(held, heldGid, weight);
}

template <int D>
std::vector<std::uint64_t> DistributedSimulation<D>::ownedCellWeights() const {
  const bool byWork = options_.balance == DistributedOptions::Balance::NeighbourEntries;
  const NeighborList<D>& nl = forces_->neighbors();
  const bool listed = byWork && nl.size() == p_.size();
  std::vector<std::uint64_t> weight(grid_.count(), 0);
  for (std::size_t i = 0; i < p_.size(); ++i)
    if (owned_[i]) weight[grid_.cellOf(p_.x[i])] += listed ? 1 + nl.of(i).size() : 1;
  sumOverRanks(comm_, weight);
  return weight;
}

template <int D>
void DistributedSimulation<D>::rebalanceByWork() {
  if (ranks_ == 1 || options_.balance == DistributedOptions::Balance::Particles) return;
  const std::vector<std::uint64_t> weight = ownedCellWeights();  // the same on every rank, so is the decision
  const std::vector<std::uint64_t> now = rankLoads(owner_, weight, ranks_);
  const std::vector<std::uint64_t> balanced = rankLoads(bisectCells(grid_, weight, ranks_), weight, ranks_);
  const double busiestNow = double(*std::max_element(now.begin(), now.end()));
  const double busiestBalanced = double(*std::max_element(balanced.begin(), balanced.end()));
  if (busiestNow <= 1.02 * busiestBalanced) return;
  rebuild(weight);
  evaluateFirst();
}

// A fresh evaluator for the new local set (its neighbour lists and caches are per local index),
// with the clamp ghosts whose ghost and anchor are both here, in their global order.
template <int D>
void DistributedSimulation<D>::makeEvaluator() {
  const SimulationSetup<D>& s = setup_;
  forces_ = std::make_unique<ForceEvaluator<D>>(s.box, s.kernel, s.eos, s.scheme,
                                                s.material ? s.material->shearModulus() : 0.0,
                                                s.velocityGradientCorrection);
  forces_->setTimeStep(lastDt_);
  forces_->setCountedRows(owned_.data());
  auto local = [&](std::uint64_t g) -> std::int64_t {
    const auto it = std::lower_bound(gid_.begin(), gid_.end(), g);
    return it != gid_.end() && *it == g ? it - gid_.begin() : -1;
  };
  ClampGhosts<D> ghosts;
  for (std::size_t q = 0; q < s.clampGhosts.ghost.size(); ++q) {
    const std::int64_t g = local(s.clampGhosts.ghost[q]), a = local(s.clampGhosts.anchor[q]);
    if (g < 0 || a < 0) continue;
    ghosts.ghost.push_back(static_cast<std::uint32_t>(g));
    ghosts.anchor.push_back(static_cast<std::uint32_t>(a));
    ghosts.mirrorPoint.push_back(s.clampGhosts.mirrorPoint[q]);
  }
  // The per-pass halo's rows: the owned ones, and every local ghost and anchor (clampZoneCells).
  neededRows_ = owned_;
  for (std::size_t q = 0; q < ghosts.ghost.size(); ++q) neededRows_[ghosts.ghost[q]] = neededRows_[ghosts.anchor[q]] = 1;
  if (!s.clampGhosts.empty()) forces_->setClampGhosts(std::move(ghosts));
  if (perPass_)
    forces_->setNeededRows(neededRows_.data(), [this](ParticleSet<D>&, std::vector<Mat<D>>* velocityGradient) {
      std::vector<HaloArray> extra;
      if (velocityGradient) extra.push_back(HaloArray::of(*velocityGradient));
      refreshHalo(Fields::DensityPass, extra);
    });
}

template class DistributedSimulation<1>;
template class DistributedSimulation<2>;
template class DistributedSimulation<3>;

}  // namespace gsph::mpi
