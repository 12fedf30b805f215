// `pumatune report` against the real coordinator and workers as processes (tests/integration/
// cluster.h): every figure of a small MRAC job as a valid PNG and SVG, index.html referencing
// exactly the images there and opening in headless Chromium without errors, the same data from
// TraceGenome and from --local, and exit code 2 for bad input. The path figures (Figs. 20–21)
// of a small path job from the coordinator's GetPath, and of a GetPathResponse built here.
#include "client/report/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "client/report/path_report.h"
#include "tests/integration/cluster.h"
#include "tests/integration/job_specs.h"
#include "tests/integration/process.h"
#include "tests/integration/status_macros.h"

namespace pumatune::integration {
namespace {

namespace fs = std::filesystem;

constexpr absl::Duration kChromiumTimeout = absl::Seconds(60);

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

uint32_t BigEndian(const std::string& bytes, size_t at) {
  uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

// A PNG: the signature, then an IHDR chunk with a width and height > 0.
void ExpectPng(const fs::path& path) {
  const std::string png = Read(path);
  ASSERT_GE(png.size(), 24u) << path;
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << path;
  EXPECT_EQ(png.substr(12, 4), "IHDR") << path;
  EXPECT_GT(BigEndian(png, 16), 0u) << path;
  EXPECT_GT(BigEndian(png, 20), 0u) << path;
}

// An SVG: XML whose root element is <svg ...>...</svg>, with at least one drawn path.
void ExpectSvg(const fs::path& path) {
  const std::string svg = Read(path);
  const std::regex root(R"(^\s*(<\?xml[^>]*\?>\s*)?(<!DOCTYPE[^>]*>\s*)?<svg[\s>])");
  EXPECT_TRUE(std::regex_search(svg, root)) << path << ": " << svg.substr(0, 200);
  EXPECT_TRUE(absl::StrContains(svg, "</svg>")) << path;
  EXPECT_TRUE(absl::StrContains(svg, "<path")) << path;
}

std::set<std::string> FilesEndingIn(const fs::path& dir, const std::string& suffix) {
  std::set<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (absl::EndsWith(name, suffix)) names.insert(name);
  }
  return names;
}

// Every src="..." and href="..." of index.html.
std::set<std::string> References(const fs::path& dir) {
  const std::string html = Read(dir / "index.html");
  std::set<std::string> refs;
  const std::regex attribute(R"re((src|href)="([^"]*)")re");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), attribute);
       it != std::sregex_iterator(); ++it) {
    refs.insert((*it)[2]);
  }
  return refs;
}

// The report in `dir` has every figure `stems` names as .gp, .png and .svg, valid images, and an
// index.html that references each image and no file that is missing.
void ExpectReport(const fs::path& dir, const std::vector<std::string>& stems) {
  const std::set<std::string> refs = References(dir);
  for (const std::string& stem : stems) {
    SCOPED_TRACE(stem);
    EXPECT_TRUE(fs::exists(dir / (stem + ".gp")));
    ExpectPng(dir / (stem + ".png"));
    ExpectSvg(dir / (stem + ".svg"));
  }
  std::set<std::string> images = FilesEndingIn(dir, ".png");
  images.merge(FilesEndingIn(dir, ".svg"));
  EXPECT_EQ(images.size(), 2 * stems.size());
  for (const std::string& image : images) EXPECT_TRUE(refs.contains(image)) << image;
  for (const std::string& ref : refs) EXPECT_TRUE(fs::exists(dir / ref)) << "missing " << ref;
}

std::string FindOnPath(const std::string& name) {
  for (absl::string_view entry : absl::StrSplit(std::getenv("PATH"), ':')) {
    std::string candidate = absl::StrCat(entry, "/", name);
    if (!entry.empty() && access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

// Opens DIR/index.html in headless Chromium: a screenshot, and no console or loading errors.
// The screenshot is copied to the test's artifacts directory under the build, with the report.
void ExpectOpensInChromium(const fs::path& dir, const std::string& artifact) {
  const std::string chromium = FindOnPath("chromium");
  ASSERT_FALSE(chromium.empty())
      << "chromium is not installed (Debian package chromium; deploy/deps.sh installs it)";
  const fs::path screenshot = dir / "screenshot.png";
  absl::StatusOr<std::unique_ptr<Process>> p = Process::Start(
      chromium,
      {"--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0",
       absl::StrCat("--user-data-dir=", (dir.parent_path() / "chromium-profile").string()),
       absl::StrCat("--screenshot=", screenshot.string()), "--window-size=1280,4000",
       absl::StrCat("file://", fs::absolute(dir / "index.html").string())},
      (dir.parent_path() / "chromium").string());
  ASSERT_TRUE(p.ok()) << p.status();
  const std::optional<int> status = (*p)->WaitExit(kChromiumTimeout);
  ASSERT_TRUE(status.has_value()) << "chromium did not end";
  const std::string err = (*p)->Stderr();
  EXPECT_EQ(DescribeWaitStatus(*status), "exit 0") << err;
  for (const char* error : {"Uncaught", "Failed to load resource", "ERR_FILE_NOT_FOUND"}) {
    EXPECT_FALSE(absl::StrContains(err, error)) << err;
  }
  ExpectPng(screenshot);
  const fs::path out = fs::path(PUMATUNE_TEST_ARTIFACTS) / artifact;
  fs::remove_all(out);
  fs::create_directories(out.parent_path());
  fs::copy(dir, out, fs::copy_options::recursive);
  std::cout << "report and screenshot: " << (out / "screenshot.png").string() << "\n";
}

// The figures of an MRAC job tuned on one step scenario that is not the paper's (1 s): Figs.
// 4–19, and its own scenario drawn as Figs. 5–8.
std::vector<std::string> MracStems() {
  return {"fig04_fitness",
          "fig05_step_unlimited_error_j13",
          "fig05_step_unlimited_model_error_j13",
          "fig06_step_unlimited_error_j46",
          "fig06_step_unlimited_model_error_j46",
          "fig07_step_unlimited_torque_j13",
          "fig07_step_unlimited_torque_j13_zoom",
          "fig08_step_unlimited_torque_j46",
          "fig08_step_unlimited_torque_j46_zoom",
          "fig09_step_table4_torque_j13",
          "fig09_step_table4_torque_j13_zoom",
          "fig10_step_table4_torque_j46",
          "fig10_step_table4_torque_j46_zoom",
          "fig11_sinusoid_unlimited_desired",
          "fig12_sinusoid_unlimited_error_j13",
          "fig12_sinusoid_unlimited_model_error_j13",
          "fig13_sinusoid_unlimited_error_j46",
          "fig13_sinusoid_unlimited_model_error_j46",
          "fig14_sinusoid_unlimited_torque_j13",
          "fig14_sinusoid_unlimited_torque_j13_zoom",
          "fig15_sinusoid_unlimited_torque_j46",
          "fig15_sinusoid_unlimited_torque_j46_zoom",
          "fig16_disturbance_unlimited_response",
          "fig16_disturbance_unlimited_error_j13",
          "fig16_disturbance_unlimited_error_j13_zoom",
          "fig16_disturbance_unlimited_model_error_j13",
          "fig17_disturbance_unlimited_error_j46",
          "fig17_disturbance_unlimited_error_j46_zoom",
          "fig17_disturbance_unlimited_model_error_j46",
          "fig18_disturbance_unlimited_torque_j13",
          "fig18_disturbance_unlimited_torque_j13_zoom",
          "fig19_disturbance_unlimited_torque_j46",
          "fig19_disturbance_unlimited_torque_j46_zoom",
          "job_scenario1_step_unlimited_error_j13",
          "job_scenario1_step_unlimited_model_error_j13",
          "job_scenario1_step_unlimited_error_j46",
          "job_scenario1_step_unlimited_model_error_j46",
          "job_scenario1_step_unlimited_torque_j13",
          "job_scenario1_step_unlimited_torque_j46"};
}

class ReportTest : public ClusterTest {
 protected:
  CliRun Run(std::vector<std::string> args) {
    absl::StatusOr<CliRun> run = RunCli(std::move(args));
    EXPECT_TRUE(run.ok()) << run.status();
    return run.ok() ? *std::move(run) : CliRun{};
  }
};

TEST_F(ReportTest, MracJobFiguresOnTheServiceAndLocallyAreTheSame) {
  ASSERT_OK(StartCoordinator());
  for (int w = 0; w < 2; ++w) ASSERT_OK(StartWorker().status());
  v1::JobSpec spec = MracJob(/*seed=*/5, /*generations=*/2, /*islands=*/2, /*population=*/6);
  spec.mutable_mrac()->mutable_scenarios(0)->set_duration_s(1.0);
  ASSERT_OK_AND_ASSIGN(const v1::Job submitted, Client().Submit(spec));
  ASSERT_OK_AND_ASSIGN(const v1::Job job, Client().WaitForEnd(submitted.id(), kJobTimeout));
  ASSERT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.reason();

  const fs::path service = fs::path(dir()) / "service" / "report";
  const fs::path local = fs::path(dir()) / "local" / "report";
  const std::string id = std::to_string(job.id());
  CliRun run = Run({"report", id, "-o", service.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(absl::StrContains(run.out, "index.html")) << run.out;
  run = Run({"report", id, "-o", local.string(), "--local"});
  ASSERT_EQ(run.exit_code, 0) << run.err;

  ExpectReport(service, MracStems());
  const std::string html = Read(service / "index.html");
  EXPECT_TRUE(absl::StrContains(html, "tuned on")) << html;
  EXPECT_TRUE(absl::StrContains(html, "step, unlimited actuators, 1 s (weight 1)")) << html;
  EXPECT_TRUE(absl::StrContains(html, "re-simulated on the coordinator (TraceGenome)")) << html;
  // The validation the coordinator stored when the job succeeded, and the tables per kind of run.
  for (const char* text :
       {"Validation: the best gains on the validation set", " runs: ", "asking more than tau_max",
        "Step runs: diagnostics per joint", "Tracking runs: the tracking error",
        "Disturbance runs: the load", "max |τcmd| / τmax"}) {
    EXPECT_TRUE(absl::StrContains(html, text)) << text;
  }
  EXPECT_TRUE(absl::StrContains(html, "Kp1")) << html;
  EXPECT_TRUE(absl::StrContains(html, "settling (s)")) << html;

  // The data behind every figure, and the diagnostics, are the same both ways.
  const std::set<std::string> dats = FilesEndingIn(service, ".dat");
  EXPECT_EQ(dats, FilesEndingIn(local, ".dat"));
  EXPECT_TRUE(dats.contains("scenario1_step_unlimited.dat"));
  for (const std::string& dat : dats) {
    std::string a = Read(service / dat), b = Read(local / dat);
    // The first comment line says how the run was simulated; the numbers must not differ.
    a = a.substr(a.find('\n')), b = b.substr(b.find('\n'));
    EXPECT_EQ(a, b) << dat;
  }

  ExpectOpensInChromium(service, "MracJob");
}

TEST_F(ReportTest, BadInputExitsTwo) {
  ASSERT_OK(StartCoordinator());
  CliRun run = Run({"report", "42", "-o", (fs::path(dir()) / "r").string()});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "no job '42'")) << run.err;

  const fs::path file = fs::path(dir()) / "a-file";
  std::ofstream(file) << "x";
  run = Run({"report", "1", "-o", (file / "report").string()});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "-o: cannot create the directory")) << run.err;

  run = Run({"report", "x", "-o", (fs::path(dir()) / "r").string()});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  // A comparison is of at most 4 jobs, each of them MRAC tuning.
  run = Run({"report", "1", "2", "3", "4", "5", "-o", (fs::path(dir()) / "r").string()});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "JOB: At Most 4 required but received 5")) << run.err;
}

// A job tuned on Table 4's actuators gets its own scenario's figures, the torques at the limits;
// one whose every genome diverges names where its runs stopped.
TEST_F(ReportTest, ATable4JobAndADivergingJob) {
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  v1::JobSpec table4 = MracJob(/*seed=*/7, /*generations=*/1, /*islands=*/1, /*population=*/4);
  table4.mutable_mrac()->mutable_scenarios(0)->set_duration_s(0.5);
  table4.mutable_mrac()->mutable_scenarios(0)->set_actuators(v1::ACTUATOR_MODE_TABLE4);
  v1::JobSpec diverging =
      DivergingMracJob(/*seed=*/4, /*generations=*/1, /*islands=*/1, /*population=*/4);
  diverging.mutable_mrac()->mutable_scenarios(0)->set_duration_s(0.5);
  std::vector<int64_t> ids;
  for (const v1::JobSpec& spec : {table4, diverging}) {
    ASSERT_OK_AND_ASSIGN(const v1::Job submitted, Client().Submit(spec));
    ASSERT_OK_AND_ASSIGN(const v1::Job job, Client().WaitForEnd(submitted.id(), kJobTimeout));
    ASSERT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.reason();
    ids.push_back(job.id());
  }

  const fs::path t4 = fs::path(dir()) / "table4";
  CliRun run = Run({"report", std::to_string(ids[0]), "-o", t4.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::vector<std::string> stems = MracStems();
  for (std::string& stem : stems) {
    if (absl::StartsWith(stem, "job_scenario1_step_unlimited")) {
      stem.replace(0, std::string("job_scenario1_step_unlimited").size(),
                   "job_scenario1_step_table4");
    }
  }
  ExpectReport(t4, stems);
  EXPECT_TRUE(absl::StrContains(Read(t4 / "job_scenario1_step_table4_torque_j13.gp"), "±τmax1"));

  const fs::path bad = fs::path(dir()) / "diverging";
  run = Run({"report", std::to_string(ids[1]), "-o", bad.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string html = Read(bad / "index.html");
  EXPECT_TRUE(absl::StrContains(html, "<td>diverged at t = ")) << "the runs table names none";
  EXPECT_TRUE(
      absl::StrContains(Read(bad / "fig05_step_unlimited_error_j13.gp"), "diverged at t = "));
  ExpectOpensInChromium(bad, "Diverging");
}

// Two MRAC jobs of different seeds side by side: every figure, each job labelled, the J table.
TEST_F(ReportTest, AComparisonOverlaysTheJobsLabelled) {
  ASSERT_OK(StartCoordinator());
  for (int w = 0; w < 2; ++w) ASSERT_OK(StartWorker().status());
  std::vector<int64_t> ids;
  for (uint64_t seed : {5, 6}) {
    v1::JobSpec spec = MracJob(seed, /*generations=*/2, /*islands=*/1, /*population=*/6);
    spec.set_name(absl::StrCat("seed-", seed));
    spec.mutable_mrac()->mutable_scenarios(0)->set_duration_s(1.0);
    ASSERT_OK_AND_ASSIGN(const v1::Job submitted, Client().Submit(spec));
    ASSERT_OK_AND_ASSIGN(const v1::Job job, Client().WaitForEnd(submitted.id(), kJobTimeout));
    ASSERT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.reason();
    ids.push_back(job.id());
  }
  const fs::path report = fs::path(dir()) / "compare";
  CliRun run =
      Run({"report", std::to_string(ids[0]), std::to_string(ids[1]), "-o", report.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ExpectReport(report,
               {"compare_fitness", "compare_step", "compare_sinusoid", "compare_disturbance"});
  const std::string html = Read(report / "index.html");
  for (const std::string& text :
       {absl::StrCat("job ", ids[0], " (seed-5)"), absl::StrCat("job ", ids[1], " (seed-6)"),
        std::string("J of each job's best gains on the paper's scenarios")}) {
    EXPECT_TRUE(absl::StrContains(html, text)) << text;
  }
  const std::string step = Read(report / "compare_step.gp");
  EXPECT_TRUE(absl::StrContains(step, absl::StrCat("job", ids[0], "_step_unlimited.dat"))) << step;
  EXPECT_TRUE(absl::StrContains(step, absl::StrCat("job", ids[1], "_step_unlimited.dat"))) << step;
  ExpectOpensInChromium(report, "Comparison");

  // A path job is not compared.
  run = Run({"plan", "--path", "line", "--points", "2", "--generations", "2", "--population", "6",
             "--hold", "0.2"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = Run({"report", std::to_string(ids[0]), std::to_string(ids[1] + 1), "-o",
             (fs::path(dir()) / "mixed").string()});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "is not an MRAC tuning job")) << run.err;
}

TEST_F(ReportTest, PathJobFiguresFromGetPath) {
  ASSERT_OK(StartCoordinator());
  ASSERT_OK(StartWorker().status());
  CliRun run = Run({"plan", "--path", "line", "--points", "6", "--generations", "5", "--population",
                    "10", "--hold", "0.2"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ASSERT_OK_AND_ASSIGN(const v1::Job job, Client().WaitForEnd(1, kJobTimeout));
  ASSERT_EQ(job.state(), v1::JOB_STATE_SUCCEEDED) << job.reason();
  const fs::path report = fs::path(dir()) / "report";
  run = Run({"report", "1", "-o", report.string(), "--points", "2,6"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::vector<std::string> stems = {"fig20_convergence", "fig21_path_3d", "fig21_path_yz",
                                    "fig21_path_xy"};
  if (job.path().tracked()) stems.push_back("fig21_deviation");
  ExpectReport(report, stems);
  EXPECT_TRUE(fs::exists(report / "fig20_point2.dat"));
  EXPECT_TRUE(fs::exists(report / "fig20_point6.dat"));
  run = Run({"report", "1", "-o", report.string(), "--points", "7"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_TRUE(absl::StrContains(run.err, "--points: point 7")) << run.err;
}

// A path job's GetPath as the coordinator would answer: a circle of 12 points of radius 0.1 m in
// the y-z plane, each point's GA over 5 generations, and a tracked path 2 mm off the desired one.
v1::GetPathResponse CirclePath() {
  v1::GetPathResponse path;
  constexpr int kPoints = 12;
  const auto set = [](v1::Point3* p, double x, double y, double z) {
    p->set_x(x), p->set_y(y), p->set_z(z);
  };
  const double x0 = 0.45, y0 = 0.15, z0 = 0.43, r = 0.1;
  path.mutable_summary()->set_points(kPoints);
  path.mutable_summary()->set_planned(kPoints);
  path.mutable_summary()->set_tracked(true);
  path.mutable_summary()->set_max_deviation_m(0.002);
  set(path.mutable_start()->mutable_reached(), x0, y0, z0);
  for (int k = 1; k <= kPoints; ++k) {
    const double s = 2 * M_PI * k / kPoints;
    v1::Waypoint* w = path.add_waypoints();
    w->set_index(k);
    set(w->mutable_target(), x0, y0 + r * (std::cos(s) - 1), z0 + r * std::sin(s));
    set(w->mutable_reached(), x0, y0 + r * (std::cos(s) - 1), z0 + r * std::sin(s) + 1e-4);
    w->set_fitness(0.01);
    w->set_within_tolerance(true);
    for (int g = 0; g <= 4; ++g) {
      v1::PathPointGeneration* h = path.add_history();
      h->set_point(k);
      h->set_generation(g);
      h->set_best(1.0 / (1 + g * g));
      h->set_mean(4.0 / (1 + g));
    }
  }
  for (int i = 0; i <= 240; ++i) {
    const double s = 2 * M_PI * i / 240;
    v1::TrackedSample* t = path.add_track();
    t->set_t(0.025 * i);
    set(t->mutable_desired(), x0, y0 + r * (std::cos(s) - 1), z0 + r * std::sin(s));
    // 2 mm off the path's plane and 0.1 rad behind along it.
    set(t->mutable_actual(), x0 + 0.002, y0 + r * (std::cos(s - 0.1) - 1),
        z0 + r * std::sin(s - 0.1));
    t->set_deviation_m(0.002);
  }
  return path;
}

TEST(PathReport, FiguresFromAGetPathResponse) {
  const fs::path dir = fs::path(testing::TempDir()) / "path-report" / "report";
  fs::remove_all(dir.parent_path());
  fs::create_directories(dir);
  const v1::GetPathResponse path = CirclePath();
  ASSERT_OK_AND_ASSIGN(const std::vector<uint32_t> points, cli::report::ChoosePoints({}, 12));
  EXPECT_EQ(points, (std::vector<uint32_t>{1, 12}));
  EXPECT_EQ(cli::report::ChoosePoints({13}, 12).status().code(),
            absl::StatusCode::kInvalidArgument);
  ASSERT_OK_AND_ASSIGN(cli::report::PathReport report,
                       cli::report::WritePathData(path, points, dir.string()));
  cli::report::Page page;
  page.title = "path";
  page.sections = report.sections;
  page.tables = report.tables;
  const std::string gnuplot = FindOnPath("gnuplot");
  ASSERT_FALSE(gnuplot.empty()) << "gnuplot is not installed (deploy/deps.sh installs it)";
  ASSERT_OK(cli::report::WritePage(page, dir.string(), gnuplot).status());
  ExpectReport(dir, {"fig20_convergence", "fig21_path_3d", "fig21_path_yz", "fig21_path_xy",
                     "fig21_deviation"});
  EXPECT_TRUE(absl::StrContains(Read(dir / "fig20_point12.dat"), "0.5 2"));
  // In mm, at equal scales with equal tick spacing; the 3-D view with equal axes.
  const std::string xy = Read(dir / "fig21_path_xy.gp");
  EXPECT_TRUE(absl::StrContains(xy, "set size ratio -1")) << xy;
  EXPECT_TRUE(absl::StrContains(xy, "\"x (mm)\"")) << xy;
  EXPECT_TRUE(absl::StrContains(xy, "using ($2*1e3):($3*1e3)")) << xy;
  const std::regex tics(R"(set xtics (\S+)\nset yrange \[[^\]]*\]\nset ytics (\S+)\n)");
  std::smatch step;
  ASSERT_TRUE(std::regex_search(xy, step, tics)) << xy;
  EXPECT_EQ(step[1], step[2]) << xy;
  EXPECT_TRUE(absl::StrContains(Read(dir / "fig21_path_3d.gp"), "set view equal xyz"));
  // Both deviations: the same-time one also counts the lag along the path.
  const std::string deviation = Read(dir / "fig21_deviation.gp");
  EXPECT_TRUE(absl::StrContains(deviation, "using 1:($9*1e3)")) << deviation;
  EXPECT_TRUE(absl::StrContains(deviation, "using 1:($8*1e3)")) << deviation;
  const std::string track = Read(dir / "fig21_track.dat");
  EXPECT_TRUE(absl::StrContains(track, "deviation same_time\n")) << track.substr(0, 400);
  ExpectOpensInChromium(dir, "PathReport");
}

}  // namespace
}  // namespace pumatune::integration
