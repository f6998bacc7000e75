#pragma once
// sw-view's compositing on sw-compositor ranks (rank_flags.h), through the compositor client
// library (net/compositor_client.h): the group is dialled (--connect) or started here and
// accepted (--launch local N: mpirun on this machine, its log in a private folder, the
// session token in the job's environment), the volume is uploaded as sw-display uploads it,
// and each frame sends the parameters when they changed (rank_settings.h says what travels)
// and one frame request per eye (both in flight: pipeline depth = eyes). The replies'
// intermediate images are warped here with the CPU warp sw-render uses, so the screen is the
// image sw-render draws (distributed equals serial: the ranks composite each scanline as one
// process does).
//
// Set-up throws sw::Error (one line: what failed, and for a launched group how its log
// ends). A frame that cannot be had (the group refused the view, the connection is lost, no
// reply within kFrameTimeoutMs) throws sw::Error too, as the in-process renderer does for a
// view it refuses: the frame loop shows it (or a scripted run fails with it).

#include <memory>
#include <string>
#include <vector>

#include "common/session_file.h"
#include "core/image.h"
#include "core/thread_pool.h"
#include "net/compositor_client.h"
#include "net/local_launch.h"
#include "net/session_token.h"
#include "sw-view/rank_flags.h"
#include "sw-view/view_renderer.h"
#include "volume/load_options.h"

namespace sw::tools {

class RankCompositing {
 public:
  // A frame's wait for its replies: generous, since a launched group on a busy machine may
  // reclassify a large volume for a new transfer function before it replies.
  static constexpr int kFrameTimeoutMs = 120000;

  // Connects (or launches and accepts) as `choice` says; threads: the warp's.
  RankCompositing(const RankChoice& choice, int threads);
  ~RankCompositing();
  RankCompositing(const RankCompositing&) = delete;
  RankCompositing& operator=(const RankCompositing&) = delete;

  // Streams the volume to every rank (a synthetic one by name); returns when they have it.
  void uploadVolume(const std::string& spec, const volume::LoadOptions& load);
  // As ViewRenderer::render, on the ranks; the cost carries the ranks' reports.
  FrameCost render(const std::vector<CameraSpec>& cameras, const Session& session, double quality,
                   int eyeWidth, int eyeHeight);
  std::vector<const Image*> images() const;
  // "2 sw-compositor ranks started here" or "the group at HOST:PORT", for the overlay.
  const std::string& description() const { return mDescription; }

 private:
  void launch(int ranks);
  void dial(const net::Endpoint& endpoint);
  void sendParametersIfChanged(const net::RenderParameters& parameters);
  void receiveEyes(size_t eyes);
  std::string jobState() const;

  // Destroyed last to first: the connection says bye first, then the job is waited for
  // (and killed if it lingers), then the private folder with the log goes.
  std::unique_ptr<net::PrivateDir> mFolder;
  std::unique_ptr<net::MpiJob> mJob;
  std::unique_ptr<net::CompositorConnection> mConnection;
  std::string mDescription;
  std::vector<uint8_t> mSentParameters;  // encoded, to send only a change
  uint64_t mNextFrameId = 1;
  std::vector<net::ReceivedFrame> mFrames;  // per eye, kept so decoding reuses their images
  std::vector<Image> mScreens;              // per eye
  int mEyes = 0;
  std::unique_ptr<ThreadPool> mPool;
};

}  // namespace sw::tools
