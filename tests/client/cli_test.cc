// Runs the real pumatune binary and checks its output, exit codes and error messages (SPEC 8).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "absl/strings/str_split.h"
#include "nlohmann/json.hpp"
#include "tests/client/subprocess.h"

namespace pumatune::cli {
namespace {

using test::Completed;
using test::RunPumatune;

const std::string kHandTuned =
    std::string(PUMATUNE_SOURCE_DIR) + "/client/examples/hand-tuned.json";
const std::string kZero = "0,0,0,0,0,0";

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

Completed Pumatune(const std::vector<std::string>& args) {
  return RunPumatune(args, ::testing::TempDir());
}

// Runs a command that must succeed and print one JSON object.
nlohmann::json PumatuneJson(const std::vector<std::string>& args) {
  const Completed c = Pumatune(args);
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_EQ(c.err, "");
  return nlohmann::json::parse(c.out);
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(ModelCommand, GravityOfAkbAtQz) {
  const nlohmann::json out =
      PumatuneJson({"model", "gravity", "--model", "puma560-akb", "--q", kZero, "--json"});
  EXPECT_EQ(out["model"], "puma560-akb");
  const std::vector<double> g = out["g"];
  const std::vector<double> expected = {0, -36.986, 0.249, 0, 0, 0};
  ASSERT_EQ(g.size(), 6u);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(g[i], expected[i], 1e-3) << "joint " << i + 1;
}

TEST(ModelCommand, ForwardKinematicsOfRtbAtQz) {
  const nlohmann::json out =
      PumatuneJson({"model", "fk", "--model", "puma560-rtb", "--q", kZero, "--json"});
  const std::vector<double> p = out["position"];
  const std::vector<double> expected = {0.4521, -0.15005, 0.4318};
  ASSERT_EQ(p.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(p[i], expected[i], 1e-9);
  const std::vector<std::vector<double>> R = out["rotation"];
  ASSERT_EQ(R.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    ASSERT_EQ(R[i].size(), 3u);
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(R[i][j], i == j ? 1 : 0, 1e-12);
  }
}

TEST(ModelCommand, MassMatrixIsSymmetricForBothModels) {
  for (const std::string model : {"puma560-akb", "puma560-rtb"}) {
    const nlohmann::json out = PumatuneJson(
        {"model", "mass", "--model", model, "--q", "0.3,-0.7,1.1,0.4,-0.9,2.0", "--json"});
    const std::vector<std::vector<double>> M = out["M"];
    ASSERT_EQ(M.size(), 6u);
    for (int i = 0; i < 6; ++i) {
      ASSERT_EQ(M[i].size(), 6u);
      EXPECT_GT(M[i][i], 0) << model;
      for (int j = 0; j < 6; ++j) EXPECT_NEAR(M[i][j], M[j][i], 1e-12) << model;
    }
  }
}

TEST(ModelCommand, JacobianIsSixBySix) {
  const nlohmann::json out =
      PumatuneJson({"model", "jacobian", "--q", "0.1,0.2,0.3,0.4,0.5,0.6", "--json"});
  ASSERT_EQ(out["J"].size(), 6u);
  for (const auto& row : out["J"]) EXPECT_EQ(row.size(), 6u);
}

TEST(ModelCommand, RneAtRestIsGravityAndAccelOfGravityIsZero) {
  const std::string q = "0.3,-0.7,1.1,0.4,-0.9,2.0";
  const std::vector<double> g = PumatuneJson({"model", "gravity", "--q", q, "--json"})["g"];
  const std::vector<double> tau =
      PumatuneJson({"model", "rne", "--q", q, "--qd", kZero, "--qdd", kZero, "--json"})["tau"];
  std::ostringstream g_text;
  g_text.precision(17);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(tau[i], g[i], 1e-12);
    g_text << (i ? "," : "") << g[i];
  }
  const std::vector<double> qdd =
      PumatuneJson({"model", "accel", "--q", q, "--tau", g_text.str(), "--json"})["qdd"];
  for (double a : qdd) EXPECT_NEAR(a, 0, 1e-9);
}

TEST(ModelCommand, TextOutputIsATable) {
  const Completed c = Pumatune({"model", "gravity", "--q", kZero});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("model puma560-akb"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("-36.9858"), std::string::npos) << c.out;
}

TEST(GainsCommand, RegeneratesTheShippedHandTunedFile) {
  const std::string path = TempPath("hand-tuned.json");
  const Completed c = Pumatune({"gains", "hand-tuned", "--model", "puma560-akb", "-o", path});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  std::ifstream generated(path), shipped(kHandTuned);
  const nlohmann::json a = nlohmann::json::parse(generated), b = nlohmann::json::parse(shipped);
  EXPECT_EQ(a["parameterization"], b["parameterization"]);
  ASSERT_EQ(a["genes"].size(), b["genes"].size());
  for (const auto& [name, value] : b["genes"].items()) {
    EXPECT_NEAR(a["genes"][name].get<double>(), value.get<double>(),
                1e-12 * (1 + std::abs(value.get<double>())))
        << name;
  }
}

TEST(SimulateCommand, HandTunedGainsOnTheStep) {
  const nlohmann::json out =
      PumatuneJson({"simulate", "--gains", kHandTuned, "--scenario", "step", "--json"});
  const double J = out["J"];
  EXPECT_TRUE(std::isfinite(J));
  EXPECT_LT(J, 1.0);
  EXPECT_EQ(out["scenario"], "step");
  EXPECT_EQ(out["diagnostics"]["diverged"], false);
  EXPECT_EQ(out["diagnostics"]["rms_error"].size(), 6u);
  EXPECT_DOUBLE_EQ(out["diagnostics"]["t_stop"].get<double>(), 5.0);
}

TEST(SimulateCommand, BothSolversPrintTheirSteps) {
  const nlohmann::json dopri5 =
      PumatuneJson({"simulate", "--gains", kHandTuned, "--scenario", "step", "--json"});
  EXPECT_EQ(dopri5["solver"], "dopri5");
  EXPECT_GT(dopri5["steps_accepted"].get<long>(), 100);
  EXPECT_LT(dopri5["steps_accepted"].get<long>(), 5000);  // longer steps than RK4's 1 ms here
  EXPECT_GE(dopri5["steps_rejected"].get<long>(), 0);
  EXPECT_GT(dopri5["min_step_s"].get<double>(), 0);
  const nlohmann::json rk4 = PumatuneJson(
      {"simulate", "--gains", kHandTuned, "--solver", "rk4", "--dt", "5e-4", "--json"});
  EXPECT_EQ(rk4["solver"], "rk4");
  EXPECT_EQ(rk4["steps_accepted"], 10000);
  EXPECT_EQ(rk4["steps_rejected"], 0);
  EXPECT_DOUBLE_EQ(rk4["min_step_s"].get<double>(), 5e-4);
  EXPECT_NEAR(rk4["J"].get<double>(), dopri5["J"].get<double>(), 1e-6 * dopri5["J"].get<double>());
  const nlohmann::json tight = PumatuneJson(
      {"simulate", "--gains", kHandTuned, "--rtol", "1e-11", "--atol", "1e-13", "--json"});
  EXPECT_GT(tight["steps_accepted"].get<long>(), dopri5["steps_accepted"].get<long>());
}

TEST(SimulateCommand, StepsFileHasEveryStepTheSolverTried) {
  const std::string steps = TempPath("steps.csv");
  const nlohmann::json out = PumatuneJson(
      {"simulate", "--gains", kHandTuned, "--scenario", "disturbance", "--steps", steps, "--json"});
  const std::vector<std::string> lines = Lines(steps);
  ASSERT_EQ(lines[0], "t_s,h_s,error,accepted");
  long accepted = 0, rejected = 0;
  bool at_load = false;
  for (size_t k = 1; k < lines.size(); ++k) {
    const std::vector<std::string> cells = absl::StrSplit(lines[k], ',');
    ASSERT_EQ(cells.size(), 4u) << lines[k];
    (cells[3] == "1" ? accepted : rejected) += 1;
    // A step starts exactly at the load's start: 2.6 s is a break point.
    if (cells[3] == "1" && std::stod(cells[0]) == 2.6) at_load = true;
  }
  EXPECT_EQ(accepted, out["steps_accepted"].get<long>());
  EXPECT_EQ(rejected, out["steps_rejected"].get<long>());
  EXPECT_TRUE(at_load);
}

TEST(SimulateCommand, TraceHasTheHeaderAndOneRowPerStep) {
  const std::string trace = TempPath("trace.csv");
  const Completed c =
      Pumatune({"simulate", "--gains", kHandTuned, "--scenario", "step", "--trace", trace});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  EXPECT_NE(c.out.find("J = "), std::string::npos) << c.out;
  const std::vector<std::string> lines = Lines(trace);
  ASSERT_EQ(lines.size(), 1u + 5001u);
  EXPECT_EQ(lines[0].rfind("t,theta_d1,", 0), 0u) << lines[0];
  const auto columns = [](const std::string& line) {
    return std::count(line.begin(), line.end(), ',') + 1;
  };
  EXPECT_EQ(columns(lines[0]), 1 + 6 * 6 + 5 * 6);
  EXPECT_EQ(columns(lines[1]), columns(lines[0]));
  EXPECT_EQ(lines[1].rfind("0,", 0), 0u) << lines[1];
  EXPECT_EQ(lines.back().rfind("5,", 0), 0u) << lines.back();
}

TEST(SimulateCommand, EveryScenarioAndActuatorMode) {
  for (const std::string scenario : {"sinusoid", "disturbance"}) {
    for (const std::string actuators : {"unlimited", "table4"}) {
      const nlohmann::json out = PumatuneJson({"simulate", "--gains", kHandTuned, "--scenario",
                                               scenario, "--actuators", actuators, "--json"});
      EXPECT_TRUE(std::isfinite(out["J"].get<double>())) << scenario << " " << actuators;
      EXPECT_EQ(out["actuators"], actuators);
    }
  }
  const nlohmann::json out =
      PumatuneJson({"simulate", "--gains", kHandTuned, "--actuators", "per-joint", "--tau-limit",
                    "100,200,300,30,30,30", "--fitness-reference", "desired", "--json"});
  EXPECT_EQ(out["fitness_reference"], "desired");
}

TEST(SimulateCommand, CustomScenarioFromCsv) {
  const std::string csv = TempPath("trajectory.csv");
  WriteText(csv,
            "t,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n1,0.2,-0.1,0.1,0,0,0\n2,0.2,-0.1,0.1,0,0,0\n");
  const nlohmann::json out =
      PumatuneJson({"simulate", "--gains", kHandTuned, "--scenario", "custom", "--trajectory", csv,
                    "--duration", "1.5", "--json"});
  EXPECT_EQ(out["scenario"], "custom");
  EXPECT_DOUBLE_EQ(out["diagnostics"]["t_stop"].get<double>(), 1.5);
  EXPECT_LT(out["J"].get<double>(), 1.0);
}

TEST(Help, EveryCommandHasHelpAndExitsZero) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--help"},
                                             {"model", "--help"},
                                             {"model", "fk", "--help"},
                                             {"model", "accel", "--help"},
                                             {"simulate", "--help"},
                                             {"gains", "hand-tuned", "--help"}}) {
    const Completed c = Pumatune(args);
    EXPECT_EQ(c.exit_code, 0) << args.front();
    EXPECT_NE(c.out.find("Usage: pumatune"), std::string::npos) << c.out;
  }
}

// Bad input: exit code 2 and a message on stderr that names the field. An argument "@name" is
// the temporary file `name`, written with the content `files` gives it before the run.
struct BadInput {
  std::string name;
  std::vector<std::string> args;
  std::string message;
  std::vector<std::pair<std::string, std::string>> files = {};
};

// Prints the case by its name in CTest's listing rather than as raw bytes.
void PrintTo(const BadInput& input, std::ostream* os) { *os << input.name; }

class BadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST(BadInput, GainsFileWithAMissingGene) {
  std::ifstream in(kHandTuned);
  nlohmann::json document = nlohmann::json::parse(in);
  document["genes"].erase("Kv3");
  const std::string path = TempPath("no_kv3.json");
  WriteText(path, document.dump());
  const Completed c = Pumatune({"simulate", "--gains", path});
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("gains file '" + path + "': genes.Kv3: missing"), std::string::npos)
      << c.err;
}

TEST_P(BadInputTest, ExitsTwoNamingTheField) {
  for (const auto& [name, text] : GetParam().files) {
    WriteText(TempPath(name), text);
  }
  std::vector<std::string> args = GetParam().args;
  for (std::string& arg : args) {
    if (arg.rfind('@', 0) == 0) arg = TempPath(arg.substr(1));
  }
  const Completed c = Pumatune(args);
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find(GetParam().message), std::string::npos) << c.err;
  EXPECT_EQ(c.out, "");
}

INSTANTIATE_TEST_SUITE_P(
    All, BadInputTest,
    ::testing::Values(
        BadInput{"WrongLength",
                 {"model", "gravity", "--q", "0,0,0,0,0"},
                 "--q: expected 6 comma-separated numbers, got 5"},
        BadInput{"NaN",
                 {"model", "rne", "--q", kZero, "--qd", "0,0,nan,0,0,0"},
                 "--qd: element 3 is not a finite number ('nan')"},
        BadInput{"UnknownModel",
                 {"model", "fk", "--model", "puma999", "--q", kZero},
                 "unknown model 'puma999'"},
        BadInput{"UnknownModelInSimulate",
                 {"simulate", "--gains", kHandTuned, "--model", "puma999"},
                 "unknown model 'puma999'"},
        BadInput{"UnknownScenario",
                 {"simulate", "--gains", kHandTuned, "--scenario", "spiral"},
                 "--scenario: unknown scenario 'spiral'"},
        BadInput{"UnreadableGainsFile",
                 {"simulate", "--gains", "/nonexistent/gains.json"},
                 "gains file '/nonexistent/gains.json': cannot read"},
        BadInput{"MalformedGainsFile",
                 {"simulate", "--gains", "@malformed.json"},
                 "malformed JSON: [json.exception.parse_error.101] parse error at line 1",
                 {{"malformed.json", "{\"genes\": [1,}"}}},
        BadInput{"UnknownActuators",
                 {"simulate", "--gains", kHandTuned, "--actuators", "huge"},
                 "actuators: unknown mode 'huge'"},
        BadInput{"PerJointWithoutLimits",
                 {"simulate", "--gains", kHandTuned, "--actuators", "per-joint"},
                 "--tau-limit: required"},
        BadInput{"UnknownFitnessReference",
                 {"simulate", "--gains", kHandTuned, "--fitness-reference", "xm"},
                 "--fitness-reference"},
        BadInput{"CustomWithoutTrajectory",
                 {"simulate", "--gains", kHandTuned, "--scenario", "custom"},
                 "--trajectory: required with --scenario custom"},
        BadInput{
            "MalformedTrajectory",
            {"simulate", "--gains", kHandTuned, "--scenario", "custom", "--trajectory", "@bad.csv"},
            "line 3: field q2: 'x' is not a finite number",
            {{"bad.csv", "t,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n1,0,x,0,0,0,0\n"}}},
        BadInput{"MissingRequiredOption", {"model", "fk"}, "--q is required"},
        BadInput{"UnknownOption",
                 {"model", "fk", "--q", kZero, "--qd", kZero},
                 "The following arguments were not expected"},
        BadInput{"NoCommand", {}, "A subcommand is required"},
        BadInput{"UnknownSolver",
                 {"simulate", "--gains", kHandTuned, "--solver", "ode45"},
                 "--solver: unknown solver 'ode45'; expected dopri5 or rk4"},
        BadInput{"ZeroRtol",
                 {"simulate", "--gains", kHandTuned, "--rtol", "0"},
                 "--rtol: must be in [1e-14, 0.1], got 0"},
        BadInput{"AbsurdRtol",
                 {"simulate", "--gains", kHandTuned, "--rtol", "1e-16"},
                 "--rtol: must be in [1e-14, 0.1], got 1e-16"},
        BadInput{"NegativeAtol",
                 {"simulate", "--gains", kHandTuned, "--atol", "-1"},
                 "--atol: must be in (0, 1], got -1"},
        BadInput{"MaxStepOverDuration",
                 {"simulate", "--gains", kHandTuned, "--max-step", "10"},
                 "--max-step: must be in [0, 5] s"},
        BadInput{"RtolWithRk4",
                 {"simulate", "--gains", kHandTuned, "--solver", "rk4", "--rtol", "1e-6"},
                 "--rtol: for --solver dopri5 only"},
        BadInput{"TinyDt",
                 {"simulate", "--gains", kHandTuned, "--dt", "1e-9"},
                 "--dt: must be in [1e-05, 0.01] s, got 1e-09"},
        BadInput{"UnwritableTrace",
                 {"simulate", "--gains", kHandTuned, "--trace", "/nonexistent/trace.csv"},
                 "trace: cannot write '/nonexistent/trace.csv'"}),
    [](const ::testing::TestParamInfo<BadInput>& p) { return p.param.name; });

}  // namespace
}  // namespace pumatune::cli
