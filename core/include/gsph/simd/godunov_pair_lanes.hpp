// The Godunov pair state (P*, V2_ij, F_ij; docs/equations.md §3-§4) for a batch of pairs at once,
// in SIMD lanes chosen at run time (Google Highway: AVX-512, AVX2, SSE4, SSSE3 or the portable
// scalar path of any x86-64, core/src/simd/godunov_pair_lanes.cpp). Every lane performs the operations of the
// scalar pair functions (schemes/pair_forces.hpp) in their order, IEEE add, mul, div and sqrt
// without contraction into FMA, the kernel's exp as portableExp forms it (kernel/portable_exp.hpp)
// and expm1 beyond its Taylor range from the same libm call, so each value
// is bit for bit the scalar one on every instruction set: the batch changes speed, not results.
// Covered: Riemann or mean P*, linear, cubic or quintic V (per sign of P*, with the safeguard);
// with second-order Riemann states (4.10) the gather forms each side's slopes along the pair axis
// (logDensitySlope, velocitySlope) and the lanes reconstruct the states as
// reconstructedRiemannStates does (s*, the limiter, first order in strong compression).
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "gsph/schemes/scheme_options.hpp"

namespace gsph {

// Pairs per batch: a multiple of every target's lane count.
inline constexpr std::size_t kPairLanes = 64;

// Inputs per pair (a, b) with x_ab = x_a - x_b, structure of arrays; a is the "right" state i of
// godunovPairState (left = b). Components beyond the dimension are unused.
struct GodunovPairLanes {
  alignas(64) double x[3][kPairLanes];      // x_ab
  alignas(64) double va[3][kPairLanes];     // v_a
  alignas(64) double vb[3][kPairLanes];
  alignas(64) double gradVa[3][kPairLanes]; // grad V_a (cubic)
  alignas(64) double gradVb[3][kPairLanes];
  alignas(64) double r2[kPairLanes];        // |x_ab|^2 as the scalar pass computed it
  alignas(64) double rhoA[kPairLanes], rhoB[kPairLanes], Pa[kPairLanes], Pb[kPairLanes];
  alignas(64) double logRhoA[kPairLanes], logRhoB[kPairLanes], Va[kPairLanes], Vb[kPairLanes];
  // e.(grad grad V) e of each side (quintic only; the gather forms them as the scalar code does).
  alignas(64) double d2Va[kPairLanes], d2Vb[kPairLanes];
  // Second-order states only: each side's slopes d ln rho / ds and d u / ds along e = x_ab / |x_ab|
  // (inputs), and the reconstructed ln rho and u = v . e, left = b, right = a (formed by the lanes).
  alignas(64) double dyA[kPairLanes], dyB[kPairLanes], duA[kPairLanes], duB[kPairLanes];
  alignas(64) double yL[kPairLanes], uL[kPairLanes], yR[kPairLanes], uR[kPairLanes];
  // Outputs: P*, V2_ij(h) and F_ij of grad_a W(x_ab, sqrt2 h) = F_ij x_ab.
  alignas(64) double Pstar[kPairLanes], V2[kPairLanes], F[kPairLanes];
};

// The constants of the batch, from the pass's kernel, EoS and scheme.
struct GodunovPairConstants {
  int dimension = 1;
  double h = 1;                // smoothing length of V2_ij(h)
  double invH2Sqrt2 = 1;       // 1 / (sqrt2 h)^2 of W(., sqrt2 h)
  double cutoff2Sqrt2 = 0;     // its cut-off radius squared
  double normSqrt2 = 1;        // its normalisation
  double Cs = 1, rho0 = 1;
  bool riemann = true;         // Riemann P* (else the mean)
  bool secondOrder = false;    // Riemann P* from the reconstructed states yL, uL, yR, uR
  double reconstructionDt = 0; // the time-centring's dt (second_centred), else 0
  Interpolation positive = Interpolation::Linear, nonPositive = Interpolation::Linear;
  bool safeguard = false;
  bool quintic() const { return positive == Interpolation::Quintic || nonPositive == Interpolation::Quintic; }
};

// Whether the batch covers the scheme's pair state (else the caller keeps the scalar path).
bool godunovPairLanesCover(const SchemeOptions& o);

// Fills Pstar, V2, F of lanes [0, n) (n <= kPairLanes; lanes beyond n are padded internally).
void computeGodunovPairLanes(GodunovPairLanes& lanes, std::size_t n, const GodunovPairConstants& c);

// The instruction set the dispatcher chose ("AVX3", "AVX2", "SSE4", "SSSE3", "EMU128", ...).
std::string simdTargetName();
// Restricts the dispatcher to the portable baseline path (as on a CPU with SSE2 only) or lifts
// the restriction: for tests and for `gsphd --simd baseline`. Affects the whole process.
void restrictSimdToBaseline(bool baselineOnly);
// The instruction sets compiled in and supported by this CPU (Highway target bits), and the
// dispatcher restricted to one of them (0: all supported); for tests comparing every path.
std::vector<std::int64_t> supportedSimdTargets();
void restrictSimdTo(std::int64_t target);
std::string simdTargetName(std::int64_t target);

}  // namespace gsph
