// Full-pivoting LU of a small fixed-size matrix that gives the bits of Eigen 3.4's
// FullPivLU<Matrix<double, N, N>> (LU/FullPivLU.h) for rank(), rcond() and inverse(): each step
// mirrors the Eigen code it names, with its operations in the same order, as the compiled
// SSE2 build performs them (tests/core/elastic/fixed_full_piv_lu_test.cpp checks this bit for
// bit, for finite entries). Sizes 2 to 8 only: there the triangular solves of Eigen are one
// panel (EIGEN_TUNE_TRIANGULAR_PANEL_WIDTH = 8) and need no matrix-vector product.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "gsph/eigen.hpp"

namespace gsph {

template <int N>
class FixedFullPivLU {
  static_assert(N >= 2 && N <= 8, "FixedFullPivLU mirrors Eigen's single-panel solves only");

 public:
  using Matrix = Eigen::Matrix<double, N, N>;

  // FullPivLU::computeInPlace.
  explicit FixedFullPivLU(const Matrix& A) : lu_(A) {
    double colSum[N];
    for (int c = 0; c < N; ++c) {
      double a[N];
      for (int r = 0; r < N; ++r) a[r] = std::abs(lu_(r, c));
      colSum[c] = packetSum(a);
    }
    l1Norm_ = colSum[0];
    for (int c = 1; c < N; ++c) l1Norm_ = std::max(l1Norm_, colSum[c]);

    int rowTransposition[N], colTransposition[N];
    for (int k = 0; k < N; ++k) {
      // maxCoeff visitor over the bottom-right corner: column-major, first strict maximum
      double biggest = std::abs(lu_(k, k));
      int pivotRow = k, pivotCol = k;
      for (int c = k; c < N; ++c)
        for (int r = (c == k ? k + 1 : k); r < N; ++r)
          if (std::abs(lu_(r, c)) > biggest) {
            biggest = std::abs(lu_(r, c));
            pivotRow = r;
            pivotCol = c;
          }
      if (biggest == 0.0) {
        nonzeroPivots_ = k;
        for (int i = k; i < N; ++i) rowTransposition[i] = colTransposition[i] = i;
        break;
      }
      if (biggest > maxPivot_) maxPivot_ = biggest;
      rowTransposition[k] = pivotRow;
      colTransposition[k] = pivotCol;
      if (pivotRow != k) lu_.row(k).swap(lu_.row(pivotRow));
      if (pivotCol != k) lu_.col(k).swap(lu_.col(pivotCol));
      for (int r = k + 1; r < N; ++r) lu_(r, k) /= lu_(k, k);
      for (int c = k + 1; c < N; ++c)
        for (int r = k + 1; r < N; ++r) lu_(r, c) -= lu_(r, k) * lu_(k, c);
    }
    for (int i = 0; i < N; ++i) p_[i] = q_[i] = i;
    for (int k = N - 1; k >= 0; --k) std::swap(p_[k], p_[rowTransposition[k]]);
    for (int k = 0; k < N; ++k) std::swap(q_[k], q_[colTransposition[k]]);
  }

  // FullPivLU::rank with the default threshold.
  int rank() const {
    const double threshold = std::abs(maxPivot_) * (std::numeric_limits<double>::epsilon() * double(N));
    int result = 0;
    for (int i = 0; i < nonzeroPivots_; ++i) result += (std::abs(lu_(i, i)) > threshold);
    return result;
  }

  // rcond_estimate_helper and rcond_invmatrix_L1_norm_estimate (Core/ConditionEstimator.h).
  // Only for rank() == N.
  double rcond() const {
    if (l1Norm_ == 0.0) return 0.0;
    // The right-hand sides known before the ascent, solved together: its start ones / N,
    // Higham's alternating vector, and the unit vectors e_j it may move to.
    double known[N + 2][N];
    double alternatingSign = 1.0;
    for (int i = 0; i < N; ++i) {
      known[0][i] = 1.0 / double(N);
      known[1][i] = alternatingSign * (1.0 + (double(i) / double(N - 1)));
      alternatingSign = -alternatingSign;
      for (int j = 0; j < N; ++j) known[2 + j][i] = i == j ? 1.0 : 0.0;
    }
    solve(known);
    double v[N], signs[N], oldSigns[N];
    std::copy(known[0], known[0] + N, v);
    double lowerBound = l1Norm(v);
    double oldLowerBound = lowerBound;
    int maxIndex = -1, oldMaxIndex = -1;
    for (int k = 0; k < 4; ++k) {
      for (int i = 0; i < N; ++i) signs[i] = v[i] < 0.0 ? -1.0 : 1.0;
      if (k > 0 && std::equal(signs, signs + N, oldSigns)) break;
      std::copy(signs, signs + N, v);
      solveTransposed(v);
      maxIndex = 0;
      for (int i = 1; i < N; ++i)
        if (std::abs(v[i]) > std::abs(v[maxIndex])) maxIndex = i;
      if (maxIndex == oldMaxIndex) break;
      std::copy(known[2 + maxIndex], known[2 + maxIndex] + N, v);
      lowerBound = l1Norm(v);
      if (lowerBound <= oldLowerBound) break;
      std::copy(signs, signs + N, oldSigns);
      oldMaxIndex = maxIndex;
      oldLowerBound = lowerBound;
    }
    const double alternateLowerBound = (2.0 * l1Norm(known[1])) / (3.0 * double(N));
    const double inverseNorm = std::max(lowerBound, alternateLowerBound);
    return inverseNorm == 0.0 ? 0.0 : (1.0 / inverseNorm) / l1Norm_;
  }

  // FullPivLU::inverse: _solve_impl against the identity, whose two triangular solves are
  // triangular_solve_matrix (products/TriangularSolverMatrix.h) with one kc block. Only for
  // rank() == N.
  Matrix inverse() const {
    Matrix X = Matrix::Zero();
    for (int i = 0; i < N; ++i) X(p_[i], i) = 1.0;
    // unit lower L: panels from the top
    for (int k1 = 0; k1 < N; k1 += kSmallPanelWidth) {
      const int width = std::min(N - k1, kSmallPanelWidth);
      for (int i = k1; i < k1 + width; ++i)
        for (int j = 0; j < N; ++j)
          for (int r = i + 1; r < k1 + width; ++r) X(r, j) -= X(i, j) * lu_(r, i);
      for (int r = k1 + width; r < N; ++r)
        for (int j = 0; j < N; ++j) X(r, j) -= panelProduct(r, k1, width, X, j);
    }
    // upper U: panels from the bottom, the pivot applied as its reciprocal
    for (int k1 = 0; k1 < N; k1 += kSmallPanelWidth) {
      const int width = std::min(N - k1, kSmallPanelWidth);
      const int start = N - k1 - width;
      for (int i = N - k1 - 1; i >= start; --i) {
        const double reciprocal = 1.0 / lu_(i, i);
        for (int j = 0; j < N; ++j) {
          X(i, j) *= reciprocal;
          for (int r = start; r < i; ++r) X(r, j) -= X(i, j) * lu_(r, i);
        }
      }
      for (int r = 0; r < start; ++r)
        for (int j = 0; j < N; ++j) X(r, j) -= panelProduct(r, start, width, X, j);
    }
    Matrix inv;
    for (int i = 0; i < N; ++i) inv.row(q_[i]) = X.row(i);
    return inv;
  }

 private:
  // triangular_solve_matrix's SmallPanelWidth, max(mr, nr) of gebp_traits<double, double>
  // without FMA: 4.
  static constexpr int kSmallPanelWidth = 4;

  // The fixed-size sum of Eigen's unrolled vectorised redux (Core/Redux.h): 2-wide packets
  // summed as a halving tree, the packet's two lanes, then the odd last element.
  static double packetSum(const double* x) {
    constexpr int packets = N / 2;
    double lane0, lane1;
    packetTree(x, 0, packets, lane0, lane1);
    double sum = lane0 + lane1;
    if (N % 2) sum = sum + x[N - 1];
    return sum;
  }
  static void packetTree(const double* x, int start, int length, double& lane0, double& lane1) {
    if (length == 1) {
      lane0 = x[2 * start];
      lane1 = x[2 * start + 1];
      return;
    }
    const int half = length / 2;
    double a0, a1, b0, b1;
    packetTree(x, start, half, a0, a1);
    packetTree(x, start + half, length - half, b0, b1);
    lane0 = a0 + b0;
    lane1 = a1 + b1;
  }
  static double l1Norm(const double* v) {
    double a[N];
    for (int i = 0; i < N; ++i) a[i] = std::abs(v[i]);
    return packetSum(a);
  }

  // The dynamic-size vectorised redux of a dot product of n terms (Redux.h, aligned start 0):
  // two packet accumulators over pairs of packets, a last whole packet, the lanes, the odd term.
  static double dynamicDot(const double* a, const double* b, int n) {
    if (n < 2) return a[0] * b[0];
    double s0 = a[0] * b[0], s1 = a[1] * b[1];
    if (n >= 4) {
      double t0 = a[2] * b[2], t1 = a[3] * b[3];
      const int end2 = (n / 4) * 4;
      for (int i = 4; i < end2; i += 4) {
        s0 = s0 + a[i] * b[i];
        s1 = s1 + a[i + 1] * b[i + 1];
        t0 = t0 + a[i + 2] * b[i + 2];
        t1 = t1 + a[i + 3] * b[i + 3];
      }
      s0 = s0 + t0;
      s1 = s1 + t1;
      if ((n / 2) * 2 > end2) {
        s0 = s0 + a[end2] * b[end2];
        s1 = s1 + a[end2 + 1] * b[end2 + 1];
      }
    }
    double sum = s0 + s1;
    if (n % 2) sum = sum + a[n - 1] * b[n - 1];
    return sum;
  }

  // gebp_kernel's accumulation of one row of a panel times one column of X, in depth order.
  double panelProduct(int row, int start, int width, const Matrix& X, int col) const {
    double acc = 0.0;
    for (int d = start; d < start + width; ++d) acc = acc + lu_(row, d) * X(d, col);
    return acc;
  }

  // FullPivLU::_solve_impl for M vectors, each with the operations of triangular_solve_vector,
  // column-major (products/TriangularSolverVector.h), which skips zero entries; the vectors are
  // independent, so solving them side by side changes no bit.
  template <int M>
  void solve(double (&rhs)[M][N]) const {
    double c[M][N];
    for (int m = 0; m < M; ++m)
      for (int i = 0; i < N; ++i) c[m][p_[i]] = rhs[m][i];
    for (int i = 0; i < N; ++i)
      for (int m = 0; m < M; ++m) {
        const double x = c[m][i];
        for (int s = i + 1; s < N; ++s) c[m][s] = x != 0.0 ? c[m][s] - x * lu_(s, i) : c[m][s];
      }
    for (int i = N - 1; i >= 0; --i)
      for (int m = 0; m < M; ++m) {
        const bool nonzero = c[m][i] != 0.0;
        const double x = nonzero ? c[m][i] / lu_(i, i) : c[m][i];
        c[m][i] = x;
        for (int s = 0; s < i; ++s) c[m][s] = nonzero ? c[m][s] - x * lu_(s, i) : c[m][s];
      }
    for (int m = 0; m < M; ++m)
      for (int i = 0; i < N; ++i) rhs[m][q_[i]] = c[m][i];
  }

  // FullPivLU::_solve_impl_transposed for a vector; triangular_solve_vector, row-major.
  void solveTransposed(double* b) const {
    double c[N];
    for (int i = 0; i < N; ++i) c[i] = b[q_[i]];
    for (int i = 0; i < N; ++i) {
      if (i > 0) c[i] -= dynamicDot(lu_.data() + N * i, c, i);
      if (c[i] != 0.0) c[i] /= lu_(i, i);
    }
    for (int i = N - 2; i >= 0; --i) c[i] -= dynamicDot(lu_.data() + N * i + i + 1, c + i + 1, N - 1 - i);
    for (int i = 0; i < N; ++i) b[i] = c[p_[i]];
  }

  Matrix lu_;
  double l1Norm_ = 0.0;
  double maxPivot_ = 0.0;
  int nonzeroPivots_ = N;
  int p_[N], q_[N];
};

}  // namespace gsph
