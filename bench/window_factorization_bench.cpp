// Micro-benchmark: the fixed-lag window's linear solve, (J^T J + D) x = b, on a
// matrix of the study window's shape (docs/performance.md section 10), by
//   * BlockEnvelope: estimation/envelope_cholesky.hpp, what the window solver
//     uses (copy, factorise, solve, as one iteration does);
//   * SimplicialLdlt: Eigen's simplicial sparse LDL^T in natural order, what it
//     used before: once with the analysis at every factorisation, once with the
//     numeric factorisation only (analysis done before timing), its best case.
//     The old solver analysed once per solve (the window changes between
//     updates) and factorised 2.7 times per solve on average: between the two.
// The shape: 31 time steps, each with a 15-dimensional UAV state (5 blocks) and
// a 3-dimensional UGV position (1 block); an IMU term ties consecutive UAV
// states, odometry consecutive UGV positions, ranges and detections a UAV
// position to the UGV position of its step; a marginal prior covers the first
// step. Arg: time steps.
//
//   build/bin/kestrel_bench_window_factorization [--benchmark_repetitions=5 ...]
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <random>
#include <vector>

#include "estimation/envelope_cholesky.hpp"

namespace {

constexpr int B = kestrel::BlockEnvelopeMatrix::kBlock;
constexpr int kPerStep = 6;  // blocks per time step: R, p, v, ba, bg of the UAV; the UGV position

struct Window {
  int n = 0;
  std::vector<int> first;  // block envelope
  Eigen::MatrixXd dense;   // J^T J + damping, for loading both representations
};

/// J^T J of random Jacobians on the window's terms, plus a small damping.
Window MakeWindow(int steps) {
  std::mt19937 rng(7);
  std::normal_distribution<double> nd;
  Window w;
  const int blocks = kPerStep * steps;
  w.n = B * blocks;
  w.dense = Eigen::MatrixXd::Zero(w.n, w.n);
  auto term = [&](const std::vector<int>& on, int rows) {
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(rows, w.n);
    for (int blk : on)
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < B; ++c) J(r, B * blk + c) = nd(rng);
    w.dense += J.transpose() * J;
  };
  std::vector<int> first_step;
  for (int b = 0; b < kPerStep; ++b) first_step.push_back(b);
  term(first_step, 18);  // the marginal prior
  for (int s = 0; s < steps; ++s) {
    const int u = kPerStep * s, g = u + 5;
    term({u + 1, g}, 1);  // a range
    term({u + 1, g}, 3);  // a detection
    term({u + 2}, 3);     // a velocity
    if (s + 1 < steps) {
      const int u2 = u + kPerStep;
      term({u, u + 1, u + 2, u + 3, u + 4, u2, u2 + 1, u2 + 2}, 9);  // IMU
      term({u + 3, u + 4, u2 + 3, u2 + 4}, 6);                        // bias random walk
      term({g, g + kPerStep}, 3);                                     // odometry
    }
  }
  w.dense.diagonal().array() += 1e-6;
  w.first.resize(blocks);
  for (int I = 0; I < blocks; ++I) {
    int f = I;
    for (int J = 0; J < I; ++J)
      if (!w.dense.block<3, 3>(B * I, B * J).isZero(0.0)) {
        f = J;
        break;
      }
    w.first[I] = f;
  }
  return w;
}

void BM_BlockEnvelope(benchmark::State& state) {
  const Window w = MakeWindow(static_cast<int>(state.range(0)));
  kestrel::BlockEnvelopeMatrix H, A;
  H.Reset(w.first);
  for (int I = 0; I < H.blocks(); ++I)
    for (int J = H.first(I); J <= I; ++J) H.AddBlock(I, J, w.dense.block<3, 3>(B * I, B * J));
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(w.n);
  Eigen::VectorXd x;
  for (auto _ : state) {
    A.CopyValues(H);
    if (!A.FactorizeLdlt()) state.SkipWithError("not factorisable");
    x = b;
    A.SolveLdlt(&x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["stored"] = static_cast<double>(H.stored());
}

Eigen::SparseMatrix<double> Lower(const Window& w) {
  Eigen::SparseMatrix<double> S = w.dense.triangularView<Eigen::Lower>().toDenseMatrix().sparseView();
  S.makeCompressed();
  return S;
}

void BM_SimplicialLdlt_AnalysedEachSolve(benchmark::State& state) {
  const Window w = MakeWindow(static_cast<int>(state.range(0)));
  const Eigen::SparseMatrix<double> S = Lower(w);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(w.n);
  Eigen::VectorXd x;
  for (auto _ : state) {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt;
    ldlt.analyzePattern(S);
    ldlt.factorize(S);
    x = ldlt.solve(b);
    benchmark::DoNotOptimize(x.data());
  }
}

void BM_SimplicialLdlt_FactorizeOnly(benchmark::State& state) {
  const Window w = MakeWindow(static_cast<int>(state.range(0)));
  const Eigen::SparseMatrix<double> S = Lower(w);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(w.n);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt;
  ldlt.analyzePattern(S);
  Eigen::VectorXd x;
  for (auto _ : state) {
    ldlt.factorize(S);
    x = ldlt.solve(b);
    benchmark::DoNotOptimize(x.data());
  }
}

}  // namespace

// 11 steps: a 1 s window at 10 Hz; 31: 3 s (the study's default); 101: 10 s.
BENCHMARK(BM_BlockEnvelope)->Arg(11)->Arg(31)->Arg(101)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimplicialLdlt_AnalysedEachSolve)->Arg(11)->Arg(31)->Arg(101)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SimplicialLdlt_FactorizeOnly)->Arg(11)->Arg(31)->Arg(101)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
