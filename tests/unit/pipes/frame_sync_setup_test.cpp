// Setup is not a missed frame (issue 13): a pipe whose view turns past a diagonal makes its
// group classify the new principal axis inside a frame, and pipes::FrameSync must give that
// job the setup deadline (DisplayPipe::setupAxes predicts it) instead of calling the pipe
// stale; a pipe that misses the barrier for any other reason is still stale.
//
// Each pipe has its own compositor group of threads (LocalSession) and the CPU warp. The
// groups' classification is made slow through the server's test seam
// (net::ServerOptions::beforeFrame): once armed, the root sleeps kSlowMs before a frame that
// classifies a new axis (or, for the second test, before every frame). kSlowMs is twice the
// barrier's timeout, and a sleep lasts at least that long however loaded the machine is, so
// with the old behaviour (no setup deadline) the turning pipe is stale in the crossing frame
// for certain; the frames without the sleep (48x32 pixels of a 24^3 volume, a few ms) are
// far inside the barrier, even under ThreadSanitizer. Oracles: the pipe statuses and notes,
// the seam's count of classifications, and "synced equals serial" for the images (bit for
// bit the image a pipe without FrameSync renders for the same camera).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <vector>

#include "net/local_session.h"
#include "pipes/frame_sync.h"
#include "test_support.h"

namespace sw::pipes {
namespace {

constexpr int kWidth = 48, kHeight = 32;
constexpr int kBarrierMs = 1000;
constexpr int kSlowMs = 2 * kBarrierMs;
constexpr int kSetupMs = 60000;  // far beyond kSlowMs: a setup job never misses it here
const glm::dvec3 kBackground{0.125, 0.25, 0.5};

// When the seam sleeps, and what it saw.
struct Slowness {
  std::atomic<bool> armed{false};
  std::atomic<bool> everyFrame{false};  // else only frames that classify a new axis
  std::atomic<int> classifications{0};  // armed frames that classified a new axis
};

struct SessionPipe {
  SessionPipe(const char* name, Slowness* slow)
      : session(2, test::LocalSession::Client::kConnection, stderr, 0,
                [slow](const std::vector<int>& newAxes) {
                  if (!slow || !slow->armed) return;
                  if (!newAxes.empty()) ++slow->classifications;
                  if (slow->everyFrame || !newAxes.empty())
                    std::this_thread::sleep_for(std::chrono::milliseconds(kSlowMs));
                }) {
    net::CompositorConnection& link = session.connection();
    link.uploadVolume("synthetic:sphere:24x24x24", {});
    link.setParameters(net::RenderParameters{});
    pipe = std::make_unique<DisplayPipe>(name, kWidth, kHeight, std::move(link), WarpBackend::kCpu,
                                         kBackground);
  }
  test::LocalSession session;  // outlives the pipe, whose destructor says bye
  std::unique_ptr<DisplayPipe> pipe;
};

// The eye 2.5 from the volume's centre, turned by `degrees` about y from +z towards +x: up to
// 45 degrees the principal axis is z, past it x.
CameraSpec turnedBy(double degrees) {
  const double a = degrees * 3.14159265358979323846 / 180.0;
  CameraSpec camera;
  camera.eye = {2.5 * std::sin(a), 0.3, 2.5 * std::cos(a)};
  return camera;
}

TEST(FrameSyncSetup, ANewPrincipalAxisMidRunIsSetupNotAMissedFrame) {
  Slowness slow;
  SessionPipe turning("turning", &slow), steady("steady", nullptr), serial("serial", nullptr);
  serial.pipe->startWarp();
  FrameSync sync({turning.pipe.get(), steady.pipe.get()}, kBarrierMs, kBarrierMs);
  sync.setSetupTimeoutMs(kSetupMs);
  const auto jobsAt = [](double degrees) {
    return std::vector<PipeJob>{{turnedBy(degrees), false}, {turnedBy(0.0), false}};
  };
  const FrameReport setup = sync.warmUp(0, jobsAt(0.0), kSetupMs);
  ASSERT_EQ(setup.fresh, 2);
  EXPECT_EQ(setup.setup, 2);  // the first request of each group classifies axis z
  EXPECT_EQ(setup.pipes[0].setup, "axis z of slot 0");
  slow.armed = true;
  // Frame 3 crosses the diagonal: the only frame whose request classifies (axis x).
  const double degrees[] = {0.0, 10.0, 20.0, 70.0, 80.0, 60.0};
  for (uint64_t frame = 1; frame < 6; ++frame) {
    const std::vector<PipeJob> jobs = jobsAt(degrees[frame]);
    const FrameReport report = sync.runFrame(frame, jobs);
    EXPECT_EQ(report.stale + report.lost, 0) << "frame " << frame;
    EXPECT_EQ(report.setup, frame == 3 ? 1 : 0) << "frame " << frame;
    EXPECT_EQ(report.pipes[0].setup, frame == 3 ? "axis x of slot 0" : "") << "frame " << frame;
    for (size_t p = 0; p < 2; ++p) {
      const PipeReport& r = report.pipes[p];
      EXPECT_EQ(r.status, PipeStatus::kFresh)
          << "frame " << frame << " pipe " << p << ": " << r.note;
      // Held for the classifying pipe, the steady one still swaps this frame's image.
      EXPECT_EQ(r.imageFrame, frame) << "frame " << frame << " pipe " << p;
      ASSERT_EQ(serial.pipe->render(frame, jobs[p].camera, false, kSetupMs), PipeResult::kDone)
          << serial.pipe->lastError();
      EXPECT_EQ(test::maxChannelDifference(sync.image(p), serial.pipe->image()), 0.0)
          << "frame " << frame << " pipe " << p;
    }
  }
  EXPECT_EQ(slow.classifications.load(), 1);  // the group classified x once, in frame 3
}

TEST(FrameSyncSetup, APipeThatReallyMissesTheBarrierIsStillStale) {
  // Every frame is slow once armed, and none classifies (the view does not move): the pipe
  // misses the barrier, and nothing about setup excuses it.
  Slowness slow;
  slow.everyFrame = true;
  SessionPipe pipe("slow", &slow);
  FrameSync sync({pipe.pipe.get()}, kBarrierMs, kSetupMs);
  sync.setSetupTimeoutMs(kSetupMs);
  const std::vector<PipeJob> jobs = {{turnedBy(0.0), false}};
  ASSERT_EQ(sync.warmUp(0, jobs, kSetupMs).fresh, 1);
  slow.armed = true;
  const FrameReport report = sync.runFrame(1, jobs);
  EXPECT_EQ(report.stale, 1);
  EXPECT_EQ(report.setup, 0);
  EXPECT_EQ(report.pipes[0].status, PipeStatus::kStale);
  EXPECT_EQ(report.pipes[0].note, "missed the barrier (1000 ms)");
  EXPECT_EQ(slow.classifications.load(), 0);
}

TEST(FrameSyncSetup, ASetupJobPastItsOwnDeadlineIsStale) {
  // The setup deadline is a deadline: a classification longer than it is a missed frame.
  Slowness slow;
  SessionPipe pipe("turning", &slow);
  FrameSync sync({pipe.pipe.get()}, kBarrierMs / 3, kSetupMs);
  sync.setSetupTimeoutMs(kBarrierMs);  // half of kSlowMs
  ASSERT_EQ(sync.warmUp(0, {{turnedBy(0.0), false}}, kSetupMs).fresh, 1);
  slow.armed = true;
  const FrameReport report = sync.runFrame(1, {{turnedBy(80.0), false}});
  EXPECT_EQ(report.stale, 1);
  EXPECT_EQ(report.pipes[0].setup, "axis x of slot 0");
  EXPECT_EQ(report.pipes[0].note,
            "missed the setup deadline (1000 ms) classifying axis x of slot 0");
}

}  // namespace
}  // namespace sw::pipes
