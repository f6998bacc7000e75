// `sw-bench paper` on its MPI figures, a tiny engine, ranks 1 and 2, two frames (a few
// seconds): Figs. 6 and 9, Table 1 and pipelining share and read sw-compositor-bench's runs.
// Oracles: the identities the figures' numbers must keep whatever the machine's speed. For
// one rank the slowest rank is the mean rank (imbalance 1 and speed-up 1 exactly, the same
// double divided by itself); the slowest rank is never below the mean (max >= mean); a frame
// rate is 1000 over its frame time (the same doubles: relative 1e-12); Fig. 6 ends with the
// paper's SUN Fire row and Table 1 has the paper's three machines with its numbers. Every
// row has every column and the paper's cell; the charts are drawn where matplotlib is
// installed. Each run is bounded by timeout(1).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "test_support.h"

namespace sw {
namespace {

const std::string kBench = std::string(SW_TOOLS_DIR) + "/sw-bench/sw-bench";

nlohmann::json figureAt(const std::string& path) {
  const std::vector<uint8_t> bytes = test::readBytes(path);
  return nlohmann::json::parse(std::string(bytes.begin(), bytes.end()));
}

bool matplotlibInstalled() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

void expectEveryColumn(const nlohmann::json& figure) {
  for (const nlohmann::json& row : figure.at("rows"))
    for (const nlohmann::json& c : figure.at("columns"))
      EXPECT_TRUE(row.contains(c.at("key").get<std::string>())) << c << " in " << row;
}

TEST(SwBenchPaperMpi, CompositingFiguresKeepTheirIdentities) {
  if (!std::filesystem::exists(kBench)) GTEST_SKIP() << "sw-bench not built (no VolPack)";
  test::ScratchDir dir;
  const auto r =
      test::runCommand("timeout 240 " + kBench +
                       " paper --figure 6,table1,9,pipelining --ranks 1,2 --frames 2 --volume "
                       "synthetic:engine:32x32x14 --out " +
                       dir.file("out"));
  ASSERT_EQ(r.status, 0) << r.output;

  const nlohmann::json fig6 = figureAt(dir.file("out/fig6.json"));
  expectEveryColumn(fig6);
  ASSERT_EQ(fig6.at("rows").size(), 3u);  // ranks 1, 2 and the paper's row
  EXPECT_EQ(fig6.at("rows")[2].at("oversubscribed"), "paper");
  EXPECT_DOUBLE_EQ(fig6.at("rows")[2].at("fps").get<double>(), 3.5);
  for (int i = 0; i < 2; ++i) {
    const nlohmann::json& row = fig6.at("rows")[i];
    EXPECT_EQ(row.at("ranks"), i + 1);
    EXPECT_NEAR(row.at("fps").get<double>() * row.at("frame_ms").get<double>(), 1000.0, 1e-9);
  }

  const nlohmann::json fig9 = figureAt(dir.file("out/fig9.json"));
  expectEveryColumn(fig9);
  ASSERT_EQ(fig9.at("rows").size(), 4u);  // ranks 1, 2 x equal, cost
  for (const nlohmann::json& row : fig9.at("rows")) {
    EXPECT_GE(row.at("total_ms").get<double>(), row.at("mean_ms").get<double>()) << row;
    if (row.at("ranks") == 1) {
      EXPECT_EQ(row.at("imbalance").get<double>(), 1.0) << row;
      EXPECT_EQ(row.at("speedup").get<double>(), 1.0) << row;
    }
  }

  const nlohmann::json table1 = figureAt(dir.file("out/table1.json"));
  expectEveryColumn(table1);
  ASSERT_EQ(table1.at("rows").size(), 3u);
  EXPECT_EQ(table1.at("rows")[2].at("machine"), "PC cluster");
  EXPECT_DOUBLE_EQ(table1.at("rows")[2].at("paper").get<double>(), 8.4);

  const nlohmann::json pipelining = figureAt(dir.file("out/pipelining.json"));
  expectEveryColumn(pipelining);
  ASSERT_EQ(pipelining.at("rows").size(), 4u);  // depth 1, 2, twice
  for (size_t i = 0; i < 4; ++i) {
    const nlohmann::json& row = pipelining.at("rows")[i];
    EXPECT_EQ(row.at("pipeline"), i % 2 == 0 ? 1 : 2);
    // The largest of --ranks not above the cores.
    EXPECT_EQ(row.at("ranks"), std::thread::hardware_concurrency() >= 2 ? 2 : 1);
    EXPECT_NEAR(row.at("fps").get<double>() * row.at("wall_frame_ms").get<double>(), 1000.0, 1e-9);
  }
  for (const char* stem : {"fig6", "table1", "fig9", "pipelining"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.file("out/" + std::string(stem) + ".md"))) << stem;
    if (matplotlibInstalled()) {
      EXPECT_TRUE(std::filesystem::exists(dir.file("out/" + std::string(stem) + ".png"))) << stem;
    }
  }
}

// Fig. 11 at two tiny sizes, one frame: every size has its row, the CPU warp's display-side
// frame and the reference ray caster's time; the GL warp's columns are numbers where EGL
// opens, else null with a note that says why (CI has Mesa, so there they are numbers).
TEST(SwBenchPaperMpi, OutputSizeFigureHasARowPerSize) {
  if (!std::filesystem::exists(kBench)) GTEST_SKIP() << "sw-bench not built (no VolPack)";
  test::ScratchDir dir;
  const auto r = test::runCommand("timeout 240 " + kBench +
                                  " paper --figure 11 --sizes 32,48 --frames 1 --volume "
                                  "synthetic:engine:32x32x14 --out " +
                                  dir.file("out"));
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json fig11 = figureAt(dir.file("out/fig11.json"));
  expectEveryColumn(fig11);
  ASSERT_EQ(fig11.at("rows").size(), 2u);
  EXPECT_EQ(fig11.at("rows")[0].at("size"), "32x32");
  EXPECT_EQ(fig11.at("rows")[1].at("size"), "48x48");
  for (const nlohmann::json& row : fig11.at("rows")) {
    EXPECT_GT(row.at("sw_cpu_frame_ms").get<double>(), 0.0) << row;
    EXPECT_GT(row.at("reference_ms").get<double>(), 0.0) << row;
    if (row.at("sw_gl_frame_ms").is_null()) {
      EXPECT_THAT(fig11.at("notes").dump(), ::testing::HasSubstr("gl warp")) << row;
    } else {
      EXPECT_GT(row.at("sw_gl_frame_ms").get<double>(), 0.0) << row;
    }
  }
}

}  // namespace
}  // namespace sw
