// The static transform from a sensor's frame to the frame of the body it is
// mounted on, as the pipeline's `frames:` section declares it (docs/pipeline.md,
// "Frames and extrinsics"; conventions in docs/math.md section 9).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

namespace kestrel {

/// x_B = R_BS x_S + t_BS: a vector measured in the sensor frame S, expressed in
/// the body frame B; t_BS is the sensor's origin in B (the lever arm).
struct SensorFrame {
  std::string name;        ///< the sensor frame, e.g. "imu_link"
  std::string body_frame;  ///< the body's frame it resolves to, e.g. "base_link"
  int body = 0;            ///< which of the instance's bodies (index into FactorSetup::bodies)
  Eigen::Quaterniond q_BS = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t_BS = Eigen::Vector3d::Zero();  ///< m

  Eigen::Matrix3d R_BS() const { return q_BS.toRotationMatrix(); }
  bool HasRotation() const { return q_BS.angularDistance(Eigen::Quaterniond::Identity()) > 1e-15; }
  bool HasLeverArm() const { return t_BS.squaredNorm() > 0; }
};

}  // namespace kestrel
