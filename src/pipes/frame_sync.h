#pragma once
// The software swap barrier of a multi-pipe display. For each frame one head sample is
// latched by the caller and turned into one job per pipe (its camera, or "culled"), all with
// the same frame id; every pipe works on its own thread (its socket, its EGL context), and
// the frame is complete when every pipe that got a job has warped it. A pipe that misses the
// barrier's timeout is reported stale and shows its last image while the others go on; it
// gets no new job until it has finished the old one, and then rejoins. A pipe whose
// compositors are gone is lost and shows its last image; with a Rejoin set, its worker tries
// between frames to bring it back (a new connection from a restarted group,
// docs/architecture.md "Rejoining"), and once that succeeds the pipe gets jobs again.
//
// Images are double-buffered: a pipe renders into its own buffer and publishes it when done,
// so the images read after a frame (PNGs, montage) are never half-written.

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/camera_spec.h"
#include "core/image.h"
#include "pipes/display_pipe.h"

namespace sw::pipes {

struct PipeJob {
  CameraSpec camera;
  bool culled = false;
  std::optional<double> quality = std::nullopt;  // this frame's (adaptive quality); else the link's
  int slot = 0;  // the compositors' volume to show (sw-display --timepoint-step: its timepoint)
};

enum class PipeStatus {
  kFresh,   // warped this frame
  kCulled,  // its screen does not see the volume: background, nothing requested
  kStale,   // missed the barrier (still working, or its last frame failed): last image shown
  kLost,    // its compositors are gone
};
const char* pipeStatusName(PipeStatus status);

struct PipeReport {
  PipeStatus status = PipeStatus::kFresh;
  uint64_t imageFrame = 0;  // the frame its published image shows
  PipeTimings timings;      // of the frame it finished now (fresh only)
  double doneMs = 0.0;      // since the frame started (fresh only)
  std::string note;         // why it is stale or lost; for a fresh pipe, what it worked around
  // Non-empty when this frame's request made its group classify ("axis x of slot 0"): the job
  // had the setup deadline (FrameSync::setSetupTimeoutMs), and a fresh pipe's doneMs includes
  // the classification. Setup is not a missed frame.
  std::string setup;
};

struct FrameReport {
  uint64_t frameId = 0;
  double frameMs = 0.0;  // start .. barrier released
  double skewMs = 0.0;   // latest minus earliest completion among fresh pipes
  int fresh = 0, culled = 0, stale = 0, lost = 0;
  int setup = 0;                  // pipes whose job included setup (any status)
  std::vector<PipeReport> pipes;  // in pipe order
};

class FrameSync {
 public:
  // Starts one worker per pipe (each opens its GL warp in its own thread). The pipes must
  // outlive the FrameSync. replyTimeoutMs bounds one pipe's wait for a reply.
  FrameSync(std::vector<DisplayPipe*> pipes, int barrierTimeoutMs, int replyTimeoutMs);
  ~FrameSync();
  FrameSync(const FrameSync&) = delete;
  FrameSync& operator=(const FrameSync&) = delete;

  // How a lost pipe comes back: called on pipe p's worker (the thread that drives the pipe,
  // so it may replace the pipe's link) while the pipe is lost, at most once per frame and
  // never inside a barrier's wait; returns true once the pipe has a working connection again,
  // and says what happened in `note` (the lost pipe's report shows it). It must return within
  // a bounded time: the destructor waits for it. Set before the first frame.
  using Rejoin = std::function<bool(size_t pipe, std::string& note)>;
  void setRejoin(Rejoin rejoin) { mRejoin = std::move(rejoin); }

  // The deadline of a job that makes its group classify a principal axis it has not built
  // (DisplayPipe::setupAxes: the view turned past a diagonal, or a restarted group): for its
  // reply, and for the barrier, which then waits for it. Default: the volume upload's
  // (net::ConnectionOptions::volumeReadyTimeoutMs). Set before the first frame.
  void setSetupTimeoutMs(int ms) { mSetupTimeoutMs = ms; }

  // jobs: one per pipe. Returns when the barrier is released: when every pipe that got a job
  // has finished, or at the barrier's timeout; a frame with setup jobs is held until those
  // have finished too (or their setup deadline has passed), and every pipe is judged then, so
  // the others swap in sync with the one that classified, one late frame instead of one stale
  // pipe (docs/architecture.md, "Setup").
  FrameReport runFrame(uint64_t frameId, const std::vector<PipeJob>& jobs);
  // Setup, before the first frame is due: every pipe renders `jobs` (the first frame's
  // views) as frame `frameId`, with setupTimeoutMs for the barrier and for its reply. What
  // only a pipe's first request costs (its compositors classifying the volume for the new
  // transfer function, the warp's first use) is then not taken for a missed frame. The
  // report is the setup's: a pipe stale in it did not finish within setupTimeoutMs.
  FrameReport warmUp(uint64_t frameId, const std::vector<PipeJob>& jobs, int setupTimeoutMs);
  // The published image of pipe `p` (valid until the next runFrame).
  const Image& image(size_t p) const;
  const DisplayPipe& pipe(size_t p) const { return *mPipes[p]; }
  size_t size() const { return mPipes.size(); }

 private:
  struct Worker;
  void work(size_t p);
  // A job whose DisplayPipe::setupAxes is not empty gets setupMs for its reply, and the
  // barrier waits up to setupMs for it.
  FrameReport runWithin(uint64_t frameId, const std::vector<PipeJob>& jobs, int barrierMs,
                        int replyMs, int setupMs);
  // With the lock held: posts the jobs to the idle workers, and says which pipes got one and,
  // for each, the setup it does ("" for none).
  void postJobs(uint64_t frameId, const std::vector<PipeJob>& jobs, int replyMs, int setupMs,
                std::vector<bool>& posted, std::vector<std::string>& setup);
  // Publishes pipe p's latest image and judges it at the barrier's release.
  PipeReport judge(size_t p, bool posted, const std::string& setup, int barrierMs, int setupMs);

  std::vector<DisplayPipe*> mPipes;
  int mBarrierTimeoutMs, mReplyTimeoutMs;
  int mSetupTimeoutMs;
  Rejoin mRejoin;
  std::vector<std::unique_ptr<Worker>> mWorkers;
  std::mutex mMutex;
  std::condition_variable mChanged;
  bool mStopping = false;
};

}  // namespace sw::pipes
