// The frame-sync barrier (pipes/frame_sync.h) with real pipes: two DisplayPipes, each with its
// own compositor group of threads (LocalSession) over loopback and the CPU warp (no GL), driven
// by FrameSync's worker threads. Oracle: "synced equals serial": every image FrameSync
// publishes is bit for bit the image a third pipe, rendering the same camera on the test's
// own thread with no FrameSync, produces; a culled pipe publishes the background. The
// timeouts are a minute, far beyond any frame here (even under ThreadSanitizer, which runs
// this test: docs/fuzzing.md), so a stale pipe is a failure, not slowness.
#include "pipes/frame_sync.h"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "net/local_session.h"
#include "test_support.h"

namespace sw::pipes {
namespace {

constexpr int kWidth = 48, kHeight = 32;
constexpr int kTimeoutMs = 60000;
const glm::dvec3 kBackground{0.125, 0.25, 0.5};

// A pipe of its own group of two rank threads, with a volume and the default parameters.
struct SessionPipe {
  explicit SessionPipe(const char* name) : session(2) {
    net::CompositorConnection& link = session.connection();
    link.uploadVolume("synthetic:sphere:24x24x24", {});
    link.setParameters(net::RenderParameters{});
    pipe = std::make_unique<DisplayPipe>(name, kWidth, kHeight, std::move(link), WarpBackend::kCpu,
                                         kBackground);
  }
  test::LocalSession session;  // outlives the pipe, whose destructor says bye
  std::unique_ptr<DisplayPipe> pipe;
};

CameraSpec cameraAt(double x) {
  CameraSpec camera;
  camera.eye = {x, 0.3, 2.5};
  return camera;
}

TEST(FrameSync, SyncedImagesEqualSerialOnesAndCulledPipesShowTheBackground) {
  SessionPipe left("left"), right("right"), serial("serial");
  serial.pipe->startWarp();
  Image background(kWidth, kHeight);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x) background.at(x, y) = glm::vec4(glm::vec3(kBackground), 0.0f);

  FrameSync sync({left.pipe.get(), right.pipe.get()}, kTimeoutMs, kTimeoutMs);
  for (uint64_t frame = 0; frame < 4; ++frame) {
    const double x = 0.1 * static_cast<double>(frame);
    const std::vector<PipeJob> jobs = {{cameraAt(x - 0.032), false},
                                       {cameraAt(x + 0.032), frame == 2}};
    const FrameReport report = sync.runFrame(frame, jobs);
    ASSERT_EQ(report.pipes.size(), 2u);
    EXPECT_EQ(report.frameId, frame);
    EXPECT_EQ(report.stale + report.lost, 0) << "frame " << frame;
    for (size_t p = 0; p < 2; ++p) {
      const PipeReport& r = report.pipes[p];
      EXPECT_EQ(r.status, jobs[p].culled ? PipeStatus::kCulled : PipeStatus::kFresh)
          << "frame " << frame << " pipe " << p << ": " << r.note;
      EXPECT_EQ(r.imageFrame, frame);
      if (jobs[p].culled) {
        EXPECT_EQ(test::maxChannelDifference(sync.image(p), background), 0.0);
        continue;
      }
      ASSERT_EQ(serial.pipe->render(frame, jobs[p].camera, false, kTimeoutMs), PipeResult::kDone)
          << serial.pipe->lastError();
      EXPECT_EQ(test::maxChannelDifference(sync.image(p), serial.pipe->image()), 0.0)
          << "frame " << frame << " pipe " << p;
    }
  }
}

}  // namespace
}  // namespace sw::pipes
