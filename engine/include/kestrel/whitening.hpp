// Whitening by a full covariance, for factors that take their noise from the
// message (`sigma_from: message`): the square-root information W, W^T W = C^-1.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>

#include "kestrel/error.hpp"
#include "kestrel/params.hpp"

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

/// The configured noise of a factor that offers `sigma_from: config | message`:
/// exactly one of the `sigma_key` parameter and `sigma_from: message` must be
/// given (else a ConfigError at the key). Returns the per-axis sigmas times
/// `scale` (e.g. degrees to radians), or nullopt with `sigma_from: message`.
/// `what` names the message in the error ("message", "fix"); `unit` is shown
/// beside the key ("m", "m/s"; "" none).
inline std::optional<Eigen::Vector3d> ConfiguredSigma(const Params& p, const std::string& sigma_key,
                                                      const std::string& unit, double scale = 1.0,
                                                      const std::string& what = "message") {
  const bool from_message = p.String("sigma_from") == "message";
  if (!from_message && !p.Has(sigma_key))
    p.Fail(sigma_key, "give " + sigma_key + (unit.empty() ? "" : " (" + unit + ")") + ", or sigma_from: message to use each " +
                          what + "'s covariance");
  if (from_message && p.Has(sigma_key)) p.Fail(sigma_key, "give " + sigma_key + " or sigma_from: message, not both");
  if (from_message) return std::nullopt;
  return Eigen::Vector3d(p.Vector3(sigma_key) * scale);
}

/// The reason a factor with `sigma_from: message` skips a message without a covariance.
inline constexpr char kNoMessageCovariance[] = "no covariance in the message (sigma_from: message)";

}  // namespace kestrel
