#include "pipes/frame_sync.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include "core/stopwatch.h"
#include "net/compositor_client.h"
#include "pipes/axis_ledger.h"

namespace sw::pipes {

const char* pipeStatusName(PipeStatus status) {
  switch (status) {
    case PipeStatus::kFresh:
      return "fresh";
    case PipeStatus::kCulled:
      return "culled";
    case PipeStatus::kStale:
      return "stale";
    case PipeStatus::kLost:
      return "lost";
  }
  return "?";
}

struct FrameSync::Worker {
  std::thread thread;
  bool started = false;        // the GL warp is open (or fell back)
  std::optional<PipeJob> job;  // posted, not yet taken
  uint64_t jobFrame = 0;
  int jobReplyMs = 0;     // how long the job may wait for its reply
  bool busy = false;      // taken and running
  bool finished = false;  // finished jobFrame, not yet reported
  PipeResult result = PipeResult::kDone;
  PipeTimings timings;
  std::string error;
  double doneMs = 0.0;
  bool lost = false;
  bool rejoinPosted = false;  // lost: the worker is to try FrameSync::Rejoin once
  bool rejoining = false;     // in the Rejoin call now
  // Double buffer: the worker copies each finished image into `latest` (under the lock);
  // runFrame swaps it into `published`, which only the caller's thread reads.
  Image latest;
  uint64_t latestFrame = 0;
  bool hasLatest = false;
  Image published;
  uint64_t publishedFrame = 0;
  Stopwatch frameClock;  // restarted by runFrame
};

FrameSync::FrameSync(std::vector<DisplayPipe*> pipes, int barrierTimeoutMs, int replyTimeoutMs)
    : mPipes(std::move(pipes)),
      mBarrierTimeoutMs(barrierTimeoutMs),
      mReplyTimeoutMs(replyTimeoutMs),
      mSetupTimeoutMs(net::ConnectionOptions{}.volumeReadyTimeoutMs) {
  for (DisplayPipe* pipe : mPipes) {
    auto worker = std::make_unique<Worker>();
    worker->published = pipe->image();
    mWorkers.push_back(std::move(worker));
  }
  for (size_t p = 0; p < mPipes.size(); ++p)
    mWorkers[p]->thread = std::thread([this, p] { work(p); });
  // Every pipe has opened its warp before the first frame, so no frame times a GL start.
  std::unique_lock<std::mutex> lock(mMutex);
  mChanged.wait(lock, [&] {
    return std::all_of(mWorkers.begin(), mWorkers.end(), [](const auto& w) { return w->started; });
  });
}

FrameSync::~FrameSync() {
  {
    const std::lock_guard<std::mutex> lock(mMutex);
    mStopping = true;
  }
  mChanged.notify_all();
  for (auto& w : mWorkers) w->thread.join();
}

void FrameSync::work(size_t p) {
  DisplayPipe& pipe = *mPipes[p];
  Worker& w = *mWorkers[p];
  pipe.startWarp();
  std::unique_lock<std::mutex> lock(mMutex);
  w.started = true;
  mChanged.notify_all();
  for (;;) {
    mChanged.wait(lock, [&] { return mStopping || w.job.has_value() || w.rejoinPosted; });
    if (mStopping) return;
    if (w.rejoinPosted) {
      w.rejoinPosted = false;
      w.rejoining = true;
      lock.unlock();
      std::string note;
      const bool back = mRejoin(p, note);
      lock.lock();
      w.rejoining = false;
      w.lost = !back;
      w.error = note;
      mChanged.notify_all();
      continue;
    }
    const PipeJob job = *w.job;
    const uint64_t frameId = w.jobFrame;
    const int replyMs = w.jobReplyMs;
    w.job.reset();
    w.busy = true;
    lock.unlock();
    const PipeResult result =
        pipe.render(frameId, job.camera, job.culled, replyMs, job.quality, job.slot);
    lock.lock();
    w.busy = false;
    w.finished = true;
    w.result = result;
    w.timings = pipe.timings();
    w.error = pipe.lastError();
    w.doneMs = w.frameClock.elapsedMs();
    if (result == PipeResult::kLost) w.lost = true;
    if (result == PipeResult::kDone || result == PipeResult::kCulled) {
      w.latest = pipe.image();
      w.latestFrame = frameId;
      w.hasLatest = true;
    }
    mChanged.notify_all();
  }
}

FrameReport FrameSync::runFrame(uint64_t frameId, const std::vector<PipeJob>& jobs) {
  return runWithin(frameId, jobs, mBarrierTimeoutMs, mReplyTimeoutMs, mSetupTimeoutMs);
}

FrameReport FrameSync::warmUp(uint64_t frameId, const std::vector<PipeJob>& jobs,
                              int setupTimeoutMs) {
  return runWithin(frameId, jobs, setupTimeoutMs, setupTimeoutMs, setupTimeoutMs);
}

void FrameSync::postJobs(uint64_t frameId, const std::vector<PipeJob>& jobs, int replyMs,
                         int setupMs, std::vector<bool>& posted, std::vector<std::string>& setup) {
  for (size_t p = 0; p < mPipes.size(); ++p) {
    Worker& w = *mWorkers[p];
    w.finished = false;  // a late finish of an older frame was reported stale already
    if (w.lost && mRejoin && !w.rejoining) w.rejoinPosted = true;
    if (w.lost || w.busy || w.rejoining) continue;
    // The worker is idle (not busy, no job), so its pipe may be asked here.
    const PipeJob& job = jobs[p];
    const std::vector<int> axes =
        mPipes[p]->setupAxes(job.camera, job.culled, job.quality, job.slot);
    if (!axes.empty()) setup[p] = axesText(axes, job.slot);
    w.frameClock.restart();
    w.job = job;
    w.jobFrame = frameId;
    w.jobReplyMs = axes.empty() ? replyMs : std::max(replyMs, setupMs);
    posted[p] = true;
  }
}

PipeReport FrameSync::judge(size_t p, bool posted, const std::string& setup, int barrierMs,
                            int setupMs) {
  Worker& w = *mWorkers[p];
  PipeReport r;
  if (w.hasLatest) {
    std::swap(w.published, w.latest);
    w.publishedFrame = w.latestFrame;
    w.hasLatest = false;
  }
  r.imageFrame = w.publishedFrame;
  r.setup = setup;
  const bool done = posted && w.finished && !w.busy && !w.job;
  if (w.lost) {
    r.status = PipeStatus::kLost;
    r.note = w.error;
  } else if (done && w.result == PipeResult::kCulled) {
    r.status = PipeStatus::kCulled;
  } else if (done && w.result == PipeResult::kDone) {
    r.status = PipeStatus::kFresh;
    r.note = w.error;  // e.g. a GL warp redone on the CPU
    r.timings = w.timings;
    r.doneMs = w.doneMs;
  } else {
    r.status = PipeStatus::kStale;
    const std::string missed =
        setup.empty()
            ? "missed the barrier (" + std::to_string(barrierMs) + " ms)"
            : "missed the setup deadline (" + std::to_string(setupMs) + " ms) classifying " + setup;
    r.note = done ? w.error : (posted ? missed : "still on an earlier frame");
  }
  if (!posted && w.job) w.job.reset();
  return r;
}

FrameReport FrameSync::runWithin(uint64_t frameId, const std::vector<PipeJob>& jobs, int barrierMs,
                                 int replyMs, int setupMs) {
  SW_CHECK_EQ(jobs.size(), mPipes.size());
  FrameReport report;
  report.frameId = frameId;
  const Stopwatch clock;
  std::unique_lock<std::mutex> lock(mMutex);
  std::vector<bool> posted(mPipes.size(), false);
  std::vector<std::string> setup(mPipes.size());
  postJobs(frameId, jobs, replyMs, setupMs, posted, setup);
  mChanged.notify_all();
  const auto start = std::chrono::steady_clock::now();
  const auto doneAll = [&](bool setupOnly) {
    for (size_t p = 0; p < mPipes.size(); ++p) {
      const Worker& w = *mWorkers[p];
      if (posted[p] && (!setupOnly || !setup[p].empty()) && !(w.finished && !w.busy && !w.job))
        return false;
    }
    return true;
  };
  mChanged.wait_until(lock, start + std::chrono::milliseconds(barrierMs),
                      [&] { return doneAll(false); });
  // Setup holds the frame: the others' images wait for the classifying pipe's, so every
  // screen still swaps the same frame, and every pipe is judged at this later release.
  const bool anySetup = std::any_of(setup.begin(), setup.end(), [](auto& s) { return !s.empty(); });
  if (anySetup && !doneAll(false))
    mChanged.wait_until(lock, start + std::chrono::milliseconds(std::max(barrierMs, setupMs)),
                        [&] { return doneAll(true); });
  double first = 0.0, last = 0.0;
  bool any = false;
  for (size_t p = 0; p < mPipes.size(); ++p) {
    PipeReport r = judge(p, posted[p], setup[p], barrierMs, setupMs);
    if (r.status == PipeStatus::kFresh) {
      first = any ? std::min(first, r.doneMs) : r.doneMs;
      last = any ? std::max(last, r.doneMs) : r.doneMs;
      any = true;
    }
    report.fresh += r.status == PipeStatus::kFresh ? 1 : 0;
    report.culled += r.status == PipeStatus::kCulled ? 1 : 0;
    report.stale += r.status == PipeStatus::kStale ? 1 : 0;
    report.lost += r.status == PipeStatus::kLost ? 1 : 0;
    report.setup += r.setup.empty() ? 0 : 1;
    report.pipes.push_back(std::move(r));
  }
  report.skewMs = any ? last - first : 0.0;
  report.frameMs = clock.elapsedMs();
  return report;
}

const Image& FrameSync::image(size_t p) const { return mWorkers[p]->published; }

}  // namespace sw::pipes
