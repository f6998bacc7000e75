// sw-render's memory as a careless or hostile input meets it (issue 13, "Memory"): a small
// file whose volume is cheap but whose frame is not must be refused by the intermediate-image
// limit or by the one memory budget (compositor/frame_memory.h) before the frame allocates,
// with one line naming what and how much, and no output file.
//
// Oracle for "before it allocates": the peak resident memory of sw-render, measured as
// RUSAGE_CHILDREN of a forked child that runs only that command (so no other process's peak
// is mixed in). Each bound below is far under what the refused allocation would have added,
// and stated where it is used.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <filesystem>

#include "test_support.h"
#include "volume/formats.h"

namespace sw {
namespace {

using ::testing::HasSubstr;

const std::string kRender = std::string(SW_TOOLS_DIR) + "/sw-render/sw-render";

struct Measured {
  test::CommandResult result;
  long peakKib = 0;  // the largest descendant's peak resident memory
};

// Runs the command (bounded at 90 s by timeout(1)) in a forked child and returns its output,
// exit status and peak memory.
Measured runMeasured(const std::string& command) {
  const test::ChildResult child = test::runInChild(
      [&] {
        const test::CommandResult r = test::runCommand("timeout 90 " + command);
        struct rusage usage {};
        ::getrusage(RUSAGE_CHILDREN, &usage);
        return std::to_string(r.status) + "|" + std::to_string(usage.ru_maxrss) + "|" + r.output;
      },
      120);
  Measured m;
  const size_t first = child.output.find('|');
  const size_t second = child.output.find('|', first + 1);
  if (!child.exited() || second == std::string::npos) {
    m.result.output = "the measuring child failed: " + child.output;
    return m;
  }
  m.result.status = std::stoi(child.output.substr(0, first));
  m.peakKib = std::stol(child.output.substr(first + 1, second - first - 1));
  m.result.output = child.output.substr(second + 1);
  return m;
}

#if defined(__SANITIZE_THREAD__)
#define SW_SKIP_PEAK_UNDER_TSAN() \
  GTEST_SKIP() << "peak memory under ThreadSanitizer measures its shadow memory"
#else
#define SW_SKIP_PEAK_UNDER_TSAN() (void)0
#endif

// The finding: an 8000x8000x1 plate of one value, 61 MiB of samples, is a gzip NRRD of about
// 62 KB (deflate's largest ratio).
std::string writePlate(const test::ScratchDir& dir) {
  volume::Volume plate(volume::SampleType::kUint8, {8000, 8000, 1}, glm::dvec3(1.0));
  std::fill_n(plate.samples<uint8_t>(), plate.voxelCount(), uint8_t{200});
  plate.finalize();
  const std::string path = dir.file("plate.nrrd");
  volume::NrrdWriteOptions options;
  options.encoding = volume::NrrdEncoding::kGzip;
  volume::writeNrrd(plate, path, options);
  return path;
}

TEST(SwRenderMemory, AThinPlateFromASmallFileIsRefusedBeforeItsIntermediateImage) {
  // Seen along z at quality 1 the plate needs an 8000x8000 intermediate image (64 Mpixel,
  // 488 MiB of luminance-alpha floats), at quality 4 about 32000x32000 (7.6 GiB): both over
  // the 16 Mpixel limit. Before the limit it rendered with 1.2 GB and 16 GB. Bound: 300 MB,
  // the 61 MiB volume with the decoder's buffers and room for the address sanitizer's
  // shadow, under the 61 + 122 (the classified copy) + 488 MiB the first frame would add.
  SW_SKIP_PEAK_UNDER_TSAN();
  test::ScratchDir dir;
  const std::string plate = writePlate(dir);
  EXPECT_LT(std::filesystem::file_size(plate), 100000u);
  for (const char* quality : {"1", "4"}) {
    const Measured m = runMeasured(kRender + " --volume " + plate + " --quality " + quality +
                                   " --threads 1 --out " + dir.file("plate.png"));
    EXPECT_EQ(m.result.status, 1) << m.result.output;
    EXPECT_THAT(m.result.output, HasSubstr("over the limit of 16777216 pixels")) << quality;
    EXPECT_THAT(m.result.output, HasSubstr(std::string("lower the quality (now ") + quality + ")"));
    EXPECT_EQ(std::count(m.result.output.begin(), m.result.output.end(), '\n'), 1)
        << m.result.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("plate.png")));
    EXPECT_LT(m.peakKib, 300 * 1024) << m.result.output;
  }
}

TEST(SwRenderMemory, TheBudgetCountsTheClassifiedCopyAndTheIntermediateImage) {
  // A 2000x2000x8 uint8 volume (30.5 MiB) loads within a budget of 128 MiB, but its frame
  // also holds the classified copy along z (at most 183.2 MiB: 2 bytes a sample, row starts,
  // a run in every second cell), the tables (48.1 MiB at their cap), a 2000x2000
  // luminance-alpha intermediate image (30.5 MiB) and the 512x512 screen (4 MiB): 296.3 MiB
  // in all, 168.3 MiB over. Before the frame counted them it rendered at about 200 MB.
  // Bound: 150 MB, the volume and the process, under the 183 + 30 MiB the frame would add.
  // Half a GiB is enough, and renders.
  SW_SKIP_PEAK_UNDER_TSAN();
  test::ScratchDir dir;
  const std::string command = kRender + " --volume synthetic:fog:2000x2000x8 --threads 1 --out " +
                              dir.file("fog.png") + " --memory-budget ";
  const Measured refused = runMeasured(command + "0.125");
  EXPECT_EQ(refused.result.status, 1) << refused.result.output;
  EXPECT_THAT(refused.result.output,
              HasSubstr("sw-render: frame: needs 296.3 MiB in all, 168.3 MiB more than the "
                        "memory budget of 128.0 MiB (the volume 30.5 MiB, its classified copy "
                        "for views along z (at most) 183.2 MiB, "));
  EXPECT_THAT(refused.result.output,
              HasSubstr("intermediate image 2000x2000 luminance-alpha 30.5 MiB, screen image "
                        "512x512 4.0 MiB); raise it with --memory-budget GIB"));
  EXPECT_FALSE(std::filesystem::exists(dir.file("fog.png")));
  EXPECT_LT(refused.peakKib, 150 * 1024) << refused.result.output;
  const Measured rendered = runMeasured(command + "0.5");
  EXPECT_EQ(rendered.result.status, 0) << rendered.result.output;
  EXPECT_TRUE(std::filesystem::exists(dir.file("fog.png")));
}

}  // namespace
}  // namespace sw
