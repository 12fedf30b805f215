#include "client/files/job_file.h"

#include <gtest/gtest.h>

#include <fstream>

namespace pumatune::cli {
namespace {

std::string ErrorOf(const std::string& text) {
  const absl::StatusOr<v1::JobSpec> spec = JobSpecFromJson(text);
  EXPECT_EQ(spec.status().code(), absl::StatusCode::kInvalidArgument) << text;
  return std::string(spec.status().message());
}

TEST(JobFile, ParsesTheProtobufJsonMapping) {
  const absl::StatusOr<v1::JobSpec> spec = JobSpecFromJson(R"({
    "name": "two scenarios",
    "mrac": {"model": "puma560-rtb", "parameterization": "PARAMETERIZATION_FULL",
             "scenarios": [{"name": "step", "weight": 2},
                           {"name": "sinusoid", "actuators": "ACTUATOR_MODE_TABLE4"}],
             "bounds": [{"name": "alpha", "lo": 1, "hi": 1e9, "logScale": true}]},
    "ga": {"islands": 2, "population_size": 40, "eliteCount": 0,
           "migration": {"direction": "MIGRATION_DIRECTION_BOTH"}},
    "seed": "18446744073709551615",
    "stopping": {"generations": 7, "fitnessLimit": 0.5}})");
  ASSERT_TRUE(spec.ok()) << spec.status();
  EXPECT_EQ(spec->name(), "two scenarios");
  EXPECT_EQ(spec->mrac().model(), "puma560-rtb");
  EXPECT_EQ(spec->mrac().parameterization(), v1::PARAMETERIZATION_FULL);
  ASSERT_EQ(spec->mrac().scenarios_size(), 2);
  EXPECT_EQ(spec->mrac().scenarios(0).weight(), 2);
  EXPECT_FALSE(spec->mrac().scenarios(1).has_weight());
  EXPECT_EQ(spec->mrac().scenarios(1).actuators(), v1::ACTUATOR_MODE_TABLE4);
  EXPECT_TRUE(spec->mrac().bounds(0).log_scale());
  EXPECT_EQ(spec->ga().islands(), 2u);
  EXPECT_EQ(spec->ga().population_size(), 40u);
  EXPECT_TRUE(spec->ga().has_elite_count());  // an explicit 0 is kept
  EXPECT_EQ(spec->ga().migration().direction(), v1::MIGRATION_DIRECTION_BOTH);
  EXPECT_EQ(spec->seed(), 18446744073709551615u);
  EXPECT_EQ(spec->stopping().generations(), 7u);
  EXPECT_EQ(spec->stopping().fitness_limit(), 0.5);
}

TEST(JobFile, MalformedJsonGivesLineAndColumn) {
  const std::string message = ErrorOf("{\"name\": \"x\",\n \"seed\" 3}");
  EXPECT_NE(message.find("malformed JSON"), std::string::npos) << message;
  EXPECT_NE(message.find("line 2, column 9"), std::string::npos) << message;
}

TEST(JobFile, EmptyTextIsMalformed) {
  EXPECT_NE(ErrorOf("").find("malformed JSON"), std::string::npos);
}

TEST(JobFile, TopLevelMustBeAnObject) {
  EXPECT_EQ(ErrorOf("[1]"), "expected a JSON object (a JobSpec) at the top level, got array");
}

TEST(JobFile, ErrorsNameTheField) {
  EXPECT_NE(ErrorOf(R"({"mrac": {"scenarios": [{"wieght": 2}]}})").find("mrac.scenarios[0]"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"mrac": {"scenarios": [{"wieght": 2}]}})").find("wieght"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"ga": {"islands": -1}})").find("ga.islands"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"ga": {"islands": 1.5}})").find("ga.islands"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"seed": "abc"})").find("seed"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"mrac": {"parameterization": "BOGUS"}})").find("mrac.parameterization"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"mrac": {}, "benchmark": {}})").find("problem"), std::string::npos);
}

TEST(JobFile, ReadErrorsNameTheFile) {
  const absl::StatusOr<v1::JobSpec> missing = ReadJobFile("/nonexistent/job.json");
  EXPECT_EQ(missing.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(missing.status().message().find("job file '/nonexistent/job.json': cannot read"),
            absl::string_view::npos);

  const std::string path = testing::TempDir() + "/bad_job.json";
  std::ofstream(path) << R"({"ga": {"populationSize": "many"}})";
  const absl::StatusOr<v1::JobSpec> bad = ReadJobFile(path);
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(bad.status().message().find("job file '" + path + "': "), absl::string_view::npos);
  EXPECT_NE(bad.status().message().find("ga.population_size"), absl::string_view::npos)
      << bad.status();
}

}  // namespace
}  // namespace pumatune::cli
