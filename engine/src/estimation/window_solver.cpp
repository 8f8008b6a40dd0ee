#include "estimation/window_solver.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>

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

/// Adds one linearised term's J^T r to g and its J^T J blocks to H (lower
/// triangle; every column block 3 wide, block c at column 3 c). M: the number of
/// residuals when fixed at compile time.
template <int M>
void Accumulate(const LinearizedTerm& lt, const int* term_cols, const char* nonzero, std::size_t nb,
                Eigen::VectorXd* g, BlockEnvelopeMatrix* H) {
  using Jacobian3 = Eigen::Map<const Eigen::Matrix<double, M, 3, Eigen::RowMajor>>;
  using Residual = Eigen::Map<const Eigen::Matrix<double, M, 1>>;
  const Eigen::Index m = lt.r.size();
  const Residual r(lt.r.data(), m);
  for (std::size_t a = 0; a < nb; ++a) {
    if (!nonzero[a]) continue;
    const int ca = term_cols[a];
    const Jacobian3 Ja(lt.J[a].data(), m, 3);
    g->segment<3>(3 * ca).noalias() += Ja.transpose() * r;
    for (std::size_t c = 0; c < nb; ++c) {
      const int cc = term_cols[c];
      if (!nonzero[c] || cc > ca) continue;  // the upper triangle: its mirror is added
      // 3 x 3 results: the coefficient-based product, not a GEMM.
      H->AddBlock(ca, cc, Ja.transpose().lazyProduct(Jacobian3(lt.J[c].data(), m, 3)));
    }
  }
}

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

void WindowSolver::BlockIndex::Reset(std::size_t expected) {
  std::size_t size = 16;
  while (size < 2 * expected) size *= 2;
  slots_.assign(size, {nullptr, 0});
}

int* WindowSolver::BlockIndex::Find(const double* block, bool* inserted) {
  const std::size_t mask = slots_.size() - 1;
  std::size_t h = (reinterpret_cast<std::uintptr_t>(block) >> 3) * 0x9E3779B97F4A7C15ull;
  for (std::size_t i = h >> 40;; ++i) {
    auto& slot = slots_[i & mask];
    if (slot.first == block) {
      *inserted = false;
      return &slot.second;
    }
    if (!slot.first) {
      slot.first = block;
      *inserted = true;
      return &slot.second;
    }
  }
}

SolveReport WindowSolver::Solve(const std::vector<LinearTerm>& terms, const std::function<BlockInfo(double*)>& info,
                                const WindowSolverOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  SolveReport rep;
  rep.usable = true;
  // Columns of the variable blocks, in order of first appearance; shared blocks
  // (BlockInfo::shared) after all the others. Per term, its blocks' columns
  // (-1: constant) and the BlockInfos Linearize takes, flat.
  std::size_t occurrences = 0;
  for (const auto& t : terms) occurrences += t.blocks.size();
  index_.Reset(occurrences);
  cols_.clear();
  term_start_.assign(1, 0);
  term_cols_.clear();
  term_infos_.clear();
  tangent_costs_.clear();
  term_workspace_.clear();
  std::vector<Column>& cols = cols_;
  int n = 0, ambient = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& t : terms)
      for (double* b : t.blocks) {
        bool inserted = false;
        int* col = index_.Find(b, &inserted);
        if (!inserted && *col != kPending) continue;
        const BlockInfo bi = info(b);
        if (bi.shared && pass == 0) {
          *col = kPending;
          continue;
        }
        *col = bi.tangent > 0 ? static_cast<int>(cols.size()) : -1;
        if (bi.tangent == 0) continue;
        if (bi.tangent > 3) {
          rep.usable = false;
          rep.termination = "FAILURE";
          rep.message = "the window solver takes blocks of tangent size 1 to 3 only";
          return rep;
        }
        // Every block takes 3 columns: a smaller one (a variable of dim 1 or 2) leaves the
        // rest with zero Jacobian and gradient, where the damping gives a zero step.
        cols.push_back({bi, ambient});
        n += 3;
        ambient += bi.ambient;
      }
  }
  if (terms.empty() || n == 0) {
    rep.empty = true;
    return rep;
  }
  // The envelope of J^T J's lower triangle: each block row from the first block
  // column a term ties it to.
  block_first_.resize(cols.size());
  for (std::size_t c = 0; c < cols.size(); ++c) block_first_[c] = static_cast<int>(c);
  for (const auto& t : terms) {
    const std::size_t begin = term_cols_.size();
    for (double* b : t.blocks) {
      bool inserted = false;
      const int c = *index_.Find(b, &inserted);
      term_cols_.push_back(c);
      if (c >= 0) {
        term_infos_.push_back(cols[c].info);
      } else {
        BlockInfo constant;
        constant.data = b;
        term_infos_.push_back(constant);
      }
    }
    for (std::size_t a = begin; a < term_cols_.size(); ++a)
      for (std::size_t c = begin; c < term_cols_.size(); ++c) {
        const int ca = term_cols_[a], cc = term_cols_[c];
        if (ca >= 0 && cc >= 0 && cc < block_first_[ca]) block_first_[ca] = cc;
      }
    term_start_.push_back(term_cols_.size());
    tangent_costs_.push_back(dynamic_cast<const TangentCost*>(t.cost));
    // One linearisation workspace per term shape (residuals, and each block's
    // tangent size): its Jacobians keep their sizes from term to term and from
    // solve to solve, so that linearising allocates nothing in steady state.
    std::uint64_t shape = static_cast<std::uint64_t>(t.cost->num_residuals());
    for (std::size_t a = begin; a < term_infos_.size(); ++a)
      shape = shape * 1000003u + static_cast<std::uint64_t>(term_infos_[a].tangent + 1);
    term_workspace_.push_back(&workspaces_[shape]);
  }
  H_.Reset(block_first_);
  saved_.resize(ambient);
  auto save = [&] {
    for (const auto& c : cols) std::copy(c.info.data, c.info.data + c.info.ambient, saved_.data() + c.saved);
  };
  auto restore = [&] {
    for (const auto& c : cols) std::copy(saved_.data() + c.saved, saved_.data() + c.saved + c.info.ambient, c.info.data);
  };
  double cost = 0;
  double radius = o.initial_trust_region_radius, nu = 2.0;
  Eigen::VectorXd g(n), diag(n), delta(n), Hd(n);
  std::vector<char>& nonzero = nonzero_;
  bool relinearize = true;
  rep.termination = "NO_CONVERGENCE";
  rep.message = "maximum number of iterations reached";
  for (int it = 0; it < o.max_iterations; ++it) {
    if (relinearize) {
      H_.SetZero();
      g.setZero();
      double linearized_cost = 0;
      for (std::size_t t = 0; t < terms.size(); ++t) {
        const std::size_t begin = term_start_[t], nb = term_start_[t + 1] - begin;
        const int* term_cols = term_cols_.data() + begin;
        LinearizedTerm& lt = *term_workspace_[t];
        if (!Linearize(terms[t], term_infos_.data() + begin, tangent_costs_[t], &lt)) {
          rep.usable = false;
          rep.termination = "FAILURE";
          rep.message = it == 0 ? "a residual or its Jacobian cannot be evaluated at the initial values"
                                : "a residual or its Jacobian cannot be evaluated";
          if (it > 0) restore();
          return rep;
        }
        linearized_cost += lt.cost;
        for (std::size_t a = 0; a < nb; ++a) {
          const int ca = term_cols[a];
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
          nonzero[a] = term_cols[a] >= 0 && lt.J[a].size() > 0 && !lt.J[a].isZero(0.0);
        switch (lt.r.size()) {  // the common residual sizes with fixed-size, unrolled products
          case 1: Accumulate<1>(lt, term_cols, nonzero.data(), nb, &g, &H_); break;
          case 3: Accumulate<3>(lt, term_cols, nonzero.data(), nb, &g, &H_); break;
          case 6: Accumulate<6>(lt, term_cols, nonzero.data(), nb, &g, &H_); break;
          case 9: Accumulate<9>(lt, term_cols, nonzero.data(), nb, &g, &H_); break;
          default: Accumulate<Eigen::Dynamic>(lt, term_cols, nonzero.data(), nb, &g, &H_);
        }
      }
      if (it == 0) {
        cost = linearized_cost;  // the initial values'
        rep.initial_cost = cost;
      }
      for (int i = 0; i < n; ++i) diag[i] = H_.diagonal(i);
      if (g.lpNorm<Eigen::Infinity>() <= o.gradient_tolerance) {
        rep.termination = "CONVERGENCE";
        rep.message = "gradient tolerance reached";
        break;
      }
      relinearize = false;
    }
    // (J^T J + D / radius) delta = -g, D = diag(J^T J) clamped as in Ceres.
    A_.CopyValues(H_);
    for (int i = 0; i < n; ++i) A_.AddToDiagonal(i, std::clamp(diag[i], 1e-6, 1e32) / radius);
    ++rep.iterations;
    // A step that cannot be computed: more damping, and the time limit still holds.
    auto refuse = [&] {
      radius /= nu;
      nu *= 2;
      return o.max_time_s > 0 && elapsed() > o.max_time_s;
    };
    if (!A_.FactorizeLdlt()) {
      if (refuse()) {
        rep.message = "maximum solver time reached";
        break;
      }
      continue;
    }
    delta = -g;
    A_.SolveLdlt(&delta);
    if (!delta.allFinite()) {
      if (refuse()) {
        rep.message = "maximum solver time reached";
        break;
      }
      continue;
    }
    // Model decrease of 0.5 |J d + r|^2: -(g^T d + 0.5 d^T H d).
    H_.MultiplySymmetric(delta, &Hd);
    const double model = -(g.dot(delta) + 0.5 * delta.dot(Hd));
    save();
    double xnorm = 0;
    for (std::size_t c = 0; c < cols.size(); ++c) {
      for (int i = 0; i < cols[c].info.ambient; ++i) xnorm += saved_[cols[c].saved + i] * saved_[cols[c].saved + i];
      Plus(cols[c].info, delta.data() + 3 * c);  // block c: columns 3c..3c+2
    }
    xnorm = std::sqrt(xnorm);
    double trial = 0;
    const bool ok = TotalCost(terms, &trial);
    const double ratio = ok && model > 0 ? (cost - trial) / model : -1.0;
    const bool accept = ok && ratio > 1e-3;
    // The tolerances are checked on every evaluated step, taken or not, as in
    // Ceres' trust-region minimiser: a step that changes the cost by less than
    // the function tolerance (either way: near the minimum, rounding decides the
    // sign) or moves less than the parameter tolerance ends the solve. Checking
    // taken steps only had a converged update shrink its radius step after step
    // (7.4 iterations per update on pyshoe_vicon_zupt, 2 of 3 at the budget).
    // Unlike Ceres, a refused step ends the solve only when the model, too,
    // promised no more than the tolerance: a long step that overshoots to a
    // point of about the same cost is a reason to shrink the radius, not a
    // minimum (WindowSolver test "AnOvershootToTheSameCost...").
    const char* converged = nullptr;
    const double cost_tolerance = o.function_tolerance * std::max(cost, 1e-300);
    if (ok && std::abs(cost - trial) <= cost_tolerance && (accept || model <= cost_tolerance))
      converged = "function tolerance reached";
    else if (ok && delta.norm() <= o.parameter_tolerance * (xnorm + o.parameter_tolerance))
      converged = "parameter tolerance reached";
    if (accept) {
      cost = trial;
      radius = std::min(1e16, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * ratio - 1.0, 3)));
      nu = 2.0;
      relinearize = true;
    } else {
      restore();
      radius /= nu;
      nu *= 2;
      if (!converged && radius < 1e-32) converged = "the trust region shrank to nothing: no step decreases the cost";
    }
    if (converged) {
      rep.termination = "CONVERGENCE";
      rep.message = converged;
      break;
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
