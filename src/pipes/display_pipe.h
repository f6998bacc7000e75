#pragma once
// One display pipe: one screen seen by one eye, with its own connection to its own
// compositor group. Per frame it requests the view (camera-relative matrix, viewport, and
// the whole viewport as the screen window, so its compositors composite and encode only the
// intermediate rows and columns its screen shows), receives and decodes the intermediate
// image(s), and warps them into its own offscreen EGL surface with the GL warp, reading the
// result back (or warps on the CPU where no EGL display can be opened, and says so).
//
// Threads: a pipe is driven by one thread at a time (the frame-sync layer gives each pipe a
// worker thread); its EGL context is made current in that thread. The per-frame path never
// throws: a lost connection or a GL failure is a state.

#include <memory>
#include <optional>
#include <string>

#include "compositor/screen_warp.h"
#include "compositor/view_spec.h"
#include "core/camera_spec.h"
#include "core/image.h"
#include "net/compositor_client.h"
#include "pipes/axis_ledger.h"

namespace sw::pipes {

class EglContext;
class GlWarp;

// kAuto: GL where EGL opens on a hardware device; a software rasteriser (llvmpipe) is slower
// than the CPU warp on the cores that also composite, so auto warps on the CPU there.
enum class WarpBackend { kAuto, kGl, kCpu };

struct PipeTimings {
  double roundTripMs = 0.0;  // request sent .. reply received
  double groupMs = 0.0;      // the compositors' own time (request arrival .. reply)
  double setupMs = 0.0;      // slowest rank's classification of a new axis (RankReport)
  double compositeMs = 0.0;  // slowest rank
  double encodeMs = 0.0;     // slowest rank, or the root's serial encode
  double decodeMs = 0.0;
  double uploadMs = 0.0, drawMs = 0.0, readbackMs = 0.0;  // GL warp stages
  double warpMs = 0.0;                                    // the whole warp (GL or CPU)
  double totalMs = 0.0;                                   // this pipe's frame, request to image
  int64_t replyBytes = 0;
  // Work the screen window saved: intermediate rows the view plan holds and rows composited.
  int64_t planRows = 0, compositedRows = 0;
  // The quality this frame was asked for (its own or the link's parameters'), and the first
  // part's as the compositors planned it (perspective scales it by the eye's distance to the
  // front slice, view_factorization.h), which shows that the asked-for quality arrived.
  double quality = 0.0, planQuality = 0.0;
};

enum class PipeResult { kDone, kCulled, kFailed, kLost };

class DisplayPipe {
 public:
  DisplayPipe(std::string name, int width, int height, net::CompositorConnection link,
              WarpBackend backend, const glm::dvec3& background);
  ~DisplayPipe();
  DisplayPipe(const DisplayPipe&) = delete;
  DisplayPipe& operator=(const DisplayPipe&) = delete;

  // Opens the GL warp in the calling thread (the pipe's worker) when asked for; never
  // throws. Called once before the first frame.
  void startWarp();
  // One frame: request, receive (waiting up to timeoutMs), decode, warp into image().
  // `culled`: the screen does not see the volume for this eye: no request, the image is
  // the background. `quality`: this frame's, in place of the link's parameters' (adaptive
  // quality); the caller keeps it in (0, 16].
  // `slot`: the group's volume to show (net::FrameRequest::slot; a timepoint of a 4-D series).
  PipeResult render(uint64_t frameId, const CameraSpec& camera, bool culled, int timeoutMs,
                    std::optional<double> quality = std::nullopt, int slot = 0);

  // The principal axes this request would make the group classify (axis_ledger.h), planned
  // as the group will plan it; empty for a culled job, a slot whose upload this link has not
  // seen, or a view the group would refuse. On the pipe's thread, or while it is idle.
  std::vector<int> setupAxes(const CameraSpec& camera, bool culled,
                             std::optional<double> quality = std::nullopt, int slot = 0);

  const std::string& name() const { return mName; }
  int width() const { return mWidth; }
  int height() const { return mHeight; }
  const Image& image() const { return mImage; }
  const PipeTimings& timings() const { return mTimings; }
  uint64_t imageFrame() const { return mImageFrame; }  // the frame image() shows
  // What the warp runs on ("GL: EGL surfaceless, llvmpipe ..." or "CPU: <why>").
  const std::string& warpDescription() const { return mWarpDescription; }
  bool glWarp() const { return mGl != nullptr; }
  // Why the last render failed, or, after a kDone, what it had to work around (a GL warp
  // that failed and was redone on the CPU); empty otherwise.
  const std::string& lastError() const { return mError; }
  net::CompositorConnection& link() { return mLink; }
  // A new connection for a pipe whose group was lost and has been started again (ready:
  // volume uploaded, parameters set); the old one is closed. On the pipe's own thread only.
  // Its ledger is cleared: the new group has classified nothing.
  void replaceLink(net::CompositorConnection link) {
    mLink = std::move(link);
    mAxes.clear();
  }

 private:
  // The timings of the reply in mFrame (asked for at `quality`, else the link's).
  void recordReply(std::optional<double> quality);

  std::string mName;
  int mWidth, mHeight;
  net::CompositorConnection mLink;
  AxisLedger mAxes;  // what mLink's group has classified
  WarpBackend mBackend;
  glm::dvec3 mBackground;
  std::unique_ptr<EglContext> mContext;
  std::unique_ptr<GlWarp> mGl;
  std::string mWarpDescription = "CPU (not started)";
  net::ReceivedFrame mFrame;
  Image mImage;
  compositor::WarpFootprint mFootprint;  // what the last CPU warp left in mImage
  uint64_t mImageFrame = 0;
  PipeTimings mTimings;
  std::string mError;
};

}  // namespace sw::pipes
