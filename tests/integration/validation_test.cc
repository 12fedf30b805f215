// Every succeeded MRAC job's best is validated on the validation set (issue "Tuning a control
// engineer would deploy"): stored in SQLite, printed by `pumatune validate JOB`, and the same as
// `pumatune validate --gains` computes in process from the job's best gains file.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "nlohmann/json.hpp"
#include "tests/integration/cluster.h"
#include "tests/integration/database.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteFile(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

using ValidationTest = ClusterTest;

TEST_F(ValidationTest, AFinishedJobsBestIsValidatedStoredAndPrinted) {
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  CoordinatorClient client = Client();
  // With a robust adaptation law, which the best's gains file must carry for the rows to agree.
  v1::JobSpec spec = MracJob(3, 2, 1, 8);
  v1::Adaptation& adaptation = *spec.mutable_mrac()->mutable_adaptation();
  adaptation.set_sigma(0.5);
  adaptation.set_project(true);
  adaptation.set_freeze_on_saturation(true);
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(spec));
  const std::string id = absl::StrCat(job.id());

  ASSERT_OK_AND_ASSIGN(const v1::Job end, client.WaitForEnd(job.id(), kJobTimeout));
  ASSERT_EQ(end.state(), v1::JOB_STATE_SUCCEEDED) << end.reason();
  EXPECT_TRUE(absl::StrContains(end.reason(), "; validated on 38 runs: ")) << end.reason();

  ASSERT_OK_AND_ASSIGN(const CliRun stored, RunCli({"validate", id, "--json"}));
  ASSERT_EQ(stored.exit_code, 0) << stored.err;
  const nlohmann::json rows = nlohmann::json::parse(stored.out)["rows"];
  ASSERT_EQ(rows.size(), 38u);
  EXPECT_EQ(rows[0]["scenario"], "step");
  EXPECT_EQ(rows[37]["duration_s"], 20);

  // In process, from the best's gains file: the same rows, number for number.
  const std::string gains = dir() + "/best.json";
  ASSERT_OK_AND_ASSIGN(const CliRun best, RunCli({"best", id, "-o", gains}));
  ASSERT_EQ(best.exit_code, 0) << best.err;
  ASSERT_OK_AND_ASSIGN(const CliRun local, RunCli({"validate", "--gains", gains, "--json"}));
  ASSERT_EQ(local.exit_code, 0) << local.err;
  EXPECT_EQ(nlohmann::json::parse(local.out)["rows"], rows);
  // Without the adaptation law the same genes are another controller.
  nlohmann::json file = nlohmann::json::parse(ReadFile(gains));
  ASSERT_EQ(file["adaptation"]["sigma"], 0.5);
  file.erase("adaptation");
  WriteFile(dir() + "/eq26.json", file.dump());
  ASSERT_OK_AND_ASSIGN(const CliRun eq26,
                       RunCli({"validate", "--gains", dir() + "/eq26.json", "--json"}));
  ASSERT_EQ(eq26.exit_code, 0) << eq26.err;
  EXPECT_NE(nlohmann::json::parse(eq26.out)["rows"], rows);

  ASSERT_OK_AND_ASSIGN(const CliRun table, RunCli({"validate", id}));
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_TRUE(absl::StrContains(table.out, "sinusoid 20 s")) << table.out;
  EXPECT_TRUE(absl::StrContains(table.out, "payload 2.5 kg at (0, 0, 0.05) m, friction x1.2"))
      << table.out;
  EXPECT_TRUE(absl::StrContains(table.out, "38 runs: ")) << table.out;

  ASSERT_OK_AND_ASSIGN(const Database db, Database::OpenReadOnly(db_path()));
  ASSERT_OK_AND_ASSIGN(
      const std::vector<Row> count,
      db.Query(absl::StrCat("SELECT COUNT(*) FROM job_validations WHERE job_id = ", id)));
  EXPECT_EQ(std::get<int64_t>(count[0][0]), 38);

  // `show` gives the best run by run.
  ASSERT_OK_AND_ASSIGN(const CliRun show, RunCli({"show", id}));
  EXPECT_TRUE(absl::StrContains(show.out, "best, run by run:")) << show.out;
  EXPECT_TRUE(absl::StrContains(show.out, "hard violation 0: feasible")) << show.out;
}

TEST_F(ValidationTest, BadRequestsExitWithTheirCodes) {
  ASSERT_OK(StartCoordinator());
  ASSERT_OK_AND_ASSIGN(const CliRun unknown, RunCli({"validate", "999"}));
  EXPECT_EQ(unknown.exit_code, 1) << unknown.err;
  ASSERT_OK_AND_ASSIGN(const CliRun none, RunCli({"validate"}));
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_TRUE(absl::StrContains(none.err, "--gains")) << none.err;
  ASSERT_OK_AND_ASSIGN(const CliRun both, RunCli({"validate", "1", "--gains", "x.json"}));
  EXPECT_EQ(both.exit_code, 2);
  ASSERT_OK_AND_ASSIGN(const CliRun missing,
                       RunCli({"validate", "--gains", dir() + "/missing.json"}));
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
  EXPECT_TRUE(absl::StrContains(missing.err, "missing.json")) << missing.err;

  // A job that is still queued (no worker) has no validation yet: FAILED_PRECONDITION, exit 1.
  CoordinatorClient client = Client();
  ASSERT_OK_AND_ASSIGN(const v1::Job job, client.Submit(MracJob(3, 2, 1, 8)));
  ASSERT_OK_AND_ASSIGN(const CliRun early, RunCli({"validate", absl::StrCat(job.id())}));
  EXPECT_EQ(early.exit_code, 1);
  EXPECT_TRUE(absl::StrContains(early.err, "no validation")) << early.err;
}

}  // namespace
}  // namespace pumatune::integration
