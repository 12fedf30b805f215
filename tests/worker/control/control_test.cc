// The reference model, the Lyapunov weights and the genome mapping.
#include <gtest/gtest.h>

#include "worker/control/gains.h"
#include "worker/control/reference_model.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/puma560.h"
#include "worker/sim/simulator.h"

namespace pumatune::control {
namespace {

TEST(ReferenceModel, LyapunovWeightsSolveTheLyapunovEquation) {
  const ReferenceModel ref;
  EXPECT_NEAR(ref.P12()[0], 0.005, 1e-15);
  EXPECT_NEAR(ref.P22()[0], 1.01 / 38.0, 1e-15);
  // Amᵀ P + P Am = −I with p11 = (ω² p22 + ... ) solved from the (1,2) entry.
  const double w = 10, z = 0.95, p12 = ref.P12()[0], p22 = ref.P22()[0];
  Eigen::Matrix2d Am;
  Am << 0, 1, -w * w, -2 * z * w;
  const double p11 = w * w * p22 + 2 * z * w * p12;
  Eigen::Matrix2d P;
  P << p11, p12, p12, p22;
  EXPECT_LT((Am.transpose() * P + P * Am + Eigen::Matrix2d::Identity()).norm(), 1e-12);
}

// The reference model, integrated with the closed loop, follows the analytic second-order step
// response (eq. 30) and settles within 2 % in under 1 s. With ζ = 0.95 < 1 it is not strictly
// free of overshoot, as the paper says: it overshoots by exp(−πζ/√(1−ζ²)) = 0.007 %.
class XmRecorder : public sim::TraceSink {
 public:
  void Record(const sim::TraceRow& row) override {
    const ReferenceModel ref;
    const robot::Vector6 target = sim::StepTarget();
    for (int i = 0; i < robot::kDof; ++i) {
      const double analytic = ReferenceStepResponse(ref.zeta[i], ref.omega[i], target[i], row.t);
      max_deviation = std::max(max_deviation, std::abs(row.xm[i] - analytic));
      overshoot = std::max(overshoot, row.xm[i] / target[i] - 1);
      if (std::abs(row.xm[i] - target[i]) > 0.02 * std::abs(target[i])) settled_after = row.t;
    }
  }
  double max_deviation = 0, overshoot = -1, settled_after = 0;
};

TEST(ReferenceModel, StepResponseMatchesAnalyticSecondOrder) {
  const robot::Model model = *robot::MakeModel(robot::kPuma560Akb);
  robot::Data data;
  const ReferenceModel ref;
  const MracGains gains =
      HandTunedGains(robot::Crba(model, data, robot::Qz()), ref.zeta, ref.omega);
  XmRecorder recorder;
  ASSERT_TRUE(sim::Simulate(model, *sim::BuiltinScenario("step"), gains, {}, &recorder).ok());
  EXPECT_LT(recorder.max_deviation, 1e-9);
  const double zeta = 0.95;
  EXPECT_NEAR(recorder.overshoot, std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta)), 1e-7);
  EXPECT_LT(recorder.overshoot, 1e-4);
  EXPECT_LT(recorder.settled_after, 1.0);
  EXPECT_GT(recorder.settled_after, 0.1);
}

TEST(Genome, SizesAndNamesFollowThePaperOrder) {
  const std::vector<Gene> diagonal = DefaultGenes(Parameterization::kDiagonal);
  ASSERT_EQ(diagonal.size(), 35u);
  EXPECT_EQ(diagonal[0].name, "Kp1");
  EXPECT_EQ(diagonal[6].name, "Kv1");
  EXPECT_EQ(diagonal[29].name, "Ma6");
  EXPECT_EQ(diagonal[30].name, "alpha");
  EXPECT_EQ(diagonal[34].name, "mu");
  const std::vector<Gene> full = DefaultGenes(Parameterization::kFull);
  ASSERT_EQ(full.size(), 185u);
  EXPECT_EQ(full[1].name, "Kp1_2");
  EXPECT_EQ(full[36].name, "Kv1_1");
  EXPECT_EQ(full[180].name, "alpha");
  for (const Gene& g : full) EXPECT_LE(g.lo, g.hi) << g.name;
}

TEST(Genome, RoundTripsThroughGains) {
  for (Parameterization p : {Parameterization::kDiagonal, Parameterization::kFull}) {
    std::vector<double> genome(GenomeSize(p));
    for (size_t i = 0; i < genome.size(); ++i) genome[i] = 0.5 * i - 3;
    const MracGains gains = *GainsFromGenome(p, genome);
    EXPECT_EQ(GenomeFromGains(gains), genome);
  }
  std::vector<double> genome(35, 1.0);
  const MracGains gains = *GainsFromGenome(Parameterization::kDiagonal, genome);
  EXPECT_EQ(gains.initial[kKv](2, 2), 1.0);
  EXPECT_EQ(gains.initial[kKv](2, 3), 0.0);
}

TEST(Genome, RejectsWrongSizeAndNonFiniteGenes) {
  const auto short_genome = GainsFromGenome(Parameterization::kDiagonal, std::vector<double>(34));
  ASSERT_FALSE(short_genome.ok());
  EXPECT_NE(short_genome.status().message().find("35 genes, got 34"), absl::string_view::npos);
  std::vector<double> genome(35, 1.0);
  genome[7] = std::nan("");
  const auto nan_genome = GainsFromGenome(Parameterization::kDiagonal, genome);
  ASSERT_FALSE(nan_genome.ok());
  EXPECT_NE(nan_genome.status().message().find("Kv2"), absl::string_view::npos);
  EXPECT_FALSE(ParseParameterization("triangular").ok());
}

}  // namespace
}  // namespace pumatune::control
