#include "pipeline/frames.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "config/validate.hpp"
#include "kestrel/so3.hpp"

namespace kestrel {
using config::Node;

namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
/// How far from unit length or orthonormal a typed rotation may be (four
/// significant digits: 0.7071 gives 2e-5) before it is an error; within it,
/// the rotation is normalised.
constexpr double kRotationTolerance = 1e-3;

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "none" : s;
}

}  // namespace

std::string NormalizeFrameId(const std::string& id) {
  return !id.empty() && id.front() == '/' ? id.substr(1) : id;
}

ParamSchema FrameTree::EntrySchema() {
  ParamSchema s;
  s.String("parent", "the frame this one is fixed in: another declared frame or a body's frame (bodies.X.frame)");
  s.Vector("rotation_rpy_deg", 3, "deg",
           "roll, pitch, yaw of R_parent<-frame, R = Rz(yaw) Ry(pitch) Rx(roll) (the URDF/tf convention; "
           "static_transform_publisher takes them as yaw pitch roll)")
      .Optional();
  s.Vector("rotation_quaternion", 4, "", "R_parent<-frame as a unit quaternion x y z w (Hamilton)").Optional();
  s.Vector("rotation_matrix", 9, "", "R_parent<-frame, row-major, orthonormal with determinant +1").Optional();
  s.Vector("translation", 3, "m", "the frame's origin in the parent frame").Default({0, 0, 0});
  return s;
}

FrameTree FrameTree::Parse(const Node* frames, const std::vector<std::string>& body_frames, DiagnosticSink& sink) {
  FrameTree tree;
  tree.body_frames_ = body_frames;
  if (!frames || frames->IsNull()) return tree;
  if (!frames->IsMap()) {
    sink.Add(frames->where, "frames", "expected a mapping of frame names to {parent, rotation_..., translation}, found " +
                                          frames->Describe());
    return tree;
  }
  const std::set<std::string> roots(body_frames.begin(), body_frames.end());
  const ParamSchema schema = EntrySchema();
  for (const auto& e : frames->entries) {
    const std::string path = "frames." + e.key;
    FrameDecl f;
    f.name = NormalizeFrameId(e.key);
    f.where = e.value.where;
    if (tree.frames_.count(f.name)) {
      sink.Add(e.value.where, path, "frame '" + f.name + "' is declared twice (a leading '/' is ignored)");
      continue;
    }
    if (roots.count(f.name)) {
      sink.Add(e.value.where, path,
               "'" + f.name + "' is a body's frame: body frames are the roots of the frame tree; declare the "
               "sensor frames fixed in it");
      continue;
    }
    if (!e.value.IsMap()) {
      sink.Add(e.value.where, path, "expected a mapping {parent, rotation_..., translation}, found " + e.value.Describe());
      continue;
    }
    const std::size_t before = sink.diagnostics().size();
    Params p = config::Validate(e.value, schema, path, sink);
    if (sink.diagnostics().size() != before) continue;
    f.parent = NormalizeFrameId(p.String("parent"));
    const int given = p.Has("rotation_rpy_deg") + p.Has("rotation_quaternion") + p.Has("rotation_matrix");
    if (given > 1) {
      sink.Add(e.value.where, path, "give one of rotation_rpy_deg, rotation_quaternion, rotation_matrix, not " +
                                        std::to_string(given));
      continue;
    }
    if (p.Has("rotation_rpy_deg")) {
      const Eigen::Vector3d rpy = p.Vector3("rotation_rpy_deg") * kDegToRad;
      f.q_PF = Eigen::Quaterniond(so3::FromRollPitchYaw(rpy.x(), rpy.y(), rpy.z()));
    } else if (p.Has("rotation_quaternion")) {
      const Eigen::VectorXd q = p.Vector("rotation_quaternion");
      const double norm = q.norm();
      if (std::abs(norm - 1.0) > kRotationTolerance) {
        sink.Add(e.value.Find("rotation_quaternion")->where, path + ".rotation_quaternion",
                 "not a unit quaternion: its norm is " + config::ShortNumber(norm) + " (x y z w order)");
        continue;
      }
      f.q_PF = Eigen::Quaterniond(q(3), q(0), q(1), q(2)).normalized();
    } else if (p.Has("rotation_matrix")) {
      const Eigen::VectorXd v = p.Vector("rotation_matrix");
      Eigen::Matrix3d R;
      R << v(0), v(1), v(2), v(3), v(4), v(5), v(6), v(7), v(8);
      const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      if (off > kRotationTolerance || R.determinant() < 0) {
        sink.Add(e.value.Find("rotation_matrix")->where, path + ".rotation_matrix",
                 R.determinant() < 0 ? "not a rotation: its determinant is " + config::ShortNumber(R.determinant()) +
                                           " (a reflection; a right-handed frame has +1)"
                                     : "not orthonormal: R^T R differs from I by " + config::ShortNumber(off));
        continue;
      }
      f.q_PF = Eigen::Quaterniond(R).normalized();
    }
    f.t_PF = p.Vector3("translation");
    tree.frames_[f.name] = f;
  }
  // Every parent is declared or a root, and no chain loops.
  std::vector<std::string> known = body_frames;
  for (const auto& kv : tree.frames_) known.push_back(kv.first);
  for (const auto& kv : tree.frames_) {
    const FrameDecl& f = kv.second;
    if (!roots.count(f.parent) && !tree.frames_.count(f.parent)) {
      sink.Add(f.where, "frames." + f.name + ".parent",
               "no frame named '" + f.parent + "'" + config::DidYouMean(f.parent, known) +
                   "; declared frames and body frames: " + Join(known));
      continue;
    }
    std::vector<std::string> chain = {f.name};
    std::string at = f.parent;
    while (tree.frames_.count(at) && !roots.count(at)) {
      if (std::find(chain.begin(), chain.end(), at) != chain.end()) {
        std::string cycle;
        for (const auto& c : chain) cycle += c + " -> ";
        sink.Add(f.where, "frames." + f.name + ".parent",
                 "transform cycle: " + cycle + at + " (every chain must end at a body's frame)");
        break;
      }
      chain.push_back(at);
      at = tree.frames_.at(at).parent;
    }
  }
  return tree;
}

std::optional<SensorFrame> FrameTree::Resolve(const std::string& frame_in, const std::vector<std::string>& bodies,
                                              std::string* why) const {
  const std::string frame = NormalizeFrameId(frame_in);
  SensorFrame out;
  out.name = frame;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  std::string at = frame;
  for (std::size_t guard = 0; guard <= frames_.size(); ++guard) {
    auto b = std::find(bodies.begin(), bodies.end(), at);
    if (b != bodies.end()) {
      out.body_frame = at;
      out.body = static_cast<int>(b - bodies.begin());
      out.q_BS = q.normalized();
      out.t_BS = t;
      return out;
    }
    if (std::find(body_frames_.begin(), body_frames_.end(), at) != body_frames_.end()) {
      *why = "frame '" + frame + "' is fixed in '" + at + "', the frame of a body this instance does not act on (" +
             Join(bodies) + ")";
      return std::nullopt;
    }
    auto it = frames_.find(at);
    if (it == frames_.end()) {
      std::vector<std::string> known = body_frames_;
      for (const auto& kv : frames_) known.push_back(kv.first);
      *why = "no frame named '" + at + "'" + config::DidYouMean(at, known) +
             " is declared: add frames." + at + ": {parent: <a body frame: " + Join(bodies) +
             ">, rotation_rpy_deg: [...], translation: [...]} (declared: " + Join(known) + ")";
      return std::nullopt;
    }
    // x_parent = R_PF x_F + t_PF, and x_F = q x_S + t: compose.
    t = it->second.q_PF * t + it->second.t_PF;
    q = it->second.q_PF * q;
    at = it->second.parent;
  }
  *why = "frame '" + frame + "' is in a transform cycle";
  return std::nullopt;
}

}  // namespace kestrel
