// The engine's adapter to Ceres: the quaternion manifold, the tangent lift,
// the chain rule through predictions, and the first-state prior.
#include <gtest/gtest.h>

#include "estimation/state_prior.hpp"
#include "graph/right_quaternion_manifold.hpp"
#include "graph/state_blocks.hpp"
#include "graph/state_cost.hpp"
#include "kestrel/so3.hpp"
#include "kestrel/testing/jacobian_check.hpp"

namespace kestrel {
namespace {

using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

TEST(RightQuaternionManifold, PlusIsRightMultiplicationByExp) {
  RightQuaternionManifold m;
  Eigen::Quaterniond q(so3::Exp(Eigen::Vector3d(0.3, -0.2, 0.5)));
  Eigen::Vector3d d(0.01, 0.02, -0.03);
  Eigen::Quaterniond out;
  m.Plus(q.coeffs().data(), d.data(), out.coeffs().data());
  EXPECT_TRUE(out.isApprox(q * so3::ExpQ(d), 1e-12));
  Eigen::Vector3d back;
  m.Minus(out.coeffs().data(), q.coeffs().data(), back.data());
  EXPECT_LT((back - d).norm(), 1e-12);
}

TEST(RightQuaternionManifold, PlusJacobianMatchesNumericAndLiftInvertsIt) {
  RightQuaternionManifold m;
  Eigen::Quaterniond q(so3::Exp(Eigen::Vector3d(-0.7, 0.4, 1.1)));
  Eigen::Matrix<double, 4, 3, Eigen::RowMajor> J;
  m.PlusJacobian(q.coeffs().data(), J.data());
  const double h = 1e-7;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    d[k] = h;
    Eigen::Quaterniond a, b;
    m.Plus(q.coeffs().data(), d.data(), a.coeffs().data());
    d[k] = -h;
    m.Plus(q.coeffs().data(), d.data(), b.coeffs().data());
    Eigen::Vector4d num = (a.coeffs() - b.coeffs()) / (2 * h);
    EXPECT_LT((num - J.col(k)).norm(), 1e-8);
  }
  Eigen::Matrix3d I = TangentLift(q) * J;
  EXPECT_TRUE(I.isApprox(Eigen::Matrix3d::Identity(), 1e-12));
}

// A residual on two states whose second state goes through a predictor.
class TwoStateResidual final : public StateResidual {
 public:
  int Dimension() const override { return 6; }
  int NumStates() const override { return 2; }
  bool Evaluate(const NavState* const* x, double* r, double* const* J) const override {
    Eigen::Map<Eigen::Matrix<double, 6, 1>> res(r);
    res.head<3>() = x[0]->R_WB().transpose() * (x[1]->p_W - x[0]->p_W);
    res.tail<3>() = so3::Log(Eigen::Quaterniond(x[0]->q_WB.conjugate() * x[1]->q_WB)) + x[1]->bg;
    if (J) {
      const Eigen::Matrix3d R0 = x[0]->R_WB();
      const Eigen::Vector3d phi = res.tail<3>() - x[1]->bg;
      const Eigen::Matrix3d Jinv = so3::RightJacobianInverse(phi);
      const Eigen::Matrix3d R01 = (x[0]->q_WB.conjugate() * x[1]->q_WB).toRotationMatrix();
      if (J[0]) {
        Eigen::Map<Eigen::Matrix<double, 6, 15, Eigen::RowMajor>> j(J[0]);
        j.setZero();
        j.block<3, 3>(0, 0) = so3::Skew(R0.transpose() * (x[1]->p_W - x[0]->p_W));
        j.block<3, 3>(0, 3) = -R0.transpose();
        j.block<3, 3>(3, 0) = -Jinv * R01.transpose();
      }
      if (J[1]) {
        Eigen::Map<Eigen::Matrix<double, 6, 15, Eigen::RowMajor>> j(J[1]);
        j.setZero();
        j.block<3, 3>(0, 3) = R0.transpose();
        j.block<3, 3>(3, 0) = Jinv;
        j.block<3, 3>(3, 12).setIdentity();
      }
    }
    return true;
  }
};

// x_t = x_a moved by a constant-velocity step with a rotation, with its Jacobian.
class ConstantVelocityPredictor final : public StatePredictor {
 public:
  bool Predict(const NavState& a, NavState* t, double* J) const override {
    const double dt = 0.3;
    const Eigen::Vector3d w(0.1, -0.2, 0.3);
    *t = a;
    t->q_WB = a.q_WB * so3::ExpQ(w * dt);
    t->p_W = a.p_W + a.v_W * dt;
    if (J) {
      Eigen::Map<NavState::Jacobian> j(J);
      j.setIdentity();
      j.block<3, 3>(0, 0) = so3::Exp(w * dt).transpose();
      j.block<3, 3>(3, 6) = Eigen::Matrix3d::Identity() * dt;
    }
    return true;
  }
};

TEST(StateCost, JacobiansOnParameterBlocksMatchNumericThroughThePredictor) {
  auto residual = std::make_shared<TwoStateResidual>();
  NavState a = testing::RandomState(3), b = testing::RandomState(4);
  ASSERT_TRUE(testing::CheckJacobians(*residual, {a, b}).ok);  // the residual itself is right
  std::vector<StateCost::Slot> slots(2);
  slots[1].predictor = std::make_shared<ConstantVelocityPredictor>();
  StateCost cost(residual, slots);
  StateBlocks sa, sb;
  sa.Set(a);
  sb.Set(b);
  std::vector<double*> params;
  for (int k = 0; k < 5; ++k) params.push_back(sa.Block(k));
  for (int k = 0; k < 5; ++k) params.push_back(sb.Block(k));
  std::vector<RowMat> J(10);
  std::vector<double*> Jp(10);
  for (int k = 0; k < 10; ++k) {
    J[k].setZero(6, StateBlocks::kAmbientSizes[k % 5]);
    Jp[k] = J[k].data();
  }
  Eigen::Matrix<double, 6, 1> r0;
  ASSERT_TRUE(cost.Evaluate(params.data(), r0.data(), Jp.data()));
  // Numeric: perturb each state in its tangent space; compare with J_ambient * PlusJacobian.
  RightQuaternionManifold m;
  const double h = 1e-6;
  for (int s = 0; s < 2; ++s) {
    StateBlocks& blk = s == 0 ? sa : sb;
    const NavState x0 = blk.Get();
    for (int i = 0; i < 15; ++i) {
      NavState::Tangent d = NavState::Tangent::Zero();
      d[i] = h;
      Eigen::Matrix<double, 6, 1> rp, rm;
      blk.Set(x0.Plus(d));
      cost.Evaluate(params.data(), rp.data(), nullptr);
      blk.Set(x0.Plus(-d));
      cost.Evaluate(params.data(), rm.data(), nullptr);
      blk.Set(x0);
      Eigen::Matrix<double, 6, 1> num = (rp - rm) / (2 * h);
      Eigen::Matrix<double, 6, 1> ana;
      const int block = i / 3, col = i % 3;
      if (block == 0) {
        Eigen::Matrix<double, 4, 3, Eigen::RowMajor> P;
        m.PlusJacobian(blk.q, P.data());
        ana = (J[5 * s] * P).col(col);
      } else {
        ana = J[5 * s + block].col(col);
      }
      EXPECT_LT((num - ana).norm(), 1e-6 * std::max(1.0, num.norm())) << "state " << s << " tangent " << i;
    }
  }
}

// Numeric Jacobian of a StateCost over all its base states, compared with the
// analytic ambient Jacobians mapped back to the tangent space.
void CheckCostJacobians(StateCost& cost, std::vector<StateBlocks>& blocks) {
  const int rows = cost.num_residuals();
  std::vector<double*> params;
  for (auto& b : blocks)
    for (int k = 0; k < 5; ++k) params.push_back(b.Block(k));
  std::vector<RowMat> J(params.size());
  std::vector<double*> Jp(params.size());
  for (std::size_t k = 0; k < params.size(); ++k) {
    J[k].setZero(rows, StateBlocks::kAmbientSizes[k % 5]);
    Jp[k] = J[k].data();
  }
  Eigen::VectorXd r0(rows);
  ASSERT_TRUE(cost.Evaluate(params.data(), r0.data(), Jp.data()));
  RightQuaternionManifold m;
  const double h = 1e-6;
  for (std::size_t s = 0; s < blocks.size(); ++s) {
    const NavState x0 = blocks[s].Get();
    for (int i = 0; i < 15; ++i) {
      NavState::Tangent d = NavState::Tangent::Zero();
      d[i] = h;
      Eigen::VectorXd rp(rows), rm(rows);
      blocks[s].Set(x0.Plus(d));
      cost.Evaluate(params.data(), rp.data(), nullptr);
      blocks[s].Set(x0.Plus(-d));
      cost.Evaluate(params.data(), rm.data(), nullptr);
      blocks[s].Set(x0);
      Eigen::VectorXd num = (rp - rm) / (2 * h), ana;
      const int block = i / 3, col = i % 3;
      if (block == 0) {
        Eigen::Matrix<double, 4, 3, Eigen::RowMajor> P;
        m.PlusJacobian(blocks[s].q, P.data());
        ana = (J[5 * s] * P).col(col);
      } else {
        ana = J[5 * s + block].col(col);
      }
      EXPECT_LT((num - ana).norm(), 1e-6 * std::max(1.0, num.norm())) << "base " << s << " tangent " << i;
    }
  }
}

TEST(StateCost, InterpolatedSlotBetweenTwoStates) {
  auto residual = std::make_shared<TwoStateResidual>();
  std::vector<StateCost::Slot> slots(2);
  slots[0].predictor = std::make_shared<ConstantVelocityPredictor>();
  slots[1].bases = 2;
  slots[1].alpha = 0.3;
  StateCost cost(residual, slots);
  EXPECT_EQ(cost.NumBases(), 3);
  EXPECT_EQ(cost.parameter_block_sizes().size(), 15u);
  std::vector<StateBlocks> blocks(3);
  for (int k = 0; k < 3; ++k) blocks[k].Set(testing::RandomState(20 + k));
  CheckCostJacobians(cost, blocks);
  slots[1].alpha = 0.8;
  StateCost cost2(residual, slots);
  CheckCostJacobians(cost2, blocks);
}

// EvaluateTangent (graph/tangent_cost.hpp): the same residual as Evaluate, and
// rows x 3 Jacobians that match central differences in each block's tangent
// (q [+] d = q Exp(d)) directly; a block whose Jacobian is not asked for is
// left untouched.
void CheckTangentJacobians(StateCost& cost, std::vector<StateBlocks>& blocks) {
  const int rows = cost.num_residuals();
  std::vector<double*> params;
  for (auto& b : blocks)
    for (int k = 0; k < 5; ++k) params.push_back(b.Block(k));
  std::vector<RowMat> J(params.size());
  std::vector<double*> Jp(params.size());
  for (std::size_t k = 0; k < params.size(); ++k) {
    J[k].setConstant(rows, 3, 7.0);
    Jp[k] = k == 2 ? nullptr : J[k].data();  // the first state's velocity: not wanted
  }
  Eigen::VectorXd r_tangent(rows), r_ambient(rows);
  ASSERT_TRUE(cost.EvaluateTangent(params.data(), r_tangent.data(), Jp.data()));
  ASSERT_TRUE(cost.Evaluate(params.data(), r_ambient.data(), nullptr));
  EXPECT_EQ((r_tangent - r_ambient).norm(), 0.0);
  EXPECT_TRUE((J[2].array() == 7.0).all());
  const double h = 1e-6;
  for (std::size_t s = 0; s < blocks.size(); ++s) {
    const NavState x0 = blocks[s].Get();
    for (int i = 0; i < 15; ++i) {
      const int block = i / 3, col = i % 3;
      if (5 * s + block == 2) continue;
      NavState::Tangent d = NavState::Tangent::Zero();
      d[i] = h;
      Eigen::VectorXd rp(rows), rm(rows);
      blocks[s].Set(x0.Plus(d));
      cost.Evaluate(params.data(), rp.data(), nullptr);
      blocks[s].Set(x0.Plus(-d));
      cost.Evaluate(params.data(), rm.data(), nullptr);
      blocks[s].Set(x0);
      const Eigen::VectorXd num = (rp - rm) / (2 * h);
      const Eigen::VectorXd ana = J[5 * s + block].col(col);
      EXPECT_LT((num - ana).norm(), 1e-6 * std::max(1.0, num.norm())) << "base " << s << " tangent " << i;
    }
  }
}

TEST(StateCost, TangentJacobiansMatchNumericThroughPredictorAndInterpolation) {
  auto residual = std::make_shared<TwoStateResidual>();
  std::vector<StateCost::Slot> slots(2);
  slots[0].predictor = std::make_shared<ConstantVelocityPredictor>();
  StateCost predicted(residual, slots);
  std::vector<StateBlocks> two(2);
  for (int k = 0; k < 2; ++k) two[k].Set(testing::RandomState(30 + k));
  CheckTangentJacobians(predicted, two);
  slots[1].bases = 2;
  slots[1].alpha = 0.3;
  StateCost interpolated(residual, slots);
  std::vector<StateBlocks> three(3);
  for (int k = 0; k < 3; ++k) three[k].Set(testing::RandomState(40 + k));
  CheckTangentJacobians(interpolated, three);
}

TEST(StatePrior, JacobianMatchesNumeric) {
  NavState x0 = testing::RandomState(7), x = testing::RandomState(8);
  NavState::Tangent sig;
  sig << 0.1, 0.2, 0.0, 1, 2, 3, 0, 0, 0.5, 0.1, 0.1, 0.1, 0.01, 0.02, 0.03;
  StatePrior prior(x0, sig);
  EXPECT_EQ(prior.Dimension(), 12);
  auto check = testing::CheckJacobians(prior, {x});
  EXPECT_TRUE(check.ok) << check.report;
}

}  // namespace
}  // namespace kestrel
