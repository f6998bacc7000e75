// The frame-sync barrier (pipes/frame_sync.h) with real pipes: two DisplayPipes, each with its
// own compositor group of threads (LocalSession) over loopback and the CPU warp (no GL), driven
// by FrameSync's worker threads. Oracle: "synced equals serial": every image FrameSync
// publishes is bit for bit the image a third pipe, rendering the same camera on the test's
// own thread with no FrameSync, produces; a culled pipe publishes the background. The
// timeouts are a minute, far beyond any frame here (even under ThreadSanitizer, which runs
// this test: docs/fuzzing.md), so a stale pipe is a failure, not slowness.
#include "pipes/frame_sync.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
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

TEST(FrameSync, ALostPipeRejoinsThroughItsRejoinAndIsFreshAgain) {
  // The pipe's group goes away (the display side closes it, as a dead group's socket would
  // be); the pipe is lost. The Rejoin hook, on the pipe's worker, gives it a connection to a
  // second group with the same volume: the frame of the rejoin still reports the pipe
  // lost (the hook runs outside the barrier), and from a later frame on it is fresh, its
  // image the serial pipe's bit for bit. A Rejoin that fails keeps the pipe lost, with the
  // hook's note. Frames are bounded: 10 to come back (it takes 3: the failed try, the
  // rejoin, the fresh frame).
  // The second group first, so that it outlives the pipe that ends up with its connection.
  test::LocalSession second(2);
  SessionPipe pipe("pipe"), serial("serial");
  serial.pipe->startWarp();
  std::atomic<int> tries{0};  // the hook runs on the pipe's worker
  // Frames with only a lost pipe take no time, so each waits (at most 10 s) for the hook's
  // try of the frame before it to have finished (frame f >= 3 for try f - 2: frame 1 finds
  // the pipe lost, frame 2 posts the first try).
  std::atomic<int> finished{0};
  const auto waitForTry = [&](int count) {
    for (int i = 0; i < 1000 && finished.load() < count; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    return finished.load() >= count;
  };
  FrameSync sync({pipe.pipe.get()}, kTimeoutMs, kTimeoutMs);
  sync.setRejoin([&](size_t p, std::string& note) {
    EXPECT_EQ(p, 0u);
    if (++tries == 1) {
      note = "no group yet";
      ++finished;
      return false;
    }
    second.connection().uploadVolume("synthetic:sphere:24x24x24", {});
    second.connection().setParameters(net::RenderParameters{});
    pipe.pipe->replaceLink(std::move(second.connection()));
    note = "rejoined";
    ++finished;
    return true;
  });
  const std::vector<PipeJob> jobs = {{cameraAt(0.1), false}};
  ASSERT_EQ(sync.runFrame(0, jobs).pipes[0].status, PipeStatus::kFresh);
  pipe.pipe->link().close();
  const FrameReport lost = sync.runFrame(1, jobs);
  EXPECT_EQ(lost.pipes[0].status, PipeStatus::kLost);
  uint64_t frame = 2;
  bool failedNoteSeen = false;
  for (; frame < 12; ++frame) {
    if (!waitForTry(std::min<int>(static_cast<int>(frame) - 2, 2))) {
      ADD_FAILURE() << "frame " << frame << ": the hook's try did not come within 10 s";
      break;
    }
    const FrameReport report = sync.runFrame(frame, jobs);
    if (report.pipes[0].status == PipeStatus::kFresh) break;
    EXPECT_EQ(report.pipes[0].status, PipeStatus::kLost) << "frame " << frame;
    failedNoteSeen = failedNoteSeen || report.pipes[0].note == "no group yet";
  }
  ASSERT_LT(frame, 12u) << "the pipe did not come back within 10 frames";
  EXPECT_EQ(tries.load(), 2);
  EXPECT_TRUE(failedNoteSeen);
  ASSERT_EQ(serial.pipe->render(frame, jobs[0].camera, false, kTimeoutMs), PipeResult::kDone);
  EXPECT_EQ(test::maxChannelDifference(sync.image(0), serial.pipe->image()), 0.0);
  EXPECT_EQ(sync.runFrame(frame + 1, jobs).pipes[0].status, PipeStatus::kFresh);
}

}  // namespace
}  // namespace sw::pipes
