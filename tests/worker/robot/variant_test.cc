// The plant variants (worker/robot/variant.h) against second methods: a payload against a point
// mass on the flange whose Jacobian comes from finite differences of the forward kinematics, the
// scaled closed form against the generic CRBA and RNEA on scaled inertias, and the validation.
#include "worker/robot/variant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "tests/worker/robot/energy_drift.h"
#include "tests/worker/test_support.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/kinematics.h"
#include "worker/robot/puma560.h"

namespace pumatune::robot {
namespace {

using testing::RandomVector;

constexpr int kStates = 20;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The payload point in the world: the flange pose applied to its offset in the flange frame.
Vector3 PayloadPoint(const Model& model, const Vector6& q, const Vector3& offset) {
  const Transform T = FlangePose(model, q);
  return T.R * offset + T.p;
}

// Jv = ∂p/∂q (3×6) of the payload point by central differences.
Eigen::Matrix<double, 3, kDof> PayloadJacobian(const Model& model, const Vector6& q,
                                               const Vector3& offset) {
  constexpr double h = 1e-6;
  Eigen::Matrix<double, 3, kDof> Jv;
  for (int i = 0; i < kDof; ++i) {
    Jv.col(i) = (PayloadPoint(model, q + h * Vector6::Unit(i), offset) -
                 PayloadPoint(model, q - h * Vector6::Unit(i), offset)) /
                (2 * h);
  }
  return Jv;
}

// The point's acceleration at qdd = 0, J̇v qd = d²/dt² p(q + t qd) at t = 0, by central differences.
Vector3 PayloadVelocityAcceleration(const Model& model, const Vector6& q, const Vector6& qd,
                                    const Vector3& offset) {
  constexpr double h = 1e-4;
  return (PayloadPoint(model, q + h * qd, offset) - 2 * PayloadPoint(model, q, offset) +
          PayloadPoint(model, q - h * qd, offset)) /
         (h * h);
}

void ExpectModelsEqual(const Model& a, const Model& b) {
  EXPECT_EQ(a.name(), b.name());
  EXPECT_EQ(a.base().R, b.base().R);
  EXPECT_EQ(a.base().p, b.base().p);
  for (int i = 0; i < kDof; ++i) {
    EXPECT_EQ(a.X_tree()[i].R, b.X_tree()[i].R) << "body " << i;
    EXPECT_EQ(a.X_tree()[i].p, b.X_tree()[i].p) << "body " << i;
    EXPECT_EQ(a.h()[i], b.h()[i]) << "body " << i;
    EXPECT_EQ(a.I_O()[i], b.I_O()[i]) << "body " << i;
  }
  EXPECT_EQ(a.tool().R, b.tool().R);
  EXPECT_EQ(a.tool().p, b.tool().p);
  EXPECT_EQ(a.gravity(), b.gravity());
  EXPECT_EQ(a.mass(), b.mass());
  EXPECT_EQ(a.Im(), b.Im());
  EXPECT_EQ(a.b(), b.b());
  EXPECT_EQ(a.tau_c_pos(), b.tau_c_pos());
  EXPECT_EQ(a.tau_c_neg(), b.tau_c_neg());
  EXPECT_EQ(a.w_s(), b.w_s());
  EXPECT_EQ(a.tau_max(), b.tau_max());
  EXPECT_EQ(a.q_min(), b.q_min());
  EXPECT_EQ(a.q_max(), b.q_max());
  EXPECT_EQ(a.features().friction, b.features().friction);
  EXPECT_EQ(a.features().armature, b.features().armature);
  EXPECT_EQ(a.closed_form(), b.closed_form());
  EXPECT_EQ(a.rigid_body_scale(), b.rigid_body_scale());
}

class Variants : public ::testing::TestWithParam<std::string> {
 protected:
  Model Make(Features features = {}) const { return *MakeModel(GetParam(), features); }
  // The table's model, and one with a turned and shifted tool: both tables' tool rotation is the
  // identity, and the payload offset must be taken in the flange frame. In standard DH the last
  // row places the flange, tool = TransZ(d) · TransX(a) · RotX(alpha): RTB's with that row changed.
  std::array<Model, 2> Nominals() const {
    ModelDescription tooled = Puma560Rtb();
    tooled.links[kDof - 1].alpha = 0.7;
    tooled.links[kDof - 1].a = 0.01;
    tooled.links[kDof - 1].d = 0.1;
    return {Make(), BuildModel(tooled)};
  }
  std::mt19937_64 rng_{20260407};
  Data data_;
};

const PlantVariant kPayload = {.payload_kg = 2.5, .payload_offset = Vector3(0.02, -0.03, 0.08)};

// g_variant − g_nominal = −m Jvᵀ gravity, and U_variant − U_nominal = −m gravityᵀ p.
TEST_P(Variants, PayloadGravityIsPointMassOnTheFlange) {
  for (const Model& nominal : Nominals()) {
    const Model variant = ApplyVariant(nominal, kPayload);
    const double m = kPayload.payload_kg;
    for (int n = 0; n < kStates; ++n) {
      const Vector6 q = RandomVector(rng_, 3.14);
      const auto Jv = PayloadJacobian(nominal, q, kPayload.payload_offset);
      const Vector6 expected = -m * Jv.transpose() * nominal.gravity();
      const Vector6 dg = Gravity(variant, data_, q) - Gravity(nominal, data_, q);
      EXPECT_LT((dg - expected).cwiseAbs().maxCoeff(), 1e-7) << "q = " << q.transpose();
      const double dU = PotentialEnergy(variant, data_, q) - PotentialEnergy(nominal, data_, q);
      EXPECT_NEAR(dU, -m * nominal.gravity().dot(PayloadPoint(nominal, q, kPayload.payload_offset)),
                  1e-10);
    }
  }
}

// M_variant − M_nominal = m Jvᵀ Jv.
TEST_P(Variants, PayloadMassMatrixIsPointMassOnTheFlange) {
  for (const Model& nominal : Nominals()) {
    const Model variant = ApplyVariant(nominal, kPayload);
    const double m = kPayload.payload_kg;
    for (int n = 0; n < kStates; ++n) {
      const Vector6 q = RandomVector(rng_, 3.14);
      const auto Jv = PayloadJacobian(nominal, q, kPayload.payload_offset);
      const Matrix6 expected = m * Jv.transpose() * Jv;
      // Crba returns data_.M: copy the first before the second overwrites it.
      const Matrix6 M_variant = Crba(variant, data_, q);
      const Matrix6 dM = M_variant - Crba(nominal, data_, q);
      EXPECT_LT((dM - expected).cwiseAbs().maxCoeff(), 1e-8) << "q = " << q.transpose();
    }
  }
}

// The full inverse dynamics: tau_variant − tau_nominal = m Jvᵀ (Jv qdd + J̇v qd − gravity), and
// ForwardDynamics, now on the generic chain, inverts it.
TEST_P(Variants, PayloadInverseAndForwardDynamics) {
  const Model nominal = Make();
  const Model variant = ApplyVariant(nominal, kPayload);
  ASSERT_NE(nominal.closed_form(), nullptr);
  EXPECT_EQ(variant.closed_form(), nullptr);
  const double m = kPayload.payload_kg;
  const Vector3& offset = kPayload.payload_offset;
  for (int n = 0; n < kStates; ++n) {
    const Vector6 q = RandomVector(rng_, 3.14);
    const Vector6 qd = RandomVector(rng_, 2.0);
    const Vector6 qdd = RandomVector(rng_, 5.0);
    const auto Jv = PayloadJacobian(nominal, q, offset);
    const Vector3 a =
        Jv * qdd + PayloadVelocityAcceleration(nominal, q, qd, offset) - nominal.gravity();
    const Vector6 expected = m * Jv.transpose() * a;
    const Vector6 tau = Rnea(variant, data_, q, qd, qdd);
    const Vector6 dtau = tau - Rnea(nominal, data_, q, qd, qdd);
    EXPECT_LT((dtau - expected).cwiseAbs().maxCoeff(), 1e-5) << "q = " << q.transpose();

    Wrench f_ext;
    f_ext.force = RandomVector(rng_, 50.0).head<3>();
    f_ext.moment = RandomVector(rng_, 5.0).head<3>();
    const Vector6 tau_ext = Rnea(variant, data_, q, qd, qdd, f_ext);
    EXPECT_LT((ForwardDynamics(variant, data_, q, qd, tau_ext, f_ext) - qdd).cwiseAbs().maxCoeff(),
              1e-9);
  }
}

// The closed form scaled by rigid_body_scale = s against the generic CRBA and RNEA on a model
// whose inertias are scaled: M, the bias and ForwardDynamics' qdd.
TEST_P(Variants, InertiaScaleKeepsTheClosedFormScaled) {
  const Model nominal = Make();
  for (const double s : {0.7, 1.1, 2.5}) {
    const Model variant = ApplyVariant(nominal, {.inertia_scale = s});
    ASSERT_NE(variant.closed_form(), nullptr);
    EXPECT_EQ(variant.rigid_body_scale(), s);
    EXPECT_EQ(variant.Im(), nominal.Im());
    EXPECT_EQ(variant.mass()[1], s * nominal.mass()[1]);
    const Model generic = variant.WithGenericDynamics();
    ASSERT_EQ(generic.closed_form(), nullptr);
    EXPECT_EQ(generic.rigid_body_scale(), 1);
    EXPECT_EQ(generic.mass(), variant.mass());
    Data data_generic;
    for (int n = 0; n < kStates; ++n) {
      const Vector6 q = RandomVector(rng_, 3.14);
      const Vector6 qd = RandomVector(rng_, 2.0);
      const Vector6 tau = RandomVector(rng_, 50.0);
      Wrench f_ext;
      if (n % 2 == 1) {
        f_ext.force = RandomVector(rng_, 50.0).head<3>();
        f_ext.moment = RandomVector(rng_, 5.0).head<3>();
      }
      const Vector6 expected = ForwardDynamics(generic, data_generic, q, qd, tau, f_ext);
      const Vector6 qdd = ForwardDynamics(variant, data_, q, qd, tau, f_ext);
      EXPECT_LT((qdd - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff())
          << "s = " << s;

      Matrix6 M;
      Vector6 bias;
      variant.closed_form()(q, qd, M, bias);
      M = s * M;
      M.diagonal() += variant.Im();
      const Matrix6 M_generic = Crba(generic, data_generic, q);
      const Vector6 bias_generic =
          Rnea(generic, data_generic, q, qd, Vector6::Zero()) - Friction(generic, qd);
      EXPECT_LT((M - M_generic).cwiseAbs().maxCoeff(), 1e-9 * M_generic.cwiseAbs().maxCoeff());
      EXPECT_LT((s * bias - bias_generic).cwiseAbs().maxCoeff(),
                1e-9 * bias_generic.cwiseAbs().maxCoeff());
    }
  }
}

// Without armature, friction or wrench, M and the bias both scale by s: qdd(s tau) is nominal's.
TEST_P(Variants, InertiaScaleWithoutDriveTrainScalesTheTorque) {
  const Model nominal = Make({.friction = false, .armature = false});
  const double s = 1.7;
  const Model variant = ApplyVariant(nominal, {.inertia_scale = s});
  Data data_nominal;
  for (int n = 0; n < kStates; ++n) {
    const Vector6 q = RandomVector(rng_, 3.14);
    const Vector6 qd = RandomVector(rng_, 2.0);
    const Vector6 tau = RandomVector(rng_, 50.0);
    const Vector6 expected = ForwardDynamics(nominal, data_nominal, q, qd, tau);
    const Vector6 qdd = ForwardDynamics(variant, data_, q, qd, s * tau);
    EXPECT_LT((qdd - expected).cwiseAbs().maxCoeff(), 1e-9 * expected.cwiseAbs().maxCoeff());
  }
}

// The inertia scale applies to the links before the payload is added: g = s g_nominal − m Jvᵀ g.
TEST_P(Variants, CombinedVariantScalesTheLinksNotThePayload) {
  const Model nominal = Make();
  PlantVariant v = kPayload;
  v.inertia_scale = 1.3;
  v.friction_scale = 0.5;
  const Model variant = ApplyVariant(nominal, v);
  EXPECT_EQ(variant.closed_form(), nullptr);
  for (int n = 0; n < kStates; ++n) {
    const Vector6 q = RandomVector(rng_, 3.14);
    const auto Jv = PayloadJacobian(nominal, q, v.payload_offset);
    const Vector6 expected = v.inertia_scale * Gravity(nominal, data_, q) -
                             v.payload_kg * Jv.transpose() * nominal.gravity();
    EXPECT_LT((Gravity(variant, data_, q) - expected).cwiseAbs().maxCoeff(), 1e-7);
    const Matrix6 M_expected =
        v.inertia_scale * (Crba(nominal, data_, q) - Matrix6(nominal.Im().asDiagonal())) +
        Matrix6(nominal.Im().asDiagonal()) + v.payload_kg * Jv.transpose() * Jv;
    EXPECT_LT((Crba(variant, data_, q) - M_expected).cwiseAbs().maxCoeff(), 1e-8);
  }
}

TEST_P(Variants, FrictionScaleScalesFriction) {
  const Model nominal = Make();
  for (const double k : {0.8, 2.0}) {
    const Model variant = ApplyVariant(nominal, {.friction_scale = k});
    EXPECT_EQ(variant.closed_form(), nominal.closed_form());
    EXPECT_EQ(variant.rigid_body_scale(), 1);
    EXPECT_EQ(variant.mass(), nominal.mass());
    for (int n = 0; n < kStates; ++n) {
      const Vector6 qd = RandomVector(rng_, 2.0);
      const Vector6 expected = k * Friction(nominal, qd);
      EXPECT_LT((Friction(variant, qd) - expected).cwiseAbs().maxCoeff(),
                1e-12 * expected.cwiseAbs().maxCoeff())
          << "k = " << k;
    }
  }
}

TEST_P(Variants, NominalVariantIsTheNominalModel) {
  const Model nominal = Make();
  ExpectModelsEqual(ApplyVariant(nominal, {}), nominal);
  // A massless payload is no payload, wherever it sits.
  ExpectModelsEqual(ApplyVariant(nominal, {.payload_offset = Vector3(0, 0, 0.5)}), nominal);
  EXPECT_NE(ApplyVariant(nominal, {}).closed_form(), nullptr);
}

// RK4 on (q, qd) with tau = 0 and no friction: T + U is conserved with the payload, too. (A
// consistency check of the generic RNEA, CRBA and U on the varied inertias; the physics of the
// payload is checked against the finite-difference Jacobian above.)
TEST_P(Variants, PayloadConservesEnergyWithoutFriction) {
  const Model variant = ApplyVariant(
      Make({.friction = false, .armature = true}),
      {.payload_kg = 5, .payload_offset = Vector3(0.05, 0, 0.1), .inertia_scale = 1.2});
  ASSERT_EQ(variant.closed_form(), nullptr);
  constexpr double dt = 1e-4;
  constexpr int steps = 10000;  // 1 s
  for (int n = 0; n < 2; ++n) {
    Vector6 q = RandomVector(rng_, 1.5);
    Vector6 qd = RandomVector(rng_, 1.0);
    const double E0 = KineticEnergy(variant, data_, q, qd) + PotentialEnergy(variant, data_, q);
    const double drift = test_support::MaxEnergyDrift(variant, data_, q, qd, dt, steps);
    EXPECT_LT(drift / std::abs(E0), 1e-6) << "E0 = " << E0;
    EXPECT_GT(KineticEnergy(variant, data_, q, qd), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(BothModels, Variants,
                         ::testing::Values(std::string(kPuma560Akb), std::string(kPuma560Rtb)),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           return param_info.param == std::string(kPuma560Akb) ? "akb" : "rtb";
                         });

TEST(ValidatePlantVariant, AcceptsTheNominalAndTheBounds) {
  EXPECT_TRUE(ValidatePlantVariant({}).ok());
  EXPECT_TRUE(ValidatePlantVariant({.payload_kg = 50,
                                    .payload_offset = Vector3(0, 0, 1),
                                    .friction_scale = 10,
                                    .inertia_scale = 10})
                  .ok());
  EXPECT_TRUE(ValidatePlantVariant({.friction_scale = 1e-3, .inertia_scale = 1e-3}).ok());
}

TEST(ValidatePlantVariant, NamesTheField) {
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    PlantVariant v;
    std::string message;
  };
  const Case cases[] = {
      {{.payload_kg = -1}, "payload_kg: must be in [0, 50] kg, got -1"},
      {{.payload_kg = 50.5}, "payload_kg: must be in [0, 50] kg, got 50.5"},
      {{.payload_kg = kNaN}, "payload_kg: must be in [0, 50] kg, got nan"},
      {{.payload_offset = Vector3(0.8, 0.8, 0)},
       "payload_offset: must have |.| <= 1 m, got (0.8, 0.8, 0)"},
      {{.payload_offset = Vector3(0, kNaN, 0)},
       "payload_offset: must have |.| <= 1 m, got (0, nan, 0)"},
      {{.payload_offset = Vector3(inf, 0, 0)},
       "payload_offset: must have |.| <= 1 m, got (inf, 0, 0)"},
      {{.friction_scale = 0}, "friction_scale: must be in (0, 10], got 0"},
      {{.friction_scale = 11}, "friction_scale: must be in (0, 10], got 11"},
      {{.friction_scale = kNaN}, "friction_scale: must be in (0, 10], got nan"},
      {{.inertia_scale = -0.5}, "inertia_scale: must be in (0, 10], got -0.5"},
      {{.inertia_scale = 10.01}, "inertia_scale: must be in (0, 10], got 10.01"},
      {{.inertia_scale = kNaN}, "inertia_scale: must be in (0, 10], got nan"},
  };
  for (const Case& c : cases) {
    const absl::Status status = ValidatePlantVariant(c.v);
    EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument) << c.message;
    EXPECT_EQ(status.message(), c.message);
  }
}

TEST(PlantVariantName, ListsWhatDiffersFromNominal) {
  EXPECT_EQ(PlantVariantName({}), "nominal");
  EXPECT_EQ(PlantVariantName({.payload_offset = Vector3(0, 0, 0.1)}), "nominal");
  EXPECT_EQ(PlantVariantName({.payload_kg = 2.5}), "payload 2.5 kg");
  EXPECT_EQ(PlantVariantName({.payload_kg = 1.25, .friction_scale = 0.8}),
            "payload 1.25 kg, friction x0.8");
  EXPECT_EQ(PlantVariantName({.inertia_scale = 1.1}), "inertia x1.1");
  EXPECT_EQ(PlantVariantName({.payload_kg = 1, .payload_offset = Vector3(0, 0, 0.05)}),
            "payload 1 kg at (0, 0, 0.05) m");
  EXPECT_EQ(PlantVariantName({.payload_kg = 3, .friction_scale = 2, .inertia_scale = 0.9}),
            "payload 3 kg, friction x2, inertia x0.9");
}

}  // namespace
}  // namespace pumatune::robot
