#include "client/files/gains_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

namespace pumatune::cli {
namespace {

using control::Parameterization;

std::string TempPath(const std::string& name) { return testing::TempDir() + "/" + name; }

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

// A genome of uniform values within the default bounds, from a fixed seed.
std::vector<double> RandomGenome(Parameterization p) {
  std::mt19937_64 rng(42);
  std::vector<double> genome;
  for (const control::Gene& gene : control::DefaultGenes(p)) {
    genome.push_back(std::uniform_real_distribution<double>(gene.lo, gene.hi)(rng));
  }
  return genome;
}

// A diagonal gains document with every gene 1, with `edit` applied.
nlohmann::json DiagonalDocument() {
  nlohmann::json genes = nlohmann::json::object();
  for (const control::Gene& gene : control::DefaultGenes(Parameterization::kDiagonal)) {
    genes[gene.name] = 1.0;
  }
  return {{"parameterization", "diagonal"}, {"genes", genes}};
}

std::string ErrorOf(const nlohmann::json& document) {
  const absl::StatusOr<control::MracGains> gains = GainsFromJson(document);
  EXPECT_FALSE(gains.ok());
  EXPECT_EQ(gains.status().code(), absl::StatusCode::kInvalidArgument);
  return std::string(gains.status().message());
}

std::string FileErrorOf(const std::string& path) {
  const absl::StatusOr<control::MracGains> gains = ReadGainsFile(path);
  EXPECT_FALSE(gains.ok());
  EXPECT_EQ(gains.status().code(), absl::StatusCode::kInvalidArgument);
  return std::string(gains.status().message());
}

class GainsFileRoundTrip : public testing::TestWithParam<Parameterization> {};

TEST_P(GainsFileRoundTrip, WriteThenReadGivesTheSameGenomeBitForBit) {
  const Parameterization p = GetParam();
  const std::vector<double> genome = RandomGenome(p);
  const absl::StatusOr<control::MracGains> gains = control::GainsFromGenome(p, genome);
  ASSERT_TRUE(gains.ok()) << gains.status();
  const std::string path = TempPath("round_trip_" + control::ParameterizationName(p) + ".json");
  ASSERT_TRUE(WriteGainsFile(path, *gains, {{"comment", "test"}, {"fitness", 0.5}}).ok());

  const absl::StatusOr<control::MracGains> read = ReadGainsFile(path);
  ASSERT_TRUE(read.ok()) << read.status();
  EXPECT_EQ(read->parameterization, p);
  EXPECT_EQ(control::GenomeFromGains(*read), genome);
}

INSTANTIATE_TEST_SUITE_P(Both, GainsFileRoundTrip,
                         testing::Values(Parameterization::kDiagonal, Parameterization::kFull));

TEST(GainsToJson, AnnotationsFirstThenGenesInGenomeOrder) {
  const control::MracGains gains = *control::GainsFromGenome(
      Parameterization::kDiagonal, RandomGenome(Parameterization::kDiagonal));
  const nlohmann::ordered_json document = GainsToJson(gains, {{"model", "puma560-akb"}});
  std::vector<std::string> keys;
  for (const auto& [key, value] : document.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"model", "parameterization", "genes"}));
  EXPECT_EQ(document["genes"].begin().key(), "Kp1");
  EXPECT_EQ(document["genes"].size(), 35u);
  EXPECT_EQ((--document["genes"].end()).key(), "mu");
}

TEST(GainsFromJson, IgnoresAnnotations) {
  nlohmann::json document = DiagonalDocument();
  document["fitness"] = 0.2;
  document["job"] = "j-1";
  document["model"] = "puma560-akb";
  document["comment"] = {{"any", "thing"}};
  const absl::StatusOr<control::MracGains> gains = GainsFromJson(document);
  ASSERT_TRUE(gains.ok()) << gains.status();
  EXPECT_EQ(gains->initial[control::kKv](2, 2), 1.0);
}

TEST(GainsFromJson, AcceptsIntegers) {
  nlohmann::json document = DiagonalDocument();
  document["genes"]["Kp1"] = 400;
  const absl::StatusOr<control::MracGains> gains = GainsFromJson(document);
  ASSERT_TRUE(gains.ok()) << gains.status();
  EXPECT_EQ(gains->initial[control::kKp](0, 0), 400.0);
}

TEST(GainsFromJson, MissingGene) {
  nlohmann::json document = DiagonalDocument();
  document["genes"].erase("Kv3");
  EXPECT_EQ(ErrorOf(document),
            "genes.Kv3: missing; the diagonal parameterization needs all 35 genes");
}

TEST(GainsFromJson, MissingGeneOfTheFullParameterization) {
  nlohmann::json genes = nlohmann::json::object();
  for (const control::Gene& gene : control::DefaultGenes(Parameterization::kFull)) {
    if (gene.name != "Mv2_5") genes[gene.name] = 0.0;
  }
  EXPECT_EQ(ErrorOf({{"parameterization", "full"}, {"genes", genes}}),
            "genes.Mv2_5: missing; the full parameterization needs all 185 genes");
}

TEST(GainsFromJson, UnknownGene) {
  nlohmann::json document = DiagonalDocument();
  document["genes"]["Kx1"] = 1.0;
  EXPECT_EQ(ErrorOf(document), "genes.Kx1: unknown gene for the diagonal parameterization");
}

TEST(GainsFromJson, FullGeneNameInADiagonalFileIsUnknown) {
  nlohmann::json document = DiagonalDocument();
  document["genes"]["Kp1_2"] = 1.0;
  EXPECT_EQ(ErrorOf(document), "genes.Kp1_2: unknown gene for the diagonal parameterization");
}

TEST(GainsFromJson, NonNumberValue) {
  nlohmann::json document = DiagonalDocument();
  document["genes"]["Ma4"] = "12";
  EXPECT_EQ(ErrorOf(document), "genes.Ma4: expected a number, got string");
  document["genes"]["Ma4"] = nullptr;
  EXPECT_EQ(ErrorOf(document), "genes.Ma4: expected a number, got null");
  document["genes"]["Ma4"] = true;
  EXPECT_EQ(ErrorOf(document), "genes.Ma4: expected a number, got boolean");
}

TEST(GainsFromJson, NonFiniteValue) {
  nlohmann::json document = DiagonalDocument();
  document["genes"]["alpha"] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ErrorOf(document), "genes.alpha: not a finite number (null)");
}

TEST(GainsFromJson, Parameterization) {
  nlohmann::json document = DiagonalDocument();
  document["parameterization"] = "triangular";
  EXPECT_EQ(ErrorOf(document), "parameterization: unknown 'triangular'; expected diagonal or full");
  document["parameterization"] = 35;
  EXPECT_EQ(ErrorOf(document), "parameterization: expected a string, got number");
  document.erase("parameterization");
  EXPECT_EQ(ErrorOf(document), "parameterization: missing; expected diagonal or full");
}

TEST(GainsFromJson, Shape) {
  EXPECT_EQ(ErrorOf(nlohmann::json::array()), "expected a JSON object at the top level, got array");
  nlohmann::json document = DiagonalDocument();
  document["genes"] = nlohmann::json::array({1, 2, 3});
  EXPECT_EQ(ErrorOf(document), "genes: expected an object of named genes, got array");
  document.erase("genes");
  EXPECT_EQ(ErrorOf(document), "genes: missing; expected an object of named genes");
}

TEST(ReadGainsFile, UnreadableFile) {
  const std::string path = TempPath("does_not_exist.json");
  EXPECT_EQ(FileErrorOf(path),
            "gains file '" + path + "': cannot read (No such file or directory)");
  EXPECT_EQ(FileErrorOf(testing::TempDir()),
            "gains file '" + testing::TempDir() + "': cannot read (a directory)");
}

TEST(ReadGainsFile, MalformedJsonGivesTheParserPosition) {
  const std::string path = TempPath("malformed.json");
  WriteText(path, "{\"parameterization\": \"diagonal\",\n \"genes\": {\"Kp1\": 1.0,}}\n");
  const std::string message = FileErrorOf(path);
  EXPECT_NE(message.find("gains file '" + path + "': malformed JSON: "), std::string::npos)
      << message;
  EXPECT_NE(message.find("line 2, column"), std::string::npos) << message;
}

TEST(ReadGainsFile, EmptyFileIsMalformed) {
  const std::string path = TempPath("empty.json");
  WriteText(path, "");
  EXPECT_NE(FileErrorOf(path).find("malformed JSON"), std::string::npos);
}

TEST(ReadGainsFile, OverflowingNumberIsMalformed) {
  const std::string path = TempPath("overflow.json");
  nlohmann::json document = DiagonalDocument();
  std::string text = document.dump();
  const std::string kp1 = "\"Kp1\":1.0";
  text.replace(text.find(kp1), kp1.size(), "\"Kp1\":1e999");
  WriteText(path, text);
  const std::string message = FileErrorOf(path);
  EXPECT_NE(message.find("malformed JSON: [json.exception.out_of_range.406] number overflow "
                         "parsing '1e999'"),
            std::string::npos)
      << message;
}

TEST(ReadGainsFile, ContentErrorsNameTheFile) {
  const std::string path = TempPath("missing_gene.json");
  nlohmann::json document = DiagonalDocument();
  document["genes"].erase("Kv3");
  WriteText(path, document.dump());
  EXPECT_EQ(FileErrorOf(path), "gains file '" + path +
                                   "': genes.Kv3: missing; the diagonal parameterization needs "
                                   "all 35 genes");
}

TEST(ReadGainsAdaptation, AbsentIsEquationTwentySix) {
  const std::string path = TempPath("eq26.json");
  WriteText(path, DiagonalDocument().dump());
  const absl::StatusOr<control::AdaptationOptions> a = ReadGainsAdaptation(path);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(control::AdaptationName(*a), "eq. 26");
}

TEST(ReadGainsAdaptation, ReadsTheJobsLawWithItsDefaults) {
  const std::string path = TempPath("robust.json");
  nlohmann::json document = DiagonalDocument();
  document["adaptation"] = {{"sigma", 0.25}, {"project", true}, {"freeze_on_saturation", true}};
  WriteText(path, document.dump());
  const absl::StatusOr<control::AdaptationOptions> a = ReadGainsAdaptation(path);
  ASSERT_TRUE(a.ok()) << a.status();
  EXPECT_EQ(a->sigma, 0.25);
  EXPECT_TRUE(a->project);
  EXPECT_EQ(a->lo[control::kKp], 0);  // the box of `project` without boxes: Kp, Kv >= 0
  EXPECT_EQ(a->lo[control::kKv], 0);
  EXPECT_TRUE(a->freeze_on_saturation);
}

TEST(ReadGainsAdaptation, BadLawsNameTheFileAndTheField) {
  const std::string path = TempPath("bad_adaptation.json");
  nlohmann::json document = DiagonalDocument();
  document["adaptation"] = {{"sigma", -1}};
  WriteText(path, document.dump());
  absl::StatusOr<control::AdaptationOptions> a = ReadGainsAdaptation(path);
  EXPECT_EQ(a.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(a.status().message().find("gains file '" + path + "': adaptation.sigma: "),
            std::string::npos)
      << a.status();
  document["adaptation"] = {{"sigma", "fast"}};
  WriteText(path, document.dump());
  a = ReadGainsAdaptation(path);
  EXPECT_NE(a.status().message().find("': adaptation: "), std::string::npos) << a.status();
  document["adaptation"] = {{"boxes", {{{"gain", "Kq"}}}}};
  WriteText(path, document.dump());
  a = ReadGainsAdaptation(path);
  EXPECT_NE(a.status().message().find("adaptation.boxes[0].gain: unknown gain 'Kq'"),
            std::string::npos)
      << a.status();
}

}  // namespace
}  // namespace pumatune::cli
