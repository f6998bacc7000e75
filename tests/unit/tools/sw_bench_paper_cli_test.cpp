// `sw-bench paper --figure 10` as a user meets it, on a tiny engine for one frame (about a
// second): the figure's JSON has the fields tools/sw-bench/paper_report.h documents, one row
// per codec and pixel format with every column filled, the paper's own number beside the
// codec it used (rle-window), and the columns it computes rather than measures hold exactly
// their formulas (transfer = 8 bits x bytes / link rate; total = encode + transfer + decode:
// the same doubles, so a relative 1e-12 is rounding of the last bit only). The table is
// written beside it; the PNG is drawn with matplotlib where it is installed, and without a
// usable python the run still writes the JSON and the table and says so in one line. Bad
// flags are one line, exit 1 and write nothing. Every run is bounded by timeout(1).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "test_support.h"

namespace sw {
namespace {

using ::testing::HasSubstr;

const std::string kBench = std::string(SW_TOOLS_DIR) + "/sw-bench/sw-bench";
const std::string kTiny = " --volume synthetic:engine:32x32x14 --frames 1";

test::CommandResult paper(const std::string& args) {
  return test::runCommand("timeout 120 " + kBench + " paper " + args);
}

std::string textOf(const std::string& path) {
  const std::vector<uint8_t> bytes = test::readBytes(path);
  return std::string(bytes.begin(), bytes.end());
}

bool matplotlibInstalled() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

void expectDocumentedFields(const nlohmann::json& j) {
  for (const char* key : {"figure", "title", "measures", "date_utc", "wall_s", "cores", "commands",
                          "columns", "rows", "notes", "tools"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_FALSE(j.at("commands").empty());
  std::set<std::string> keys;
  for (const nlohmann::json& c : j.at("columns")) keys.insert(c.at("key").get<std::string>());
  EXPECT_TRUE(keys.count("paper"));
  for (const nlohmann::json& row : j.at("rows"))
    for (const std::string& key : keys) EXPECT_TRUE(row.contains(key)) << key << " in " << row;
}

TEST(SwBenchPaperCli, Figure10WritesItsJsonTableAndChart) {
  if (!std::filesystem::exists(kBench)) GTEST_SKIP() << "sw-bench not built (no VolPack)";
  test::ScratchDir dir;
  const auto r = paper("--figure 10 --out " + dir.file("out") + kTiny);
  ASSERT_EQ(r.status, 0) << r.output;
  const auto j = nlohmann::json::parse(textOf(dir.file("out/fig10.json")));
  expectDocumentedFields(j);
  EXPECT_EQ(j.at("figure"), "10");
  EXPECT_TRUE(j.at("tools").contains("sw-codec-bench"));
  ASSERT_EQ(j.at("rows").size(), 10u);  // 5 codecs x float32, float16
  bool sawPaperCodec = false;
  for (const nlohmann::json& row : j.at("rows")) {
    const double bytes = row.at("megabytes").get<double>() * 1e6;
    EXPECT_GT(bytes, 0.0);
    EXPECT_NEAR(row.at("transfer_100m_ms").get<double>(), 8.0 * bytes / 1e8 * 1e3,
                1e-12 * 8.0 * bytes / 1e5);
    EXPECT_NEAR(row.at("transfer_1g_ms").get<double>(), 8.0 * bytes / 1e9 * 1e3,
                1e-12 * 8.0 * bytes / 1e6);
    const double total = row.at("encode_ms").get<double>() +
                         row.at("transfer_100m_ms").get<double>() +
                         row.at("decode_ms").get<double>();
    EXPECT_NEAR(row.at("total_100m_ms").get<double>(), total, 1e-12 * total);
    if (row.at("codec") == "rle-window" && row.at("format") == "float32") {
      sawPaperCodec = true;
      EXPECT_THAT(row.at("paper").get<std::string>(), HasSubstr("9.9"));
    }
    if (row.at("format") == "float32") {
      EXPECT_EQ(row.at("max_abs_error").get<double>(), 0.0);
    }
  }
  EXPECT_TRUE(sawPaperCodec);
  const std::string md = textOf(dir.file("out/fig10.md"));
  EXPECT_THAT(md, HasSubstr("## Fig. 10: "));
  EXPECT_THAT(md, HasSubstr("| codec | pixels |"));
  EXPECT_THAT(md, HasSubstr("| rle-window | float32 |"));
  EXPECT_THAT(md, HasSubstr("sw-codec-bench"));  // the command that measured it
  EXPECT_THAT(textOf(dir.file("out/paper.md")), HasSubstr("## Fig. 10: "));
  EXPECT_FALSE(std::filesystem::exists(dir.file("out/paper-tools")));  // logs go on success
  if (!matplotlibInstalled()) GTEST_SKIP() << "no python3-matplotlib: the PNG is not checked";
  EXPECT_EQ(textOf(dir.file("out/fig10.png")).substr(1, 3), "PNG");
}

TEST(SwBenchPaperCli, WithoutAPlottingPythonTheJsonAndTableAreStillWritten) {
  if (!std::filesystem::exists(kBench)) GTEST_SKIP() << "sw-bench not built (no VolPack)";
  test::ScratchDir dir;
  const auto r = paper("--figure 10 --python " + dir.file("no-such-python") + " --out " +
                       dir.file("out") + kTiny);
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("fig10.png not drawn (JSON and table written)"));
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/fig10.json")));
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/fig10.md")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("out/fig10.png")));
}

TEST(SwBenchPaperCli, BadFlagsAreOneLineExitOneAndWriteNothing) {
  if (!std::filesystem::exists(kBench)) GTEST_SKIP() << "sw-bench not built (no VolPack)";
  test::ScratchDir dir;
  for (const auto& [args, message] : {std::pair<std::string, std::string>{"", "give --figure N"},
                                      {"--all --figure 10", "give --figure N"},
                                      {"--figure 12", "--figure: no figure '12'"},
                                      {"--figure 10 --frames -1", "--frames"},
                                      {"--figure 9 --ranks 0", "--ranks"},
                                      {"--figure 11 --sizes 8", "--sizes"}}) {
    const auto r = paper(args + " --out " + dir.file("out"));
    EXPECT_EQ(r.status, 1) << args << "\n" << r.output;
    EXPECT_THAT(r.output, HasSubstr(message)) << args;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out"))) << args;
  }
  const auto r = paper("--figure 10");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("--out: required"));
}

}  // namespace
}  // namespace sw
