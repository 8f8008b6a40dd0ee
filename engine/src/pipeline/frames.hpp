// The pipeline's `frames:` section: static transforms from sensor frames to
// body frames (docs/pipeline.md, "Frames and extrinsics"), and their
// resolution to the SensorFrame a plugin receives.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "config/config_node.hpp"
#include "kestrel/error.hpp"
#include "kestrel/params.hpp"
#include "kestrel/sensor_frame.hpp"

namespace kestrel {

/// One declared frame: x_parent = R x_frame + t.
struct FrameDecl {
  std::string name;
  std::string parent;
  Eigen::Quaterniond q_PF = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t_PF = Eigen::Vector3d::Zero();
  SourceLocation where;
};

class FrameTree {
 public:
  /// Reads `frames:` (may be nullptr); `body_frames` are the bodies' frames,
  /// the roots every chain must reach. Every problem goes to `sink`.
  static FrameTree Parse(const config::Node* frames, const std::vector<std::string>& body_frames,
                         DiagnosticSink& sink);

  /// `frame` resolved to one of `bodies` (frame names, in the instance's body
  /// order): the composition of the transforms from `frame` up to the first
  /// body frame met. `frame` may itself be one of them (identity). Empty, with
  /// the reason in *why, when the chain is undeclared, or ends at a body
  /// frame not in `bodies`.
  std::optional<SensorFrame> Resolve(const std::string& frame, const std::vector<std::string>& bodies,
                                     std::string* why) const;

  const std::map<std::string, FrameDecl>& frames() const { return frames_; }

  /// The schema of one entry (docs and `kestrel schema`).
  static ParamSchema EntrySchema();

 private:
  std::map<std::string, FrameDecl> frames_;
  std::vector<std::string> body_frames_;
};

/// A frame id as ROS writes it, without the leading '/' of tf1 names.
std::string NormalizeFrameId(const std::string& id);

}  // namespace kestrel
