// A symmetric matrix of 3 x 3 blocks stored by its block envelope (profile),
// and its LDL^T factorisation in place: the linear algebra of the fixed-lag
// window solver, whose every column block is 3 wide.
//
// Block row I of the lower triangle is stored densely, as a 3-row panel, from
// its first non-zero block column first(I) to the diagonal block. An LDL^T
// factor has no fill outside that envelope (George & Liu, "Computer Solution
// of Large Sparse Positive Definite Systems", ch. 4), so the factorisation
// needs no symbolic analysis and its inner loops run over contiguous panel
// rows. A window's columns are in time order and each state is tied to its
// neighbours only, so the envelope is a band of about two states: the work is
// that of a banded factorisation, without a simplicial sparse LDL^T's
// per-entry indexing (docs/performance.md).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace kestrel {

class BlockEnvelopeMatrix {
 public:
  static constexpr int kBlock = 3;

  /// Sets the shape: `first[I]` (<= I) is the first stored block column of
  /// block row I. The values are zero afterwards.
  void Reset(const std::vector<int>& first);
  int blocks() const { return static_cast<int>(first_.size()); }
  int size() const { return kBlock * blocks(); }
  int first(int I) const { return first_[I]; }
  /// Number of stored entries (the envelope, with the diagonal blocks whole).
  std::size_t stored() const { return values_.size(); }

  /// Adds `b` to block (I, J), first(I) <= J <= I; of a diagonal block (I == J)
  /// only the lower triangle.
  void AddBlock(int I, int J, const Eigen::Matrix3d& b) {
    double* p = panel(I) + kBlock * (J - first_[I]);
    const int s = stride(I);
    for (int r = 0; r < kBlock; ++r)
      for (int c = 0; c < (I == J ? r + 1 : kBlock); ++c) p[r * s + c] += b(r, c);
  }
  double diagonal(int i) const { return At(i, i); }
  void AddToDiagonal(int i, double v) { Entry(i, i) += v; }

  void SetZero();
  /// Same shape and values as `other` (no allocation when the shapes match).
  void CopyValues(const BlockEnvelopeMatrix& other);

  /// y = A x for the symmetric matrix whose lower triangle this holds.
  void MultiplySymmetric(const Eigen::VectorXd& x, Eigen::VectorXd* y) const;

  /// Replaces the matrix by its factorisation A = L D L^T (L unit lower
  /// triangular, stored below the diagonal; D on the diagonal). It fails
  /// (false; the values are then undefined) on a zero pivot, as Eigen's
  /// SimplicialLDLT does, or a non-finite one; a negative pivot (an indefinite
  /// matrix) is the caller's to judge.
  bool FactorizeLdlt();
  /// Solves L D L^T x = b in place with the factor FactorizeLdlt left.
  void SolveLdlt(Eigen::VectorXd* b) const;

 private:
  /// Panel of block row I: 3 rows of stride(I) entries, from column 3 first(I).
  double* panel(int I) { return values_.data() + start_[I]; }
  const double* panel(int I) const { return values_.data() + start_[I]; }
  int stride(int I) const { return kBlock * (I - first_[I] + 1); }
  double& Entry(int i, int j) {
    const int I = i / kBlock;
    return panel(I)[(i % kBlock) * stride(I) + j - kBlock * first_[I]];
  }
  double At(int i, int j) const {
    const int I = i / kBlock;
    return panel(I)[(i % kBlock) * stride(I) + j - kBlock * first_[I]];
  }

  std::vector<int> first_;
  std::vector<std::size_t> start_;  ///< offset of block row I's panel
  std::vector<double> values_;
};

}  // namespace kestrel
