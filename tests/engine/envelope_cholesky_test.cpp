// The window solver's block-envelope LDL^T against Eigen's dense LDL^T and
// solve, on random banded and arrow-shaped matrices (a chain of states with
// variables shared by all of them ordered last), definite and indefinite.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <random>
#include <vector>

#include "estimation/envelope_cholesky.hpp"

namespace kestrel {
namespace {

constexpr int B = BlockEnvelopeMatrix::kBlock;

/// A random symmetric matrix with the block pattern of `first` (entries of
/// block row I from block column first[I]); diagonal blocks shifted by `shift`.
Eigen::MatrixXd RandomSymmetric(const std::vector<int>& first, double shift, std::mt19937* rng) {
  std::normal_distribution<double> nd;
  const int n = B * static_cast<int>(first.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(2 * n, n);
  // Rows of J that tie block I to block first[I] only: J^T J has block row I
  // reach first[I] and no other entry outside the envelope; the blocks between
  // are the factorisation's fill.
  for (int I = 0; I < static_cast<int>(first.size()); ++I)
    for (int r = 0; r < 2 * B; ++r)
      for (int K : {first[I], I})
        for (int c = B * K; c < B * (K + 1); ++c) J(2 * B * I + r, c) = nd(*rng);
  Eigen::MatrixXd A = J.transpose() * J;
  A.diagonal().array() += shift;
  return A;
}

void Load(const Eigen::MatrixXd& A, BlockEnvelopeMatrix* m) {
  for (int I = 0; I < m->blocks(); ++I)
    for (int J = m->first(I); J <= I; ++J) m->AddBlock(I, J, A.block<3, 3>(B * I, B * J));
}

/// Block columns of a chain (each block tied to the one or two before) with
/// `shared` blocks at the end, whose rows reach back to the first block.
std::vector<int> ChainWithShared(int chain, int shared) {
  std::vector<int> first;
  for (int I = 0; I < chain; ++I) first.push_back(I == 0 ? 0 : I - 1 - (I % 5 == 0));
  for (int I = 0; I < shared; ++I) first.push_back(0);
  for (int I = 0; I < static_cast<int>(first.size()); ++I) first[I] = std::max(0, std::min(first[I], I));
  return first;
}

TEST(BlockEnvelopeMatrix, ItsFactorisationSolvesAsEigensDenseLdltOnDefiniteMatrices) {
  std::mt19937 rng(3);
  for (int shared : {0, 2}) {
    const std::vector<int> first = ChainWithShared(40, shared);
    const Eigen::MatrixXd A = RandomSymmetric(first, 1e-3, &rng);
    BlockEnvelopeMatrix m;
    m.Reset(first);
    Load(A, &m);
    const int n = m.size();
    Eigen::VectorXd x = Eigen::VectorXd::Random(n), y;
    m.MultiplySymmetric(x, &y);
    EXPECT_LT((y - A * x).norm(), 1e-12 * (A * x).norm());
    for (int i = 0; i < n; ++i) EXPECT_EQ(m.diagonal(i), A(i, i));
    ASSERT_TRUE(m.FactorizeLdlt());
    Eigen::VectorXd b = Eigen::VectorXd::Random(n), sol = b;
    m.SolveLdlt(&sol);
    const Eigen::VectorXd expected = A.ldlt().solve(b);
    EXPECT_LT((sol - expected).norm(), 1e-9 * expected.norm()) << "shared blocks " << shared;
    EXPECT_LT((A * sol - b).norm(), 1e-9 * b.norm());
  }
}

TEST(BlockEnvelopeMatrix, RandomEnvelopesSolveAsEigensDenseLdlt) {
  // Rows that start after an earlier row they reach (first[I] > first[J] for
  // some first[I] <= J < I), and rows that start before: every overlap case of
  // the panel products.
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<int> first;
    for (int I = 0; I < 25; ++I) first.push_back(std::uniform_int_distribution<int>(0, I)(rng));
    const Eigen::MatrixXd A = RandomSymmetric(first, 1e-2, &rng);
    BlockEnvelopeMatrix m;
    m.Reset(first);
    Load(A, &m);
    ASSERT_TRUE(m.FactorizeLdlt()) << trial;
    Eigen::VectorXd b = Eigen::VectorXd::Random(m.size()), sol = b;
    m.SolveLdlt(&sol);
    EXPECT_LT((A * sol - b).norm(), 1e-9 * b.norm()) << trial;
  }
}

TEST(BlockEnvelopeMatrix, AnIndefiniteMatrixFactorisesWithNegativePivotsAndAZeroPivotFails) {
  std::mt19937 rng(5);
  const std::vector<int> first = ChainWithShared(12, 1);
  Eigen::MatrixXd A = RandomSymmetric(first, 0.0, &rng);
  A.block<3, 3>(9, 9).diagonal().array() -= 1e3;  // indefinite, but no zero pivot
  BlockEnvelopeMatrix m;
  m.Reset(first);
  Load(A, &m);
  ASSERT_TRUE(m.FactorizeLdlt());
  Eigen::VectorXd b = Eigen::VectorXd::Random(m.size()), sol = b;
  m.SolveLdlt(&sol);
  EXPECT_LT((A * sol - b).norm(), 1e-8 * b.norm());

  BlockEnvelopeMatrix z;  // a zero first pivot
  z.Reset({0, 0});
  Eigen::Matrix3d one = Eigen::Matrix3d::Identity();
  z.AddBlock(1, 1, one);
  EXPECT_FALSE(z.FactorizeLdlt());
}

TEST(BlockEnvelopeMatrix, StoresOnlyTheEnvelope) {
  BlockEnvelopeMatrix m;
  m.Reset({0, 0, 1, 2});  // a band of two blocks
  EXPECT_EQ(m.size(), 12);
  EXPECT_EQ(m.stored(), static_cast<std::size_t>(3 * 3 + 3 * 6 * 3));
}

}  // namespace
}  // namespace kestrel
