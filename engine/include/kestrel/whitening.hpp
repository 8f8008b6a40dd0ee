// Whitening by a full covariance, for factors that take their noise from the
// message (`sigma_from: message`): the square-root information W, W^T W = C^-1.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <string>

#include "kestrel/error.hpp"

namespace kestrel {

/// W = L^-1 with C = L L^T, so that |W (h - z)|^2 is the Mahalanobis distance.
/// Throws DataError naming `what` (e.g. the message's origin) when C is not a
/// finite, symmetric, positive-definite matrix of size n.
inline Eigen::MatrixXd SqrtInformation(const Eigen::MatrixXd& C, int n, const std::string& what) {
  if (C.rows() != n || C.cols() != n)
    throw DataError(what + ": expected a " + std::to_string(n) + "x" + std::to_string(n) + " covariance, the message has " +
                    std::to_string(C.rows()) + "x" + std::to_string(C.cols()));
  if (!C.allFinite()) throw DataError(what + ": the message's covariance is not finite");
  const double scale = C.cwiseAbs().maxCoeff();
  if (!((C - C.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale))
    throw DataError(what + ": the message's covariance is not symmetric");
  Eigen::LLT<Eigen::MatrixXd> llt(C);
  if (llt.info() != Eigen::Success || !(llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 0))
    throw DataError(what + ": the message's covariance is not positive definite (a zero or negative variance); "
                           "use sigma: instead of sigma_from: message for this topic");
  Eigen::MatrixXd W = llt.matrixL().solve(Eigen::MatrixXd::Identity(n, n));
  return W;
}

/// The diagonal square-root information of per-axis sigmas.
inline Eigen::MatrixXd SqrtInformationFromSigma(const Eigen::VectorXd& sigma) {
  return sigma.cwiseInverse().asDiagonal();
}

}  // namespace kestrel
