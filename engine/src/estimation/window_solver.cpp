#include "estimation/window_solver.hpp"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "kestrel/so3.hpp"

namespace kestrel {

bool TermCost(const LinearTerm& term, double* cost) {
  thread_local std::vector<double> r;
  r.resize(term.cost->num_residuals());
  if (!term.cost->Evaluate(term.blocks.data(), r.data(), nullptr)) return false;
  double s = 0;
  for (double v : r) s += v * v;
  if (!std::isfinite(s)) return false;
  if (term.loss) {
    double rho[3];
    term.loss->Evaluate(s, rho);
    s = rho[0];
  }
  *cost = 0.5 * s;
  return true;
}

namespace {

struct Column {
  BlockInfo info;
  int offset = 0;
};

/// x [+] delta for one block, in place.
void Plus(const BlockInfo& b, const double* delta) {
  if (b.quaternion) {
    Eigen::Quaterniond q(b.data[3], b.data[0], b.data[1], b.data[2]);
    const Eigen::Quaterniond p =
        (q * so3::ExpQ(Eigen::Vector3d(delta[0], delta[1], delta[2]))).normalized();
    b.data[0] = p.x(), b.data[1] = p.y(), b.data[2] = p.z(), b.data[3] = p.w();
  } else {
    for (int i = 0; i < b.tangent; ++i) b.data[i] += delta[i];
  }
}

bool TotalCost(const std::vector<LinearTerm>& terms, double* cost) {
  double c = 0;
  for (const auto& t : terms) {
    double ci;
    if (!TermCost(t, &ci)) return false;
    c += ci;
  }
  *cost = c;
  return true;
}

}  // namespace

SolveReport WindowSolver::Solve(const std::vector<LinearTerm>& terms, const std::function<BlockInfo(double*)>& info,
                                const WindowSolverOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  SolveReport rep;
  rep.usable = true;
  // Columns of the variable blocks, in order of first appearance; shared blocks
  // (BlockInfo::shared) after all the others.
  std::unordered_map<const double*, int> index;
  std::vector<Column> cols;
  int n = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& t : terms)
      for (double* b : t.blocks) {
        if (index.count(b)) continue;
        const BlockInfo bi = info(b);
        if (bi.shared && pass == 0) continue;
        index[b] = bi.tangent > 0 ? static_cast<int>(cols.size()) : -1;
        if (bi.tangent == 0) continue;
        if (bi.tangent > 3) {
          rep.usable = false;
          rep.termination = "FAILURE";
          rep.message = "the window solver takes blocks of tangent size 1 to 3 only";
          return rep;
        }
        // Every block takes 3 columns: a smaller one (a variable of dim 1 or 2) leaves the
        // rest with zero Jacobian and gradient, where the damping gives a zero step.
        cols.push_back({bi, n});
        n += 3;
      }
  }
  if (terms.empty() || n == 0) {
    rep.empty = true;
    return rep;
  }
  std::vector<std::vector<double>> saved(cols.size());
  auto save = [&] {
    for (std::size_t c = 0; c < cols.size(); ++c)
      saved[c].assign(cols[c].info.data, cols[c].info.data + cols[c].info.ambient);
  };
  auto restore = [&] {
    for (std::size_t c = 0; c < cols.size(); ++c) std::copy(saved[c].begin(), saved[c].end(), cols[c].info.data);
  };
  double cost = 0;
  if (!TotalCost(terms, &cost)) {
    rep.usable = false;
    rep.termination = "FAILURE";
    rep.message = "a residual cannot be evaluated at the initial values";
    return rep;
  }
  rep.initial_cost = cost;
  double radius = o.initial_trust_region_radius, nu = 2.0;
  bool analysed = false;
  Eigen::VectorXd g(n), diag(n), delta(n);
  Eigen::SparseMatrix<double>& H = H_;
  H.resize(n, n);
  LinearizedTerm lt;
  std::vector<char> nonzero;
  bool relinearize = true;
  // The block pattern of J^T J (lower triangle), fixed within a solve.
  std::unordered_map<long long, int> block_of;
  blocks_.clear();
  block_at_.clear();
  value_at_.clear();
  auto block = [&](int ra, int cb) {
    const long long key = static_cast<long long>(ra) * static_cast<long long>(cols.size()) + cb;
    auto it = block_of.find(key);
    if (it != block_of.end()) return it->second;
    const int id = static_cast<int>(blocks_.size());
    block_of.emplace(key, id);
    blocks_.push_back(Eigen::Matrix3d::Zero());
    block_at_.emplace_back(ra, cb);
    return id;
  };
  for (std::size_t c = 0; c < cols.size(); ++c) block(static_cast<int>(c), static_cast<int>(c));
  // Per term: the block ids of its (a, c) pairs, found once.
  std::vector<std::vector<int>> pair_ids(terms.size());
  std::vector<std::vector<int>> term_cols(terms.size());
  std::vector<std::vector<BlockInfo>> term_infos(terms.size());  // Linearize's input, found once
  for (std::size_t t = 0; t < terms.size(); ++t) {
    for (double* b : terms[t].blocks) {
      const int c = index.at(b);
      term_cols[t].push_back(c);
      if (c >= 0) {
        term_infos[t].push_back(cols[c].info);
      } else {
        BlockInfo constant;
        constant.data = b;
        term_infos[t].push_back(constant);
      }
    }
    for (std::size_t a = 0; a < term_cols[t].size(); ++a)
      for (std::size_t c = 0; c < term_cols[t].size(); ++c) {
        const int ca = term_cols[t][a], cc = term_cols[t][c];
        pair_ids[t].push_back(ca < 0 || cc < 0 || cc > ca ? -1 : block(ca, cc));
      }
  }
  rep.termination = "NO_CONVERGENCE";
  rep.message = "maximum number of iterations reached";
  for (int it = 0; it < o.max_iterations; ++it) {
    if (relinearize) {
      for (auto& b : blocks_) b.setZero();
      g.setZero();
      for (std::size_t t = 0; t < terms.size(); ++t) {
        if (!Linearize(terms[t], term_infos[t].data(), &lt)) {
          rep.usable = false;
          rep.termination = "FAILURE";
          rep.message = "a residual or its Jacobian cannot be evaluated";
          restore();
          return rep;
        }
        const std::size_t nb = term_cols[t].size();
        for (std::size_t a = 0; a < nb; ++a) {
          const int ca = term_cols[t][a];
          if (ca < 0 || cols[ca].info.tangent == 3 || lt.J[a].size() == 0) continue;
          LinearizedTerm::Jacobian padded = LinearizedTerm::Jacobian::Zero(lt.J[a].rows(), 3);
          padded.leftCols(lt.J[a].cols()) = lt.J[a];
          lt.J[a].swap(padded);
        }
        // Blocks a residual does not depend on (a bias random walk's attitude
        // columns, an IMU factor's second biases, ...) have zero Jacobians:
        // no products for them.
        nonzero.assign(nb, 0);
        for (std::size_t a = 0; a < nb; ++a)
          nonzero[a] = term_cols[t][a] >= 0 && lt.J[a].size() > 0 && !lt.J[a].isZero(0.0);
        for (std::size_t a = 0; a < nb; ++a) {
          const int ca = term_cols[t][a];
          if (!nonzero[a]) continue;
          g.segment<3>(cols[ca].offset).noalias() += lt.J[a].transpose() * lt.r;
          for (std::size_t c = 0; c < nb; ++c) {
            const int id = pair_ids[t][a * nb + c];
            if (id < 0 || !nonzero[c]) continue;
            // 3 x 3 results: the coefficient-based product, not a GEMM.
            blocks_[id].noalias() += lt.J[a].transpose().lazyProduct(lt.J[c]);
          }
        }
      }
      if (value_at_.empty()) {  // the pattern, once per solve; then values in place
        triplets_.clear();
        for (std::size_t k = 0; k < blocks_.size(); ++k) {
          const int ro = cols[block_at_[k].first].offset, co = cols[block_at_[k].second].offset;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
              if (ro + i >= co + j) triplets_.emplace_back(ro + i, co + j, 0.0);
        }
        H.setFromTriplets(triplets_.begin(), triplets_.end());
        H.makeCompressed();
        for (std::size_t k = 0; k < blocks_.size(); ++k) {
          const int ro = cols[block_at_[k].first].offset, co = cols[block_at_[k].second].offset;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) {
              if (ro + i < co + j) continue;
              const int col = co + j;
              const int* begin = H.innerIndexPtr() + H.outerIndexPtr()[col];
              const int* end = H.innerIndexPtr() + H.outerIndexPtr()[col + 1];
              value_at_.push_back(static_cast<int>(std::lower_bound(begin, end, ro + i) - H.innerIndexPtr()));
            }
        }
      }
      {
        double* values = H.valuePtr();
        std::size_t v = 0;
        for (std::size_t k = 0; k < blocks_.size(); ++k) {
          const int ro = cols[block_at_[k].first].offset, co = cols[block_at_[k].second].offset;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
              if (ro + i >= co + j) values[value_at_[v++]] = blocks_[k](i, j);
        }
      }
      diag = H.diagonal();
      A_ = H;  // same pattern: the damping only changes its diagonal
      if (g.lpNorm<Eigen::Infinity>() <= o.gradient_tolerance) {
        rep.termination = "CONVERGENCE";
        rep.message = "gradient tolerance reached";
        break;
      }
      relinearize = false;
    }
    // (J^T J + D / radius) delta = -g, D = diag(J^T J) clamped as in Ceres.
    // Lower triangle, sorted rows, diagonal present: each column starts with its diagonal.
    for (int i = 0; i < n; ++i)
      A_.valuePtr()[A_.outerIndexPtr()[i]] = diag[i] + std::clamp(diag[i], 1e-6, 1e32) / radius;
    if (!analysed) {
      ldlt_.analyzePattern(A_);
      analysed = true;
    }
    ldlt_.factorize(A_);
    auto& ldlt = ldlt_;
    ++rep.iterations;
    if (ldlt.info() != Eigen::Success) {
      radius /= nu;
      nu *= 2;
      continue;
    }
    delta = ldlt.solve(-g);
    if (!delta.allFinite()) {
      radius /= nu;
      nu *= 2;
      continue;
    }
    // Model decrease of 0.5 |J d + r|^2: -(g^T d + 0.5 d^T H d).
    const Eigen::VectorXd Hd = H.selfadjointView<Eigen::Lower>() * delta;
    const double model = -(g.dot(delta) + 0.5 * delta.dot(Hd));
    save();
    double xnorm = 0;
    for (std::size_t c = 0; c < cols.size(); ++c) {
      for (double v : saved[c]) xnorm += v * v;
      Plus(cols[c].info, delta.data() + cols[c].offset);
    }
    xnorm = std::sqrt(xnorm);
    double trial = 0;
    const bool ok = TotalCost(terms, &trial);
    const double ratio = ok && model > 0 ? (cost - trial) / model : -1.0;
    if (ok && ratio > 1e-3) {
      const double change = cost - trial;
      cost = trial;
      radius = std::min(1e16, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * ratio - 1.0, 3)));
      nu = 2.0;
      relinearize = true;
      if (change <= o.function_tolerance * std::max(cost + change, 1e-300)) {
        rep.termination = "CONVERGENCE";
        rep.message = "function tolerance reached";
        break;
      }
      if (delta.norm() <= o.parameter_tolerance * (xnorm + o.parameter_tolerance)) {
        rep.termination = "CONVERGENCE";
        rep.message = "parameter tolerance reached";
        break;
      }
    } else {
      restore();
      radius /= nu;
      nu *= 2;
      if (radius < 1e-32) {
        rep.termination = "CONVERGENCE";
        rep.message = "the trust region shrank to nothing: no step decreases the cost";
        break;
      }
    }
    if (o.max_time_s > 0 && elapsed() > o.max_time_s) {
      rep.message = "maximum solver time reached";
      break;
    }
  }
  rep.final_cost = cost;
  rep.seconds = elapsed();

  return rep;
}

}  // namespace kestrel
