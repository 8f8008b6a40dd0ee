// A plugin the engine's build knows nothing about: built by the tests into a
// folder of its own and loaded from a pipeline's plugin_paths. It pins the
// position of every state of its body to a configured point.
#include "kestrel/plugin.hpp"

namespace {

class PinResidual final : public kestrel::StateResidual {
 public:
  PinResidual(Eigen::Vector3d c, double sigma) : c_(std::move(c)), sigma_(sigma) {}
  int Dimension() const override { return 3; }
  int NumStates() const override { return 1; }
  bool Evaluate(const kestrel::NavState* const* x, double* r, double* const* J) const override {
    Eigen::Map<Eigen::Vector3d>(r, 3) = (x[0]->p_W - c_) / sigma_;
    if (J && J[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 15, Eigen::RowMajor>> j(J[0]);
      j.setZero();
      j.block<3, 3>(0, kestrel::NavState::kP).setIdentity();
      j /= sigma_;
    }
    return true;
  }

 private:
  Eigen::Vector3d c_;
  double sigma_;
};

class ConstantPosition final : public kestrel::FactorPlugin {
 public:
  explicit ConstantPosition(const kestrel::FactorSetup& s)
      : body_(s.body_ids.at(0)), c_(s.params.Vector3("position")), sigma_(s.params.Double("sigma")) {}
  void OnMeasurement(const kestrel::Measurement&, kestrel::FactorContext&) override {}
  void OnNewState(const kestrel::StateInfo& s, kestrel::FactorContext& ctx) override {
    if (s.ref.body == body_) ctx.AddOn({s.ref}, std::make_unique<PinResidual>(c_, sigma_), nullptr);
  }

 private:
  int body_;
  Eigen::Vector3d c_;
  double sigma_;
};

kestrel::PluginDescriptor Describe() {
  kestrel::PluginDescriptor d;
  d.name = "test_constant_position";
  d.version = "0.0.1";
  d.role = kestrel::PluginRole::kFactor;
  d.summary = "test plugin: pins every state's position";
  d.schema.Vector("position", 3, "m", "the point").Default({0, 0, 0});
  d.schema.Double("sigma", "m", "standard deviation").Default(0.01).Min(0, false);
  d.make_factor = [](const kestrel::FactorSetup& s) { return std::make_unique<ConstantPosition>(s); };
  return d;
}

}  // namespace

KESTREL_PLUGIN(Describe)
