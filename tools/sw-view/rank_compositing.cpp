#include "sw-view/rank_compositing.h"

#include <algorithm>
#include <utility>

#include "compositor/screen_warp.h"
#include "compositor/view_spec.h"
#include "core/check.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "sw-view/rank_settings.h"

namespace sw::tools {

namespace {

// A launched group's mpirun and sw-compositor start in well under this on an idle machine;
// a loaded 2-core CI runner has taken several seconds.
constexpr int kLaunchTimeoutMs = 60000;
constexpr int kConnectTimeoutMs = 10000;

// A rank's report added into the sum over a frame's eyes.
void addReport(compositor::RankReport& sum, const compositor::RankReport& r) {
  sum.rank = r.rank;
  sum.rows += r.rows;
  sum.setupMs += r.setupMs;
  sum.compositeMs += r.compositeMs;
  sum.encodeMs += r.encodeMs;
  sum.waitMs += r.waitMs;
  sum.gatherMs += r.gatherMs;
  sum.samples += r.samples;
  sum.skippedByRle += r.skippedByRle;
  sum.skippedOpaque += r.skippedOpaque;
}

}  // namespace

RankCompositing::RankCompositing(const RankChoice& choice, int threads)
    : mPool(std::make_unique<ThreadPool>(threads)) {
  SW_CHECK(choice.where != RankChoice::Where::kThreads);
  if (choice.where == RankChoice::Where::kLaunch)
    launch(choice.ranks);
  else
    dial(choice.endpoint);
}

RankCompositing::~RankCompositing() {
  if (mConnection) mConnection->close();
  // The group exits on bye; one that does not within the wait is killed by ~MpiJob.
  if (mJob) mJob->wait(10000);
}

void RankCompositing::launch(int ranks) {
  const std::string where = "--launch local " + std::to_string(ranks);
  mFolder = std::make_unique<net::PrivateDir>();
  const net::SessionToken token = net::SessionToken::generate();
  net::TcpListener listener(0, "127.0.0.1");
  const std::string endpoint = "127.0.0.1:" + std::to_string(listener.port());
  mJob = std::make_unique<net::MpiJob>(std::vector<std::string>{"-np", std::to_string(ranks)},
                                       net::compositorProgram(),
                                       std::vector<std::string>{"--connect", endpoint},
                                       token.text(), mFolder->createFile("compositors.log"));
  net::ConnectionOptions options;
  options.handshakeTimeoutMs = kLaunchTimeoutMs;
  try {
    mConnection = std::make_unique<net::CompositorConnection>(
        net::CompositorConnection::accept(listener, token, options));
  } catch (const Error& e) {
    fail(where, e.what() + jobState());
  }
  mDescription =
      std::to_string(ranks) + " sw-compositor rank" + (ranks == 1 ? "" : "s") + " started here";
}

void RankCompositing::dial(const net::Endpoint& endpoint) {
  const std::string where = "--connect " + endpoint.host + ":" + std::to_string(endpoint.port);
  const net::SessionToken token = [&] {
    try {
      return net::SessionToken::fromEnvironment();
    } catch (const Error& e) {
      fail(where, e.what());
    }
  }();
  net::ConnectionOptions options;
  options.handshakeTimeoutMs = kConnectTimeoutMs;
  try {
    mConnection = std::make_unique<net::CompositorConnection>(
        net::CompositorConnection::connect(endpoint, token, options));
  } catch (const Error& e) {
    fail(where, std::string(e.what()) + "; sw-view dials a group started with `mpirun ... " +
                    "sw-compositor --listen " + endpoint.host + ":" +
                    std::to_string(endpoint.port) + "`");
  }
  mDescription = "the group at " + endpoint.host + ":" + std::to_string(endpoint.port);
}

// How a launched group stands, for an error: whether mpirun still runs and its log's last line.
std::string RankCompositing::jobState() const {
  if (!mJob) return "";
  const std::optional<int> status = mJob->wait(0);
  std::string log = mJob->log();
  while (!log.empty() && log.back() == '\n') log.pop_back();
  const size_t lastLine = log.rfind('\n');
  if (lastLine != std::string::npos) log = log.substr(lastLine + 1);
  return "; mpirun " +
         (status ? "exited with status " + std::to_string(*status) : std::string("is running")) +
         (log.empty() ? ", its log is empty" : ", its log ends: " + log);
}

void RankCompositing::uploadVolume(const std::string& spec, const volume::LoadOptions& load) {
  try {
    mConnection->uploadVolume(spec, load);
  } catch (const Error& e) {
    fail("compositor ranks", e.what() + jobState());
  }
  mSentParameters.clear();  // a new volume: the parameters go again before its first frame
}

void RankCompositing::sendParametersIfChanged(const net::RenderParameters& parameters) {
  std::vector<uint8_t> encoded = net::encodeParameters(parameters);
  if (encoded == mSentParameters) return;
  mConnection->setParameters(parameters);
  mSentParameters = std::move(encoded);
}

void RankCompositing::receiveEyes(size_t eyes) {
  for (size_t e = 0; e < eyes; ++e) {
    const net::FrameStatus status = mConnection->receiveFrame(mFrames[e], kFrameTimeoutMs);
    if (status == net::FrameStatus::kTimeout) {
      mConnection->close();  // the request stays unanswered: nothing later could be trusted
      fail("compositor ranks", "no reply within " + std::to_string(kFrameTimeoutMs / 1000) +
                                   " s; closed the connection" + jobState());
    }
    if (status == net::FrameStatus::kLost)
      fail("compositor ranks", mConnection->lastError() + jobState());
  }
  for (size_t e = 0; e < eyes; ++e)
    if (!mFrames[e].error.empty())
      fail("compositor ranks", "refused the view: " + mFrames[e].error);
}

FrameCost RankCompositing::render(const std::vector<CameraSpec>& cameras, const Session& session,
                                  double quality, int eyeWidth, int eyeHeight) {
  const size_t eyes = std::min<size_t>(cameras.size(), 2);
  std::vector<compositor::ViewSpec> views;
  for (size_t e = 0; e < eyes; ++e)
    views.push_back(compositor::viewSpecOf(cameras[e], eyeWidth, eyeHeight));
  if (!mConnection->connected())
    fail("compositor ranks", "the connection is lost: " + mConnection->lastError());
  sendParametersIfChanged(rankParameters(session.render, quality, static_cast<int>(eyes)));
  mFrames.resize(eyes);
  mScreens.resize(eyes);
  for (size_t e = 0; e < eyes; ++e) {
    net::FrameRequest request;
    request.frameId = mNextFrameId++;
    request.view = views[e];
    if (!mConnection->requestFrame(request))
      fail("compositor ranks", mConnection->lastError() + jobState());
  }
  receiveEyes(eyes);
  FrameCost cost;
  cost.quality = quality;
  for (size_t e = 0; e < eyes; ++e) {
    const net::ReceivedFrame& frame = mFrames[e];
    if (mScreens[e].width() != eyeWidth || mScreens[e].height() != eyeHeight)
      mScreens[e] = Image(eyeWidth, eyeHeight);
    const Stopwatch warpClock;
    compositor::warpPlanToScreen(frame.plan, frame.images, session.render.background, mScreens[e],
                                 mPool.get());
    cost.warpMs += warpClock.elapsedMs();
    cost.planMs += frame.planMs;
    cost.roundTripMs += frame.roundTripMs;
    cost.decodeMs += frame.decodeMs;
    cost.replyBytes += frame.bytes;
    if (cost.ranks.size() < frame.reports.size()) cost.ranks.resize(frame.reports.size());
    for (size_t r = 0; r < frame.reports.size(); ++r) {
      addReport(cost.ranks[r], frame.reports[r]);
      cost.samples += frame.reports[r].samples;
    }
    ++cost.eyes;
  }
  // The group's stages as the slowest rank saw them (the others waited for it).
  for (const compositor::RankReport& r : cost.ranks) {
    cost.setupMs = std::max(cost.setupMs, r.setupMs);
    cost.compositeMs = std::max(cost.compositeMs, r.compositeMs);
  }
  cost.where = mDescription;
  mEyes = cost.eyes;
  return cost;
}

std::vector<const Image*> RankCompositing::images() const {
  std::vector<const Image*> out;
  for (int e = 0; e < mEyes; ++e) out.push_back(&mScreens[static_cast<size_t>(e)]);
  return out;
}

}  // namespace sw::tools
