#include "pipes/display_pipe.h"

#include <algorithm>

#include "compositor/screen_warp.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "pipes/egl_context.h"
#include "pipes/gl_warp.h"

namespace sw::pipes {

DisplayPipe::DisplayPipe(std::string name, int width, int height, net::CompositorConnection link,
                         WarpBackend backend, const glm::dvec3& background)
    : mName(std::move(name)),
      mWidth(width),
      mHeight(height),
      mLink(std::move(link)),
      mBackend(backend),
      mBackground(background),
      mImage(width, height) {
  for (int y = 0; y < height; ++y)
    std::fill(&mImage.at(0, y), &mImage.at(0, y) + width, glm::vec4(glm::vec3(background), 0.0f));
}

DisplayPipe::~DisplayPipe() {
  mGl.reset();
  mContext.reset();
}

void DisplayPipe::startWarp() {
  if (mBackend == WarpBackend::kCpu) {
    mWarpDescription = "CPU (asked for)";
    return;
  }
  std::string reason;
  EglOptions options;
  options.width = mWidth;
  options.height = mHeight;
  mContext = EglContext::tryCreate(options, &reason);
  // A software rasteriser (Mesa llvmpipe) runs the GL warp on the same cores that
  // composite, and slower than the CPU warp (sw-display measures both: README): `auto` uses
  // GL only where the EGL device is real hardware. `--warp gl` still forces it.
  const auto software = [](const std::string& renderer) {
    for (const char* name : {"llvmpipe", "softpipe", "swrast"})
      if (renderer.find(name) != std::string::npos) return true;
    return false;
  };
  if (mContext && mBackend == WarpBackend::kAuto && software(mContext->glRenderer())) {
    mWarpDescription = "CPU (EGL offers only a software renderer, " + mContext->glRenderer() +
                       ", slower than the CPU warp; --warp gl forces it)";
    mContext.reset();
    return;
  }
  if (mContext) {
    try {
      mGl = std::make_unique<GlWarp>(*mContext);
      mWarpDescription = "GL: " + mContext->description();
      return;
    } catch (const Error& e) {
      reason = e.what();
      mContext.reset();
    }
  }
  mWarpDescription = "CPU: no GL warp (" + reason + ")";
}

std::vector<int> DisplayPipe::setupAxes(const CameraSpec& camera, bool culled,
                                        std::optional<double> quality, int slot) {
  const net::VolumeReady* volume = mLink.volume(slot);
  if (culled || !volume) return {};
  mAxes.follow(mLink.classificationEpoch());
  try {
    const compositor::FramePlan plan =
        compositor::planFrame(compositor::viewSpecOf(camera, mWidth, mHeight), volume->dims,
                              volume->spacing, quality.value_or(mLink.parameters().quality));
    return mAxes.unbuilt(slot, plan.plan);
  } catch (const Error&) {
    return {};  // the group refuses it too: a failed frame, not setup
  }
}

void DisplayPipe::recordReply(std::optional<double> quality) {
  mTimings.roundTripMs = mFrame.roundTripMs;
  mTimings.groupMs = mFrame.groupMs;
  mTimings.decodeMs = mFrame.decodeMs;
  mTimings.replyBytes = static_cast<int64_t>(mFrame.bytes);
  mTimings.encodeMs = mFrame.rootEncodeMs;
  for (const compositor::RankReport& r : mFrame.reports) {
    mTimings.setupMs = std::max(mTimings.setupMs, r.setupMs);
    mTimings.compositeMs = std::max(mTimings.compositeMs, r.compositeMs);
    mTimings.encodeMs = std::max(mTimings.encodeMs, r.encodeMs);
    mTimings.compositedRows += r.rows;
  }
  for (const compositor::Factorization& f : mFrame.plan.parts) mTimings.planRows += f.imageHeight;
  mTimings.quality = quality.value_or(mLink.parameters().quality);
  if (!mFrame.plan.parts.empty()) mTimings.planQuality = mFrame.plan.parts.front().quality;
}

PipeResult DisplayPipe::render(uint64_t frameId, const CameraSpec& camera, bool culled,
                               int timeoutMs, std::optional<double> quality, int slot) {
  const Stopwatch total;
  mTimings = PipeTimings{};
  mError.clear();
  if (culled) {
    for (int y = 0; y < mHeight; ++y)
      std::fill(&mImage.at(0, y), &mImage.at(0, y) + mWidth,
                glm::vec4(glm::vec3(mBackground), 0.0f));
    mFootprint.forget();
    mImageFrame = frameId;
    return PipeResult::kCulled;
  }
  net::FrameRequest request;
  request.frameId = frameId;
  request.quality = quality;
  request.slot = slot;
  try {
    request.view = compositor::viewSpecOf(camera, mWidth, mHeight);
  } catch (const Error& e) {
    mError = e.what();
    return PipeResult::kFailed;
  }
  // The whole viewport: the compositors composite only rows whose warp lands on this screen.
  request.screenWindow = compositor::PixelWindow{0, 0, mWidth, mHeight};
  // A reply still due from a frame that missed the barrier comes first: drain it.
  while (mLink.outstanding() > 0) {
    const net::FrameStatus s = mLink.receiveFrame(mFrame, timeoutMs);
    if (s != net::FrameStatus::kOk) {
      mError = s == net::FrameStatus::kTimeout ? "no reply within the timeout" : mLink.lastError();
      return s == net::FrameStatus::kLost ? PipeResult::kLost : PipeResult::kFailed;
    }
  }
  if (!mLink.requestFrame(request)) {
    mError = mLink.lastError();
    return mLink.connected() ? PipeResult::kFailed : PipeResult::kLost;
  }
  const net::FrameStatus s = mLink.receiveFrame(mFrame, timeoutMs);
  if (s == net::FrameStatus::kLost) {
    mError = mLink.lastError();
    return PipeResult::kLost;
  }
  if (s == net::FrameStatus::kTimeout) {
    mError = "no reply within " + std::to_string(timeoutMs) + " ms";
    return PipeResult::kFailed;
  }
  if (!mFrame.error.empty()) {
    mError = mFrame.error;
    return PipeResult::kFailed;
  }
  mAxes.follow(mLink.classificationEpoch());
  mAxes.built(slot, mFrame.plan);
  recordReply(quality);
  const Stopwatch warpClock;
  bool warped = false;
  if (mGl) {
    warped = mGl->warp(mFrame.plan, mFrame.images, mBackground, mImage, mFrame.regions);
    mFootprint.forget();  // the read-back wrote mImage (or part of it)
    if (warped) {
      mTimings.uploadMs = mGl->timings().uploadMs;
      mTimings.drawMs = mGl->timings().drawMs;
      mTimings.readbackMs = mGl->timings().readbackMs;
    } else {
      mError = "GL warp failed, warped on the CPU: " + mGl->error();
    }
  }
  if (!warped)
    compositor::warpPlanToScreen(mFrame.plan, mFrame.images, mBackground, mImage, nullptr,
                                 mFootprint);
  mTimings.warpMs = warpClock.elapsedMs();
  mImageFrame = frameId;
  mTimings.totalMs = total.elapsedMs();
  return PipeResult::kDone;
}

}  // namespace sw::pipes
