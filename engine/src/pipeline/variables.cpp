#include "pipeline/variables.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "config/validate.hpp"
#include "kestrel/so3.hpp"

namespace kestrel {
using config::Node;

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr int kMaxVectorDim = 3;  // the fixed-lag window solver takes blocks of up to 3

std::vector<double> QuaternionFromRpyDeg(const Eigen::VectorXd& rpy) {
  const Eigen::Quaterniond q(so3::FromRollPitchYaw(rpy[0] * kDegToRad, rpy[1] * kDegToRad, rpy[2] * kDegToRad));
  return {q.x(), q.y(), q.z(), q.w()};
}
}  // namespace

ParamSchema VariableSchema() {
  ParamSchema s;
  s.Enum("type", {"vector", "rotation"}, "vector: R^dim (a bias, a lever arm, an offset); rotation: SO(3), a unit "
         "quaternion with the right perturbation (a mounting rotation)");
  s.Int("dim", "", "type vector: its dimension (1..3)").Min(1).Max(kMaxVectorDim).Optional();
  s.Vector("initial", 0, "", "type vector: the initial value, dim numbers (default zeros)").Optional();
  s.Vector("initial_rpy_deg", 3, "deg", "type rotation: the initial value as roll, pitch, yaw, R = Rz Ry Rx "
           "(default identity)").Optional();
  s.Vector("initial_quaternion", 4, "", "type rotation: the initial value as a unit quaternion x y z w").Optional();
  ParamSchema prior;
  prior.Vector("sigma", 0, "", "type vector: standard deviation per component, or one for all (the variable's "
               "units)").Broadcast().Min(0, false).Optional();
  prior.Vector("sigma_deg", 3, "deg", "type rotation: standard deviation per axis of the right perturbation, or "
               "one for all").Broadcast().Min(0, false).Optional();
  prior.Vector("mean", 0, "", "type vector: the prior's mean (default: initial)").Optional();
  prior.Vector("mean_rpy_deg", 3, "deg", "type rotation: the prior's mean (default: initial)").Optional();
  s.Struct("prior", prior, "a Gaussian prior on the variable (none: only the factors that use it inform it)")
      .Optional();
  s.Bool("fixed", "held at its initial value (not estimated)").Default(false);
  return s;
}

std::vector<VariableDecl> ParseVariables(const Node* node, DiagnosticSink& sink) {
  std::vector<VariableDecl> out;
  if (!node || node->IsNull()) return out;
  if (!node->IsMap()) {
    sink.Add(node->where, "variables", "expected a mapping of variable names to {type, ...}, found " + node->Describe());
    return out;
  }
  const ParamSchema schema = VariableSchema();
  for (const auto& e : node->entries) {
    const std::string path = "variables." + e.key;
    if (!e.value.IsMap()) {
      sink.Add(e.value.where, path, "expected a mapping {type, dim, initial, prior, fixed}, found " + e.value.Describe());
      continue;
    }
    const std::size_t before = sink.diagnostics().size();
    Params p = config::Validate(e.value, schema, path, sink);
    if (sink.diagnostics().size() != before) continue;
    VariableDecl d;
    d.where = e.value.where;
    d.info.name = e.key;
    d.info.fixed = p.Bool("fixed");
    auto fail = [&](const std::string& key, const std::string& what) {
      sink.Add(p.Has(key) ? p.Where(key) : e.value.where, path + "." + key, what);
    };
    const bool rotation = p.String("type") == "rotation";
    const std::size_t errors = sink.diagnostics().size();
    if (rotation) {
      d.info.kind = VariableKind::kRotation;
      d.info.dim = 3;
      for (const char* k : {"dim", "initial"})
        if (p.Has(k)) fail(k, std::string(k) + " is for type vector; a rotation takes initial_rpy_deg or initial_quaternion");
      if (p.Has("initial_rpy_deg") && p.Has("initial_quaternion"))
        fail("initial_quaternion", "give initial_rpy_deg or initial_quaternion, not both");
      d.initial = {0, 0, 0, 1};
      if (p.Has("initial_rpy_deg")) d.initial = QuaternionFromRpyDeg(p.Vector("initial_rpy_deg"));
      if (p.Has("initial_quaternion")) {
        const Eigen::VectorXd q = p.Vector("initial_quaternion");
        if (std::abs(q.norm() - 1.0) > 1e-6)
          fail("initial_quaternion", "not a unit quaternion (norm " + std::to_string(q.norm()) + ")");
        d.initial = {q[0] / q.norm(), q[1] / q.norm(), q[2] / q.norm(), q[3] / q.norm()};
      }
    } else {
      d.info.kind = VariableKind::kVector;
      for (const char* k : {"initial_rpy_deg", "initial_quaternion"})
        if (p.Has(k)) fail(k, std::string(k) + " is for type rotation; a vector takes initial");
      if (!p.Has("dim")) {
        fail("dim", "type vector needs its dimension (dim: 1..3)");
      } else {
        d.info.dim = p.Int("dim");
        d.initial.assign(static_cast<std::size_t>(d.info.dim), 0.0);
        if (p.Has("initial")) {
          const Eigen::VectorXd v = p.Vector("initial");
          if (v.size() != d.info.dim)
            fail("initial", "expected " + std::to_string(d.info.dim) + " numbers (dim), found " + std::to_string(v.size()));
          else
            d.initial.assign(v.data(), v.data() + v.size());
        }
      }
    }
    if (p.Has("prior") && sink.diagnostics().size() == errors) {
      const Params& pr = p.Struct("prior");
      auto pfail = [&](const std::string& key, const std::string& what) {
        sink.Add(pr.Has(key) ? pr.Where(key) : p.Where("prior"), path + ".prior." + key, what);
      };
      VariableDecl::Prior prior;
      if (rotation) {
        for (const char* k : {"sigma", "mean"})
          if (pr.Has(k)) pfail(k, std::string(k) + " is for type vector; a rotation's prior takes sigma_deg and mean_rpy_deg");
        if (!pr.Has("sigma_deg")) pfail("sigma_deg", "a rotation's prior needs sigma_deg");
        else {
          const Eigen::VectorXd s = pr.Vector("sigma_deg") * kDegToRad;
          prior.sigma.assign(s.data(), s.data() + s.size());
        }
        prior.mean = pr.Has("mean_rpy_deg") ? QuaternionFromRpyDeg(pr.Vector("mean_rpy_deg")) : d.initial;
      } else {
        for (const char* k : {"sigma_deg", "mean_rpy_deg"})
          if (pr.Has(k)) pfail(k, std::string(k) + " is for type rotation; a vector's prior takes sigma and mean");
        if (!pr.Has("sigma")) {
          pfail("sigma", "a vector's prior needs sigma");
        } else {
          const Eigen::VectorXd s = pr.Vector("sigma");
          if (s.size() != 1 && s.size() != d.info.dim)
            pfail("sigma", "expected " + std::to_string(d.info.dim) + " numbers (dim) or one for all, found " +
                               std::to_string(s.size()));
          prior.sigma.assign(static_cast<std::size_t>(d.info.dim), s[0]);
          if (s.size() == d.info.dim) prior.sigma.assign(s.data(), s.data() + s.size());
        }
        prior.mean = d.initial;
        if (pr.Has("mean")) {
          const Eigen::VectorXd m = pr.Vector("mean");
          if (m.size() != d.info.dim)
            pfail("mean", "expected " + std::to_string(d.info.dim) + " numbers (dim), found " + std::to_string(m.size()));
          else
            prior.mean.assign(m.data(), m.data() + m.size());
        }
      }
      d.prior = std::move(prior);
    }
    if (d.info.fixed && d.prior) fail("fixed", "a fixed variable takes no prior (it is not estimated)");
    if (sink.diagnostics().size() == errors) out.push_back(std::move(d));
  }
  return out;
}

VariableDecl VariableFromRequest(const VariableRequest& r, const std::string& instance) {
  auto fail = [&](const std::string& what) {
    throw PluginError("factor '" + instance + "': DeclareVariable('" + r.name + "'): " + what);
  };
  if (r.name.empty() || r.name.size() > 64 ||
      r.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos)
    fail("a name is 1 to 64 characters of a-z, 0-9 and _");
  VariableDecl d;
  d.info.name = instance + "." + r.name;
  d.info.kind = r.kind;
  const bool rotation = r.kind == VariableKind::kRotation;
  d.info.dim = rotation ? 3 : r.dim;
  if (!rotation && (r.dim < 1 || r.dim > 3)) fail("a vector's dim is 1..3, not " + std::to_string(r.dim));
  const std::size_t ambient = rotation ? 4 : static_cast<std::size_t>(d.info.dim);
  d.initial = r.initial;
  if (d.initial.empty()) {
    d.initial.assign(ambient, 0.0);
    if (rotation) d.initial[3] = 1.0;
  }
  if (d.initial.size() != ambient)
    fail(std::to_string(r.initial.size()) + " initial values; expected " + std::to_string(ambient));
  for (double v : d.initial)
    if (!std::isfinite(v)) fail("an initial value is not finite");
  if (rotation) {
    const Eigen::Vector4d q(d.initial[0], d.initial[1], d.initial[2], d.initial[3]);
    if (std::abs(q.norm() - 1.0) > 1e-6) fail("the initial quaternion is not unit (norm " + std::to_string(q.norm()) + ")");
  }
  if (!r.prior_sigma.empty()) {
    if (static_cast<int>(r.prior_sigma.size()) != d.info.dim)
      fail(std::to_string(r.prior_sigma.size()) + " prior sigmas; expected " + std::to_string(d.info.dim));
    for (double sigma : r.prior_sigma)
      if (!(std::isfinite(sigma) && sigma > 0)) fail("a prior sigma is not a finite number > 0");
    d.prior = VariableDecl::Prior{d.initial, r.prior_sigma};
  }
  return d;
}

}  // namespace kestrel
