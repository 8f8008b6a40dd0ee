// Plugin "gnss_position": geodetic fixes (latitude, longitude, altitude) as
// position priors in a local Cartesian world frame (GeographicLib's
// LocalCartesian: ENU about an origin, or NED), with the antenna's lever arm.
#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <optional>

#include "kestrel/plugin.hpp"
#include "kestrel/whitening.hpp"
#include "position_prior/position_residual.hpp"

namespace {

int StatusRank(const std::string& s) {
  if (s == "no_fix") return -1;
  if (s == "sbas_fix") return 1;
  if (s == "gbas_fix") return 2;
  return 0;  // "fix", or not given (a CSV file without a status)
}

class GnssPosition final : public kestrel::FactorPlugin {
 public:
  explicit GnssPosition(const kestrel::FactorSetup& s)
      : body_(s.body_ids.at(0)),
        ned_(s.params.String("frame") == "ned"),
        from_message_(s.params.String("sigma_from") == "message"),
        min_status_(StatusRank(s.params.String("min_status"))) {
    if (s.body_ids.size() != 1) s.params.Fail("frame", "gnss_position acts on one body (body: <name>)");
    if (auto sigma = kestrel::ConfiguredSigma(s.params, "sigma", "m", 1.0, "fix")) sigma_ = *sigma;
    if (s.params.Has("origin")) {
      const Eigen::Vector3d o = s.params.Vector3("origin");
      if (!(std::abs(o.x()) <= 90 && std::abs(o.y()) <= 180))
        s.params.Fail("origin", "expected [latitude deg in [-90, 90], longitude deg in [-180, 180], altitude m]");
      local_.emplace(o.x(), o.y(), o.z());
    }
    if (s.sensor_frame) lever_arm_ = s.sensor_frame->t_BS;
  }

  void OnMeasurement(const kestrel::Measurement& m, kestrel::FactorContext& ctx) override {
    if (StatusRank(m.label) < min_status_) {
      ctx.Skip(m, "fix status " + (m.label.empty() ? std::string("fix") : m.label) + " below min_status");
      return;
    }
    const double lat = m.values(0), lon = m.values(1), alt = m.values(2);
    if (!(std::abs(lat) <= 90 && std::abs(lon) <= 180))
      throw kestrel::DataError(m.origin + ": latitude " + std::to_string(lat) + ", longitude " + std::to_string(lon) +
                               " are not degrees in [-90, 90] x [-180, 180]");
    if (!local_) local_.emplace(lat, lon, alt);  // the first accepted fix is the world's origin
    double e = 0, n = 0, u = 0;
    local_->Forward(lat, lon, alt, e, n, u);
    const Eigen::Vector3d z = ned_ ? Eigen::Vector3d(n, e, -u) : Eigen::Vector3d(e, n, u);
    auto r = std::make_unique<kestrel::position_prior::PositionResidual>(z, lever_arm_, sigma_);
    if (from_message_) {
      if (!m.covariance) {
        ctx.Skip(m, "no covariance in the fix (covariance type unknown; sigma_from: message)");
        return;
      }
      Eigen::Matrix3d C = *m.covariance;  // ENU, m^2 (sensor_msgs/NavSatFix)
      if (ned_) {
        Eigen::Matrix3d P;
        P << 0, 1, 0, 1, 0, 0, 0, 0, -1;
        C = P * C * P.transpose();
      }
      r->SetSqrtInformation(kestrel::SqrtInformation(C, 3, m.origin));
    }
    ctx.AddAt(m.stamp, {body_}, std::move(r), &m);
  }

 private:
  int body_;
  bool ned_, from_message_;
  int min_status_;
  Eigen::Vector3d sigma_ = Eigen::Vector3d::Ones();
  Eigen::Vector3d lever_arm_ = Eigen::Vector3d::Zero();
  std::optional<GeographicLib::LocalCartesian> local_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "gnss_position";
  d.version = "1.0.0";
  d.role = kestrel::PluginRole::kFactor;
  d.summary = "geodetic fixes (sensor_msgs/NavSatFix, lat/lon/alt columns) as positions in a local ENU or NED frame";
  d.accepted_types = {"geodetic"};
  d.takes_sensor_frame = true;
  d.description = R"(Each fix (latitude, longitude in degrees, altitude in metres above the WGS-84
ellipsoid) is converted to the local Cartesian frame about `origin` (GeographicLib's
`LocalCartesian`: east, north, up; with `frame: ned`, north, east, down) and applied as the
position prior `r = W (p_W + R_WB t_BS - z)`, `t_BS` the antenna's position in the body
frame from the instance's `sensor_frame:` (declare the antenna under `frames:`).

- `origin`: `[lat, lon, alt]` of the world frame's origin; without it, the first accepted fix
  is the origin, so the world frame starts at the antenna's first position. Give it when the
  body's first state is not at the first fix, or when runs must share a frame.
- `frame` must name the pipeline's world frame (`frame:` at the top; gravity and the other
  factors agree with it).
- Status (`sensor_msgs/NavSatStatus`, in the measurement's label: `no_fix`, `fix`, `sbas_fix`,
  `gbas_fix`): fixes below `min_status` are skipped and counted. A source without a status
  (a CSV file) gives `fix`.
- Noise: `sigma` (m, per axis of the world frame), or `sigma_from: message`, the fix's
  `position_covariance` (ENU, m^2; turned to NED for `frame: ned`); a fix whose covariance type
  is unknown is then skipped and counted.)";
  d.schema.Vector("sigma", 3, "m", "standard deviation per world axis, or one for all").Broadcast().Min(0, false).Optional();
  d.schema.Enum("sigma_from", {"config", "message"}, "config: `sigma`; message: each fix's position_covariance")
      .Default("config");
  d.schema.Enum("frame", {"enu", "ned"}, "the world frame the fixes are converted to (the pipeline's `frame:`)")
      .Default("enu");
  d.schema.Vector("origin", 3, "deg, deg, m", "latitude, longitude, altitude of the world origin (default: the first accepted fix)")
      .Optional();
  d.schema.Enum("min_status", {"fix", "sbas_fix", "gbas_fix"}, "the lowest fix status used").Default("fix");
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<GnssPosition>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
