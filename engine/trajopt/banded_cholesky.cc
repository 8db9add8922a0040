#include "engine/trajopt/banded_cholesky.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace automoma::trajopt {

void BlockBandedMatrix::Resize(int num_blocks, int block_size, int bandwidth) {
  assert(num_blocks >= 0 && block_size >= 0 && bandwidth >= 0);
  num_blocks_ = num_blocks;
  block_size_ = block_size;
  bandwidth_ = bandwidth;
  data_.resize(static_cast<size_t>(num_blocks) * (bandwidth + 1) * block_size * block_size);
  SetZero();
}

void BlockBandedMatrix::SetZero() { std::fill(data_.begin(), data_.end(), 0.0); }

double BlockBandedMatrix::operator()(int r, int c) const {
  if (r < c) std::swap(r, c);
  const int n = block_size_;
  const int bi = r / n, bj = c / n;
  const int k = bi - bj;
  if (k > bandwidth_) return 0.0;
  return block(bi, k)[(r % n) + (c % n) * n];
}

void BlockBandedMatrix::Multiply(const double* x, double* y) const {
  const int n = block_size_;
  std::fill(y, y + dim(), 0.0);
  for (int i = 0; i < num_blocks_; ++i) {
    for (int k = 0; k <= bandwidth_ && k <= i; ++k) {
      const int j = i - k;
      const double* a = block(i, k);
      // y_i += A_ij x_j
      for (int c = 0; c < n; ++c) {
        const double xc = x[j * n + c];
        for (int r = 0; r < n; ++r) y[i * n + r] += a[r + c * n] * xc;
      }
      if (k == 0) continue;
      // y_j += A_ijᵀ x_i
      for (int c = 0; c < n; ++c) {
        double s = 0.0;
        for (int r = 0; r < n; ++r) s += a[r + c * n] * x[i * n + r];
        y[j * n + c] += s;
      }
    }
  }
}

Eigen::MatrixXd BlockBandedMatrix::ToDense() const {
  Eigen::MatrixXd A(dim(), dim());
  for (int r = 0; r < dim(); ++r) {
    for (int c = 0; c < dim(); ++c) A(r, c) = (*this)(r, c);
  }
  return A;
}

Eigen::MatrixXd BlockBandedMatrix::LowerToDense() const {
  const int n = block_size_;
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(dim(), dim());
  for (int i = 0; i < num_blocks_; ++i) {
    for (int k = 0; k <= bandwidth_ && k <= i; ++k) {
      L.block(i * n, (i - k) * n, n, n) = Block(i, k);
    }
  }
  return L.triangularView<Eigen::Lower>();
}

void BlockBandedMatrix::HoldVariable(int v) {
  const int n = block_size_;
  const int bi = v / n, r = v % n;
  for (int k = 0; k <= bandwidth_ && k <= bi; ++k) {
    double* a = block(bi, k);
    for (int c = 0; c < n; ++c) a[r + c * n] = 0.0;
  }
  double* d = block(bi, 0);
  for (int rr = 0; rr < n; ++rr) d[rr + r * n] = 0.0;
  d[r + r * n] = 1.0;
  for (int k = 1; k <= bandwidth_ && bi + k < num_blocks_; ++k) {
    double* a = block(bi + k, k);
    for (int rr = 0; rr < n; ++rr) a[rr + r * n] = 0.0;
  }
}

bool DenseCholesky(double* a, int n) {
  for (int j = 0; j < n; ++j) {
    double d = a[j + j * n];
    for (int k = 0; k < j; ++k) d -= a[j + k * n] * a[j + k * n];
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double ljj = std::sqrt(d);
    a[j + j * n] = ljj;
    const double inv = 1.0 / ljj;
    for (int i = j + 1; i < n; ++i) {
      double s = a[i + j * n];
      for (int k = 0; k < j; ++k) s -= a[i + k * n] * a[j + k * n];
      a[i + j * n] = s * inv;
    }
    for (int i = 0; i < j; ++i) a[i + j * n] = 0.0;  // upper triangle
  }
  return true;
}

namespace {

// c −= a · bᵀ (all n × n column-major).
void SubtractABt(const double* a, const double* b, double* c, int n) {
  for (int k = 0; k < n; ++k) {
    for (int col = 0; col < n; ++col) {
      const double bk = b[col + k * n];
      if (bk == 0.0) continue;
      const double* ak = a + k * n;
      double* cc = c + col * n;
      for (int r = 0; r < n; ++r) cc[r] -= ak[r] * bk;
    }
  }
}

// x ← x · L⁻ᵀ for lower-triangular L (row-wise forward substitution).
void RightSolveLowerTransposed(const double* L, double* x, int n) {
  for (int m = 0; m < n; ++m) {
    const double inv = 1.0 / L[m + m * n];
    for (int r = 0; r < n; ++r) {
      double s = x[r + m * n];
      for (int c = 0; c < m; ++c) s -= x[r + c * n] * L[m + c * n];
      x[r + m * n] = s * inv;
    }
  }
}

}  // namespace

bool BandedCholeskyFactor(BlockBandedMatrix& A) {
  const int N = A.num_blocks(), n = A.block_size(), B = A.bandwidth();
  for (int i = 0; i < N; ++i) {
    const int first = std::max(0, i - B);
    for (int j = first; j < i; ++j) {
      double* lij = A.block(i, i - j);
      for (int l = first; l < j; ++l) SubtractABt(A.block(i, i - l), A.block(j, j - l), lij, n);
      RightSolveLowerTransposed(A.block(j, 0), lij, n);
    }
    double* aii = A.block(i, 0);
    for (int l = first; l < i; ++l) SubtractABt(A.block(i, i - l), A.block(i, i - l), aii, n);
    if (!DenseCholesky(aii, n)) return false;
  }
  return true;
}

void BandedCholeskySolve(const BlockBandedMatrix& L, double* b) {
  const int N = L.num_blocks(), n = L.block_size(), B = L.bandwidth();
  // Forward: L y = b.
  for (int i = 0; i < N; ++i) {
    double* bi = b + i * n;
    for (int j = std::max(0, i - B); j < i; ++j) {
      const double* lij = L.block(i, i - j);
      const double* yj = b + j * n;
      for (int c = 0; c < n; ++c) {
        const double y = yj[c];
        for (int r = 0; r < n; ++r) bi[r] -= lij[r + c * n] * y;
      }
    }
    const double* lii = L.block(i, 0);
    for (int r = 0; r < n; ++r) {
      double s = bi[r];
      for (int c = 0; c < r; ++c) s -= lii[r + c * n] * bi[c];
      bi[r] = s / lii[r + r * n];
    }
  }
  // Backward: Lᵀ x = y.
  for (int i = N - 1; i >= 0; --i) {
    double* bi = b + i * n;
    for (int k = 1; k <= B && i + k < N; ++k) {
      const double* lki = L.block(i + k, k);  // L(i+k, i)
      const double* xk = b + (i + k) * n;
      for (int c = 0; c < n; ++c) {
        double s = 0.0;
        for (int r = 0; r < n; ++r) s += lki[r + c * n] * xk[r];
        bi[c] -= s;
      }
    }
    const double* lii = L.block(i, 0);
    for (int r = n - 1; r >= 0; --r) {
      double s = bi[r];
      for (int c = r + 1; c < n; ++c) s -= lii[c + r * n] * bi[c];
      bi[r] = s / lii[r + r * n];
    }
  }
}

}  // namespace automoma::trajopt
