#pragma once
// Symmetric positive-definite block-banded matrices and their Cholesky
// factorization: the normal equations of trajectory optimization
// (DESIGN.md §3 solver notes), where every residual touches at most three
// consecutive waypoints, so block (i, j) of JᵀJ vanishes for |i − j| > 2.
//
// Layout. N block rows of size n (dimension N·n), block bandwidth B:
// A_ij = 0 for |i − j| > B. Only the lower blocks A(i, i − k), k = 0..B,
// are stored, each n × n column-major, in one flat array:
//   block(i, k) = data + ((i · (B + 1) + k) · n · n),
// blocks with i − k < 0 exist in memory and are kept zero. The diagonal
// blocks are full symmetric n × n matrices (both triangles stored).
//
// Factorization A = L Lᵀ with L block lower-banded of the same bandwidth
// (no fill-in outside the band), computed in place block row by block row:
//   L_ij = (A_ij − Σ_{l = i−B}^{j−1} L_il L_jlᵀ) L_jj⁻ᵀ,   j = i−B .. i−1
//   L_ii = chol(A_ii − Σ_{l = i−B}^{i−1} L_il L_ilᵀ)
// Cost O(N · B² · n³) flops, memory N·(B+1)·n²; compare O((N·n)³) dense.
// For T = 32 waypoints of an 11-DoF VKC (N = 31, n = 11, B = 2) that is
// ≈ 0.4 Mflop against ≈ 13 Mflop for a dense Cholesky.
//
// All kernels take raw pointers and sizes and never allocate, so they can
// run as one GPU thread (or warp) per problem.

#include <Eigen/Core>
#include <vector>

namespace automoma::trajopt {

class BlockBandedMatrix {
 public:
  BlockBandedMatrix() = default;
  BlockBandedMatrix(int num_blocks, int block_size, int bandwidth) {
    Resize(num_blocks, block_size, bandwidth);
  }

  /// Sizes the storage (allocates only when it grows) and zeroes it.
  void Resize(int num_blocks, int block_size, int bandwidth);
  void SetZero();

  int num_blocks() const { return num_blocks_; }
  int block_size() const { return block_size_; }
  int bandwidth() const { return bandwidth_; }
  int dim() const { return num_blocks_ * block_size_; }

  /// Block A(i, i − k), k in [0, bandwidth], column-major n × n.
  double* block(int i, int k) { return data_.data() + Offset(i, k); }
  const double* block(int i, int k) const { return data_.data() + Offset(i, k); }
  Eigen::Map<Eigen::MatrixXd> Block(int i, int k) {
    return {block(i, k), block_size_, block_size_};
  }
  Eigen::Map<const Eigen::MatrixXd> Block(int i, int k) const {
    return {block(i, k), block_size_, block_size_};
  }

  /// Entry (r, c) of the full symmetric matrix (0 outside the band). O(1).
  double operator()(int r, int c) const;
  /// y = A x (x, y of size dim(), distinct). O(N · B · n²).
  void Multiply(const double* x, double* y) const;
  /// The full symmetric matrix (tests). Allocates.
  Eigen::MatrixXd ToDense() const;
  /// The lower-triangular factor L stored here after BandedCholeskyFactor,
  /// as a dense matrix (tests). Allocates.
  Eigen::MatrixXd LowerToDense() const;

  /// Holds variable v (block v / n, row v % n) at zero in a linear solve:
  /// zeroes its row and column and sets the diagonal entry to 1.
  void HoldVariable(int v);

 private:
  size_t Offset(int i, int k) const {
    return (static_cast<size_t>(i) * (bandwidth_ + 1) + k) * block_size_ * block_size_;
  }
  int num_blocks_ = 0;
  int block_size_ = 0;
  int bandwidth_ = 0;
  std::vector<double> data_;
};

/// In-place Cholesky A = L Lᵀ (see the header comment); on return the
/// stored blocks hold L (the strict upper triangle of each diagonal block
/// is zeroed). Returns false, leaving A partly overwritten, when a pivot is
/// not positive and finite (A not positive definite to working precision).
bool BandedCholeskyFactor(BlockBandedMatrix& A);

/// Solves L Lᵀ x = b in place (b has size L.dim()), L from
/// BandedCholeskyFactor. O(N · B · n²).
void BandedCholeskySolve(const BlockBandedMatrix& L, double* b);

// ---------------------------------------------------------------------------
// Dense kernels on column-major n × n blocks (exposed for tests).

/// In-place dense Cholesky of the symmetric n × n matrix a (lower factor;
/// upper triangle zeroed). False when not positive definite. O(n³/3).
bool DenseCholesky(double* a, int n);

}  // namespace automoma::trajopt
