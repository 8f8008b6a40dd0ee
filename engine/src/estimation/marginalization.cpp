#include "estimation/marginalization.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>

#include "graph/right_quaternion_manifold.hpp"
#include "kestrel/so3.hpp"

namespace kestrel {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

namespace {

Eigen::Quaterniond Quat(const double* q) { return Eigen::Quaterniond(q[3], q[0], q[1], q[2]); }

/// d(ambient)/d(tangent) of a block at its current value (ambient x tangent).
Eigen::MatrixXd PlusJacobian(const BlockInfo& b) {
  if (!b.quaternion) return Eigen::MatrixXd::Identity(b.ambient, b.tangent);
  RightQuaternionManifold m;
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> J;
  m.PlusJacobian(b.data, J.data());
  return J;
}

}  // namespace

bool Linearize(const LinearTerm& term, const std::function<BlockInfo(double*)>& info, LinearizedTerm* out) {
  thread_local std::vector<BlockInfo> infos;
  infos.resize(term.blocks.size());
  for (std::size_t k = 0; k < term.blocks.size(); ++k) infos[k] = info(term.blocks[k]);
  return Linearize(term, infos.data(), out);
}

bool Linearize(const LinearTerm& term, const BlockInfo* infos, LinearizedTerm* out) {
  return Linearize(term, infos, dynamic_cast<const TangentCost*>(term.cost), out);
}

bool Linearize(const LinearTerm& term, const BlockInfo* infos, const TangentCost* tangent_cost,
               LinearizedTerm* out) {
  const int rows = term.cost->num_residuals();
  const auto& sizes = term.cost->parameter_block_sizes();
  const std::size_t n = term.blocks.size();
  thread_local std::vector<double*> jac;
  jac.assign(n, nullptr);
  out->r.resize(rows);
  out->J.resize(n);
  if (tangent_cost) {
    for (std::size_t k = 0; k < n; ++k) {
      out->J[k].resize(rows, infos[k].tangent);
      if (infos[k].tangent > 0) jac[k] = out->J[k].data();
    }
    if (!tangent_cost->EvaluateTangent(term.blocks.data(), out->r.data(), jac.data())) return false;
    if (!out->r.allFinite()) return false;
    for (std::size_t k = 0; k < n; ++k)
      if (infos[k].tangent > 0 && !out->J[k].allFinite()) return false;
  } else {
    thread_local std::vector<RowMat> ambient;
    if (ambient.size() < n) ambient.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      if (infos[k].tangent == 0) continue;
      ambient[k].setZero(rows, sizes[k]);
      jac[k] = ambient[k].data();
    }
    out->r.setZero();
    if (!term.cost->Evaluate(term.blocks.data(), out->r.data(), jac.data())) return false;
    if (!out->r.allFinite()) return false;
    for (std::size_t k = 0; k < n; ++k) {
      out->J[k].resize(rows, infos[k].tangent);
      if (infos[k].tangent == 0) continue;
      out->J[k] = ambient[k] * PlusJacobian(infos[k]);
      if (!out->J[k].allFinite()) return false;
    }
  }
  const double sq = out->r.squaredNorm();
  if (!std::isfinite(sq)) return false;
  out->cost = 0.5 * sq;
  if (!term.loss) return true;
  // Ceres' corrector (the robustified Gauss-Newton model of rho(|r|^2) / 2).
  double rho[3];
  term.loss->Evaluate(sq, rho);
  out->cost = 0.5 * rho[0];
  if (!(rho[1] > 0)) {  // a flat loss: the term carries no information here
    out->r.setZero();
    for (auto& J : out->J) J.setZero(J.rows(), J.cols());
    return true;
  }
  const double sqrt_rho1 = std::sqrt(rho[1]);
  if (sq == 0.0 || rho[2] <= 0.0) {
    out->r *= sqrt_rho1;
    for (auto& J : out->J) J *= sqrt_rho1;
    return true;
  }
  const double D = 1.0 + 2.0 * sq * rho[2] / rho[1];
  const double alpha = 1.0 - std::sqrt(D);
  const double alpha_sq = alpha / sq;
  for (auto& J : out->J) {
    if (J.size() == 0) continue;
    J = sqrt_rho1 * (J - alpha_sq * out->r * (out->r.transpose() * J));
  }
  out->r *= sqrt_rho1 / (1.0 - alpha);
  return true;
}

MarginalPrior::MarginalPrior(std::vector<BlockInfo> blocks, Eigen::MatrixXd S, Eigen::VectorXd r0)
    : blocks_(std::move(blocks)), S_(std::move(S)), r0_(std::move(r0)) {
  set_num_residuals(static_cast<int>(S_.rows()));
  int off = 0;
  for (const auto& b : blocks_) {
    mutable_parameter_block_sizes()->push_back(b.ambient);
    x_bar_.push_back(Eigen::Map<const Eigen::VectorXd>(b.data, b.ambient));
    offsets_.push_back(off);
    off += b.tangent;
  }
}

std::vector<double*> MarginalPrior::BlockPointers() const {
  std::vector<double*> p;
  for (const auto& b : blocks_) p.push_back(b.data);
  return p;
}

bool MarginalPrior::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  return EvaluateImpl(parameters, residuals, jacobians, false);
}

bool MarginalPrior::EvaluateTangent(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
  return EvaluateImpl(parameters, residuals, jacobians, true);
}

bool MarginalPrior::EvaluateImpl(double const* const* parameters, double* residuals, double** jacobians,
                                 bool tangent) const {
  const int n = static_cast<int>(S_.cols());
  thread_local Eigen::VectorXd dx;
  thread_local std::vector<Eigen::Matrix3d> Jr_inv;
  dx.resize(n);
  Jr_inv.resize(blocks_.size());
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    const BlockInfo& b = blocks_[k];
    if (b.quaternion) {
      const Eigen::Quaterniond q = Quat(parameters[k]);
      const Eigen::Quaterniond qb = Quat(x_bar_[k].data());
      const Eigen::Vector3d d = so3::Log(qb.conjugate() * q);
      dx.segment<3>(offsets_[k]) = d;
      Jr_inv[k] = so3::RightJacobianInverse(d);
    } else {
      dx.segment(offsets_[k], b.tangent) =
          Eigen::Map<const Eigen::VectorXd>(parameters[k], b.ambient) - x_bar_[k];
    }
  }
  Eigen::Map<Eigen::VectorXd> r(residuals, num_residuals());
  r.noalias() = S_ * dx;
  r += r0_;
  if (!jacobians) return true;
  for (std::size_t k = 0; k < blocks_.size(); ++k) {
    if (!jacobians[k]) continue;
    const BlockInfo& b = blocks_[k];
    const auto cols = S_.middleCols(offsets_[k], b.tangent);
    if (b.quaternion && tangent) {
      Eigen::Map<RowMat> J(jacobians[k], num_residuals(), 3);
      J.noalias() = cols * Jr_inv[k];
    } else if (b.quaternion) {
      Eigen::Map<RowMat> J(jacobians[k], num_residuals(), b.ambient);
      J = (cols * Jr_inv[k]) * TangentLift(Quat(parameters[k]));
    } else {
      Eigen::Map<RowMat> J(jacobians[k], num_residuals(), b.ambient);
      J = cols;
    }
  }
  return true;
}

MarginalizationResult Marginalize(const std::vector<LinearTerm>& terms, const std::vector<double*>& remove,
                                  const std::function<BlockInfo(double*)>& info, double rel_eps) {
  MarginalizationResult res;
  // Column layout: removed blocks first, then the kept ones in order of appearance.
  std::map<const double*, int> column;  // block -> first column
  std::vector<BlockInfo> kept;
  int m = 0;
  for (double* b : remove) {
    const BlockInfo bi = info(b);
    if (bi.tangent == 0 || column.count(b)) continue;
    column[b] = m;
    m += bi.tangent;
  }
  int n = m;
  for (const auto& t : terms)
    for (double* b : t.blocks) {
      if (column.count(b)) continue;
      const BlockInfo bi = info(b);
      if (bi.tangent == 0) continue;
      column[b] = n;
      n += bi.tangent;
      kept.push_back(bi);
    }
  res.marginalized_dims = m;
  res.kept_dims = n - m;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);  // J^T r
  LinearizedTerm lt;
  for (const auto& t : terms) {
    if (!Linearize(t, info, &lt)) {
      ++res.dropped_terms;
      continue;
    }
    for (std::size_t a = 0; a < t.blocks.size(); ++a) {
      if (lt.J[a].size() == 0) continue;
      const int ca = column.at(t.blocks[a]);
      g.segment(ca, lt.J[a].cols()) += lt.J[a].transpose() * lt.r;
      for (std::size_t c = 0; c < t.blocks.size(); ++c) {
        if (lt.J[c].size() == 0) continue;
        const int cc = column.at(t.blocks[c]);
        H.block(ca, cc, lt.J[a].cols(), lt.J[c].cols()) += lt.J[a].transpose() * lt.J[c];
      }
    }
  }
  const int k = n - m;
  if (k == 0) return res;
  Eigen::MatrixXd Hs = H.bottomRightCorner(k, k);
  Eigen::VectorXd bs = -g.tail(k);  // b = -J^T r
  if (m > 0) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (H.topLeftCorner(m, m) + H.topLeftCorner(m, m).transpose()));
    const Eigen::VectorXd& lam = es.eigenvalues();
    const double cut = rel_eps * std::max(lam.maxCoeff(), 0.0);
    Eigen::VectorXd inv = Eigen::VectorXd::Zero(m);
    for (int i = 0; i < m; ++i)
      if (lam[i] > cut && lam[i] > 0) inv[i] = 1.0 / lam[i];
    const Eigen::MatrixXd Hmm_pinv = es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
    const Eigen::MatrixXd Hkm = H.bottomLeftCorner(k, m);
    Hs -= Hkm * Hmm_pinv * Hkm.transpose();
    bs -= Hkm * Hmm_pinv * (-g.head(m));
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Hs + Hs.transpose()));
  const Eigen::VectorXd& lam = es.eigenvalues();
  const double cut = rel_eps * std::max(lam.maxCoeff(), 0.0);
  std::vector<int> keep;
  for (int i = 0; i < k; ++i)
    if (lam[i] > cut && lam[i] > 0) keep.push_back(i);
  res.rank = static_cast<int>(keep.size());
  if (keep.empty()) return res;
  Eigen::MatrixXd S(keep.size(), k);
  Eigen::VectorXd r0(keep.size());
  for (std::size_t i = 0; i < keep.size(); ++i) {
    const double l = lam[keep[i]];
    const Eigen::VectorXd v = es.eigenvectors().col(keep[i]);
    S.row(i) = std::sqrt(l) * v.transpose();
    r0[i] = -v.dot(bs) / std::sqrt(l);
  }
  res.prior = std::make_unique<MarginalPrior>(std::move(kept), std::move(S), std::move(r0));
  return res;
}

}  // namespace kestrel
