// The report's in-process re-simulation keeps every sample beyond what one TraceGenome reply
// holds, and the report knows which scenarios the coordinator would have to thin out (issue 16:
// no oscillation is aliased away).
#include "client/report/resimulation.h"

#include <memory>

#include "gtest/gtest.h"
#include "worker/robot/dynamics.h"
#include "worker/robot/puma560.h"

namespace pumatune::cli::report {
namespace {

TEST(Resimulation, InProcessEverySampleIsKeptBeyondOneReply) {
  absl::StatusOr<sim::Scenario> step = sim::BuiltinScenario("step");
  ASSERT_TRUE(step.ok()) << step.status();
  EXPECT_TRUE(FitsOneReply(*step));  // 5 s at 1 ms: 5001 rows
  step->duration = 6.5;
  EXPECT_FALSE(FitsOneReply(*step));  // 6501 rows > kMaxRows
  const absl::StatusOr<robot::Model> model = robot::MakeModel("puma560-akb");
  ASSERT_TRUE(model.ok()) << model.status();
  const auto data = std::make_unique<robot::Data>();
  const control::MracGains gains =
      control::HandTunedGains(robot::Crba(*model, *data, robot::Qz()), robot::Vector6::Constant(1),
                              robot::Vector6::Constant(20));
  absl::StatusOr<Trace> trace = SimulateLocally(*model, *step, gains, {});
  ASSERT_TRUE(trace.ok()) << trace.status();
  ASSERT_FALSE(trace->diagnostics.diverged);
  ASSERT_EQ(trace->rows.size(), 6501u);
  for (size_t k = 1; k < trace->rows.size(); ++k) {
    ASSERT_NEAR(trace->rows[k][kT] - trace->rows[k - 1][kT], 1e-3, 1e-12) << k;
  }
}

}  // namespace
}  // namespace pumatune::cli::report
