// Cross-checks of the dynamics algorithms against each other and against finite differences, for
// both PUMA 560 models, then published golden values.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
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

constexpr int kStates = 50;

class ModelIdentities : public ::testing::TestWithParam<std::string> {
 protected:
  Model Make(Features features = {}) const { return *MakeModel(GetParam(), features); }
  std::mt19937_64 rng_{20261212};
  Data data_;
};

TEST_P(ModelIdentities, MassMatrixIsSymmetricPositiveDefinite) {
  const Model model = Make();
  for (int n = 0; n < kStates; ++n) {
    const Vector6 q = RandomVector(rng_, 3.14);
    const Matrix6 M = Crba(model, data_, q);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    Eigen::SelfAdjointEigenSolver<Matrix6> eigen(M);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0) << "q = " << q.transpose();
  }
}

TEST_P(ModelIdentities, CrbaColumnsEqualRneaDifferences) {
  const Model model = Make({.friction = false, .armature = true});
  for (int n = 0; n < kStates; ++n) {
    const Vector6 q = RandomVector(rng_, 3.14);
    const Matrix6 M = Crba(model, data_, q);
    const Vector6 tau0 = Rnea(model, data_, q, Vector6::Zero(), Vector6::Zero());
    for (int j = 0; j < kDof; ++j) {
      const Vector6 column = Rnea(model, data_, q, Vector6::Zero(), Vector6::Unit(j)) - tau0;
      EXPECT_LT((M.col(j) - column).cwiseAbs().maxCoeff(), 1e-12) << "column " << j;
    }
    EXPECT_LT((M - MassMatrixByRnea(model, data_, q)).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST_P(ModelIdentities, GravityIsRneaAtRestAndGradientOfPotential) {
  const Model model = Make({.friction = false, .armature = true});
  constexpr double h = 1e-6;
  for (int n = 0; n < kStates; ++n) {
    const Vector6 q = RandomVector(rng_, 3.14);
    const Vector6 g = Gravity(model, data_, q);
    EXPECT_LT((g - Rnea(model, data_, q, Vector6::Zero(), Vector6::Zero())).norm(), 1e-12);
    for (int i = 0; i < kDof; ++i) {
      const double dU = (PotentialEnergy(model, data_, q + h * Vector6::Unit(i)) -
                         PotentialEnergy(model, data_, q - h * Vector6::Unit(i))) /
                        (2 * h);
      EXPECT_NEAR(g[i], dU, 1e-6) << "joint " << i;
    }
  }
}

// C(q, qd) from the Christoffel symbols of the first kind (paper eqs. 3–5) over central finite
// differences of M: C_ij = Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) qd_k.
Matrix6 ChristoffelC(const Model& model, Data& data, const Vector6& q, const Vector6& qd,
                     std::array<Matrix6, kDof>& dM) {
  constexpr double h = 1e-6;
  for (int k = 0; k < kDof; ++k) {
    const Matrix6 plus = Crba(model, data, q + h * Vector6::Unit(k));
    const Matrix6 minus = Crba(model, data, q - h * Vector6::Unit(k));
    dM[k] = (plus - minus) / (2 * h);
  }
  Matrix6 C = Matrix6::Zero();
  for (int i = 0; i < kDof; ++i)
    for (int j = 0; j < kDof; ++j)
      for (int k = 0; k < kDof; ++k)
        C(i, j) += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd[k];
  return C;
}

TEST_P(ModelIdentities, MdotMinusTwoCIsSkewAndCqdMatchesRnea) {
  const Model model = Make({.friction = false, .armature = true});
  for (int n = 0; n < kStates; ++n) {
    const Vector6 q = RandomVector(rng_, 3.14);
    const Vector6 qd = RandomVector(rng_, 2.0);
    std::array<Matrix6, kDof> dM;
    const Matrix6 C = ChristoffelC(model, data_, q, qd, dM);
    Matrix6 Md = Matrix6::Zero();
    for (int k = 0; k < kDof; ++k) Md += dM[k] * qd[k];
    const Matrix6 N = Md - 2 * C;
    EXPECT_LT((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-6);
    // The Newton–Euler velocity terms agree with the Lagrangian ones built from CRBA.
    EXPECT_LT((C * qd - Coriolis(model, data_, q, qd)).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST_P(ModelIdentities, ForwardDynamicsInvertsRnea) {
  const Model model = Make();
  for (int n = 0; n < kStates; ++n) {
    const Vector6 q = RandomVector(rng_, 3.14);
    const Vector6 qd = RandomVector(rng_, 2.0);
    const Vector6 qdd = RandomVector(rng_, 5.0);
    Wrench f_ext;
    f_ext.force = RandomVector(rng_, 50.0).head<3>();
    f_ext.moment = RandomVector(rng_, 5.0).head<3>();
    const Vector6 tau = Rnea(model, data_, q, qd, qdd, f_ext);
    EXPECT_LT((ForwardDynamics(model, data_, q, qd, tau, f_ext) - qdd).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// The simulator's forward dynamics (CRBA + L D Lᵀ) against the naive method: M from six RNEA
// columns and the bias from one RNEA pass, solved with Eigen's LLT.
TEST_P(ModelIdentities, ForwardDynamicsEqualsNaiveSolve) {
  const Model model = Make();
  for (int n = 0; n < kStates; ++n) {
    const Vector6 q = RandomVector(rng_, 3.14);
    const Vector6 qd = RandomVector(rng_, 2.0);
    const Vector6 tau = RandomVector(rng_, 50.0);
    const Matrix6 M = MassMatrixByRnea(model, data_, q);
    const Vector6 bias = Rnea(model, data_, q, qd, Vector6::Zero());
    const Vector6 expected = M.llt().solve(tau - bias);
    const Vector6 qdd = ForwardDynamics(model, data_, q, qd, tau);
    EXPECT_LT((qdd - expected).cwiseAbs().maxCoeff(), 1e-10 * expected.cwiseAbs().maxCoeff());
  }
}

// The generated closed forms (closed_form/puma560_closed_form.cc) against the generic RNEA and
// CRBA, with every feature combination: armature is added by the caller and friction is not part
// of the bias. Fails, too, if the generator's copy of the parameter tables drifts from puma560.cc.
TEST_P(ModelIdentities, ClosedFormEqualsGenericRneaAndCrba) {
  for (const bool friction : {false, true}) {
    for (const bool armature : {false, true}) {
      const Model model = Make({.friction = friction, .armature = armature});
      ASSERT_NE(model.closed_form(), nullptr);
      for (int n = 0; n < kStates; ++n) {
        const Vector6 q = RandomVector(rng_, 3.14);
        const Vector6 qd = RandomVector(rng_, 2.0);
        Matrix6 M;
        Vector6 bias;
        model.closed_form()(q, qd, M, bias);
        M.diagonal() += model.Im();
        const Matrix6 M_generic = Crba(model, data_, q);
        const Vector6 bias_generic =
            Rnea(model, data_, q, qd, Vector6::Zero()) - Friction(model, qd);
        EXPECT_LT((M - M_generic).cwiseAbs().maxCoeff(), 1e-10 * M_generic.cwiseAbs().maxCoeff());
        EXPECT_LT((bias - bias_generic).cwiseAbs().maxCoeff(),
                  1e-10 * bias_generic.cwiseAbs().maxCoeff());
      }
    }
  }
}

// ForwardDynamics through the closed form equals the generic chain's, with a flange wrench.
TEST_P(ModelIdentities, ClosedFormForwardDynamicsEqualsGenericChain) {
  const Model model = Make();
  const Model generic = model.WithGenericDynamics();
  ASSERT_EQ(generic.closed_form(), nullptr);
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
    const Vector6 qdd = ForwardDynamics(model, data_, q, qd, tau, f_ext);
    EXPECT_LT((qdd - expected).cwiseAbs().maxCoeff(), 1e-10 * expected.cwiseAbs().maxCoeff());
  }
}

TEST_P(ModelIdentities, ExternalWrenchEntersAsJacobianTranspose) {
  const Model model = Make();
  for (int n = 0; n < kStates; ++n) {
    const Vector6 q = RandomVector(rng_, 3.14);
    Wrench f_ext;
    f_ext.force = RandomVector(rng_, 100.0).head<3>();
    f_ext.moment = RandomVector(rng_, 10.0).head<3>();
    Eigen::Matrix<double, 6, 1> F;
    F << f_ext.force, f_ext.moment;
    const Vector6 with = Rnea(model, data_, q, Vector6::Zero(), Vector6::Zero(), f_ext);
    const Vector6 without = Rnea(model, data_, q, Vector6::Zero(), Vector6::Zero());
    EXPECT_LT((with - without + FlangeJacobian(model, q).transpose() * F).norm(), 1e-10);
  }
}

TEST_P(ModelIdentities, JacobianEqualsFiniteDifferencesOfKinematics) {
  const Model model = Make();
  constexpr double h = 1e-7;
  for (int n = 0; n < kStates; ++n) {
    const Vector6 q = RandomVector(rng_, 3.14);
    const Jacobian J = FlangeJacobian(model, q);
    for (int i = 0; i < kDof; ++i) {
      const Transform plus = FlangePose(model, q + h * Vector6::Unit(i));
      const Transform minus = FlangePose(model, q - h * Vector6::Unit(i));
      const Vector3 v = (plus.p - minus.p) / (2 * h);
      // ω from Ṙ Rᵀ = [ω]×.
      const Matrix3 W = (plus.R - minus.R) / (2 * h) * FlangePose(model, q).R.transpose();
      const Vector3 w(W(2, 1), W(0, 2), W(1, 0));
      EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-7) << "joint " << i;
      EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-7) << "joint " << i;
    }
  }
}

// RK4 on (q, qd) with tau = 0, no friction: E = T + U is conserved.
TEST_P(ModelIdentities, EnergyIsConservedWithoutFrictionOrTorque) {
  const Model model = Make({.friction = false, .armature = true});
  constexpr double dt = 1e-4;
  constexpr int steps = 20000;  // 2 s
  for (int n = 0; n < 3; ++n) {
    Vector6 q = RandomVector(rng_, 1.5);
    Vector6 qd = RandomVector(rng_, 1.0);
    const double E0 = KineticEnergy(model, data_, q, qd) + PotentialEnergy(model, data_, q);
    const double drift = test_support::MaxEnergyDrift(model, data_, q, qd, dt, steps);
    EXPECT_LT(drift / std::abs(E0), 1e-6) << "E0 = " << E0;
    EXPECT_GT(KineticEnergy(model, data_, q, qd), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(BothModels, ModelIdentities,
                         ::testing::Values(std::string(kPuma560Akb), std::string(kPuma560Rtb)),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                           return param_info.param == std::string(kPuma560Akb) ? "akb" : "rtb";
                         });

TEST(Golden, AkbHoldingTorqueAtQz) {
  const Model model = *MakeModel(kPuma560Akb);
  Data data;
  const Vector6 g = Gravity(model, data, Qz());
  const Vector6 expected = (Vector6() << 0, -36.986, 0.249, 0, 0, 0).finished();
  EXPECT_LT((g - expected).cwiseAbs().maxCoeff(), 5e-4) << g.transpose();
}

TEST(Golden, RtbFlangeAtQz) {
  const Transform T = FlangePose(*MakeModel(kPuma560Rtb), Qz());
  EXPECT_NEAR(T.p.x(), 0.4521, 1e-4);
  EXPECT_NEAR(T.p.y(), -0.1500, 1e-3);
  EXPECT_NEAR(T.p.z(), 0.4318, 1e-4);
  EXPECT_LT((T.R - Matrix3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

// Corke's Robotics Toolbox, p560.gravload(qn) and p560.inertia(qn).
TEST(Golden, RtbGravityAndInertiaAtQn) {
  const Model model = *MakeModel(kPuma560Rtb);
  Data data;
  const Vector6 g = Gravity(model, data, Qn());
  const Vector6 g_rtb = (Vector6() << 0, 31.6399, 6.0351, 0, 0.0283, 0).finished();
  EXPECT_LT((g - g_rtb).cwiseAbs().maxCoeff(), 1e-4) << g.transpose();
  const Matrix6 M = Crba(model, data, Qn());
  EXPECT_NEAR(M(0, 0), 3.6594, 1e-4);
  EXPECT_NEAR(M(0, 1), -0.4044, 1e-4);
  EXPECT_NEAR(M(0, 2), 0.1006, 1e-4);
  EXPECT_NEAR(M(1, 1), 4.4137, 1e-4);
  EXPECT_NEAR(M(1, 2), 0.3509, 1e-4);
  EXPECT_NEAR(M(2, 2), 0.9378, 1e-4);
  EXPECT_NEAR(M(3, 3), 0.1925, 1e-4);
  EXPECT_NEAR(M(4, 4), 0.1713, 1e-4);
  EXPECT_NEAR(M(5, 5), 0.1941, 1e-4);
}

// qdd from the CRBA + unrolled L Lᵀ Cholesky implementation before the L D Lᵀ solve (commit
// a805a23), at fixed states: the faster code computes the same numbers to rounding.
TEST(Golden, ForwardDynamicsUnchangedByOptimisation) {
  const std::array<std::array<Vector6, 3>, 2> expected = {{
      {(Vector6() << -3.9465981473321761, -1.849327156687713, -19.263965105566232,
        9.4267935643328364, 103.10705300631179, -78.038627788568533)
           .finished(),
       (Vector6() << -3.3369639451948756, 5.1508111419478677, 11.099323733607376,
        -73.51020601862156, 93.15110483312553, -14.235550519149173)
           .finished(),
       (Vector6() << -1.7580485579519649, 6.1164113730750325, 6.2188458346773912,
        -99.208447512538953, 4.1244166151620112, 71.101855546601257)
           .finished()},
      {(Vector6() << -10.218068463475584, 3.9153691159648334, -31.096394646059625,
        9.8381332705678162, 109.52609571124177, -84.924641946493608)
           .finished(),
       (Vector6() << 7.349445659075581, 10.957651172344404, 9.5729982597527439, -78.008962039422485,
        100.86577870100665, -10.475381726316552)
           .finished(),
       (Vector6() << 4.3098169172788898, -6.5798682145486351, 7.5047122557933053,
        -102.65759279000353, 6.3507661686940926, 80.1229600131296)
           .finished()},
  }};
  const std::array<absl::string_view, 2> names = {kPuma560Akb, kPuma560Rtb};
  for (int m = 0; m < 2; ++m) {
    const Model model = *MakeModel(names[m]);
    Data data;
    for (int k = 0; k < 3; ++k) {
      Vector6 q, qd, tau;
      for (int i = 0; i < kDof; ++i) {
        q[i] = 2.5 * std::sin(1.3 * i + k);
        qd[i] = 1.5 * std::cos(0.7 * i + 2 * k);
        tau[i] = 20.0 * std::sin(2.1 * i - k);
      }
      const Vector6 qdd = ForwardDynamics(model, data, q, qd, tau);
      EXPECT_LT((qdd - expected[m][k]).cwiseAbs().maxCoeff(), 1e-12 * expected[m][k].norm())
          << names[m] << " state " << k << ": " << qdd.transpose();
    }
  }
}

TEST(Friction, AkbIsSmoothSymmetricCoulombPlusViscous) {
  const Model model = *MakeModel(kPuma560Akb);
  const Vector6 qd = Vector6::Constant(1.0);
  const Vector6 tau_f = Friction(model, qd);
  EXPECT_NEAR(tau_f[0], 5.80 + 6.3 * std::tanh(1.0 / 0.02), 1e-12);
  EXPECT_NEAR(Friction(model, -qd)[1], -tau_f[1], 1e-12);
  EXPECT_EQ(Friction(model, Vector6::Zero()), Vector6::Zero());
  const Model off = *MakeModel(kPuma560Akb, {.friction = false, .armature = true});
  EXPECT_EQ(Friction(off, qd), Vector6::Zero());
}

TEST(Friction, RtbIsAsymmetricIdealCoulombOnTheLinkSide) {
  const Model model = *MakeModel(kPuma560Rtb);
  Vector6 qd = Vector6::Zero();
  qd[0] = 0.5;
  qd[1] = -0.5;
  const Vector6 tau_f = Friction(model, qd);
  EXPECT_NEAR(tau_f[0], 62.6111 * 62.6111 * 1.48e-3 * 0.5 + 62.6111 * 0.395, 1e-9);
  EXPECT_NEAR(tau_f[1], -107.815 * 107.815 * 0.817e-3 * 0.5 + 107.815 * -0.071, 1e-9);
  EXPECT_EQ(tau_f[2], 0.0);
}

TEST(Armature, AddsJmGSquaredToTheDiagonal) {
  Data data;
  const Matrix6 M = Crba(*MakeModel(kPuma560Akb), data, Qz());
  const Matrix6 M0 =
      Crba(*MakeModel(kPuma560Akb, {.friction = true, .armature = false}), data, Qz());
  EXPECT_NEAR(M(1, 1) - M0(1, 1), 409e-6 * 107.36 * 107.36, 1e-12);
  EXPECT_NEAR(M(0, 1), M0(0, 1), 1e-15);
}

TEST(Models, UnknownNameIsInvalidArgument) {
  const auto model = MakeModel("puma600");
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(model.status().message().find("puma600"), absl::string_view::npos);
}

}  // namespace
}  // namespace pumatune::robot
