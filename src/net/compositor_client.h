#pragma once
// The display side of one pipe's connection to its compositor group: what the pipes and the
// tests use. Set-up calls (accept, connect, uploadVolume, setParameters) throw sw::Error; the
// per-frame calls (requestFrame, receiveFrame) never throw: a lost or misbehaving group is a
// status the frame-sync layer handles.
//
// Pipelining: up to RenderParameters::pipelineDepth requests may be outstanding; replies come
// back in request order (a reply out of order is a protocol error), so frames are never
// reordered or lost silently.

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "compositor/intermediate_image.h"
#include "compositor/parallel_compositor.h"
#include "compositor/view_factorization.h"
#include "net/codec.h"
#include "net/framing.h"
#include "net/hello_reader.h"
#include "net/protocol.h"
#include "net/session_token.h"
#include "net/socket.h"
#include "volume/load_options.h"

namespace sw::net {

struct ConnectionOptions {
  // accept: how long the group may take to dial in; connect: the whole handshake. In ms, >= 0:
  // there is no "wait for ever" (a negative value waits no longer than 0).
  int handshakeTimeoutMs = 10000;
  // accept: asked every kGiveUpPollMs while no group has dialled in; a non-empty answer ends
  // the wait at once with that reason (sw-display: the group's mpirun has exited, so waiting
  // out the timeout would only delay the error).
  std::function<std::string()> giveUp;
  static constexpr int kGiveUpPollMs = 250;
  // accept: each connection's own deadline for its hello (handshake_gate.h).
  int helloTimeoutMs = kHelloTimeoutMs;
  int sendTimeoutMs = 30000;
  int volumeReadyTimeoutMs = 600000;  // loading and classifying a large volume takes a while
  size_t chunkBytes = size_t{4} << 20;
};

struct ReceivedFrame {
  uint64_t frameId = 0;
  std::string error;  // non-empty: the compositors could not render this view (and why)
  compositor::ViewPlan plan;
  std::vector<compositor::IntermediateImage> images;  // decoded, one per plan part
  std::vector<compositor::PixelWindow> regions;       // what was composited, per part
  std::vector<compositor::RankReport> reports;
  Codec codec = Codec::kRaw;
  PixelFormat pixelFormat = PixelFormat::kFloat32;
  double planMs = 0.0, rootEncodeMs = 0.0, groupMs = 0.0;
  double roundTripMs = 0.0;  // request sent .. reply received, on this side
  double decodeMs = 0.0;
  uint64_t bytes = 0;  // the reply's payload

  // Windows written by the last decode, per image: the next decode clears only these.
  std::vector<std::vector<compositor::PixelWindow>> written;
};

enum class FrameStatus {
  kOk,       // a frame (check ReceivedFrame::error for a view the group refused)
  kTimeout,  // no reply yet; the request stays outstanding
  kLost,     // the connection is gone or the group broke the protocol (lastError says why)
};

class CompositorConnection {
 public:
  // Waits up to options.handshakeTimeoutMs for a compositor group's root to dial in
  // (sw-compositor --connect) with this run's token. Other connections to the listener
  // (idle, slow, wrong token) are handled beside it and cannot delay it (handshake_gate.h).
  static CompositorConnection accept(TcpListener& listener, const SessionToken& token,
                                     const ConnectionOptions& options = {});
  // Dials a group that listens (sw-compositor --listen).
  static CompositorConnection connect(const Endpoint& endpoint, const SessionToken& token,
                                      const ConnectionOptions& options = {});

  CompositorConnection(CompositorConnection&&) noexcept = default;
  CompositorConnection& operator=(CompositorConnection&&) noexcept = default;
  ~CompositorConnection();

  const Hello& group() const { return mGroup; }

  // Streams the volume from disk in chunks (never holding it in memory) or, for
  // synthetic:NAME, sends only the name. Returns when every rank has it. `slot`: which of the
  // group's volumes it replaces (VolumeBegin::slot; a 4-D series puts each timepoint in its own).
  VolumeReady uploadVolume(const std::string& spec, const volume::LoadOptions& options,
                           int slot = 0);
  void setParameters(const RenderParameters& parameters);
  const RenderParameters& parameters() const { return mParameters; }
  // What the group said it holds in `slot` (dims and spacing as its ranks loaded them), or
  // null before that slot's upload: the display plans a view as the group will
  // (pipes/axis_ledger.h).
  const VolumeReady* volume(int slot) const;
  // Counts what makes the group classify afresh: each volume upload and each new transfer
  // function (compositor_server.cpp rebuilds classified axes lazily after either).
  uint64_t classificationEpoch() const { return mClassificationEpoch; }

  // False when the connection is lost, or when pipelineDepth requests are already
  // outstanding (a caller error: receive first).
  bool requestFrame(const FrameRequest& request);
  FrameStatus receiveFrame(ReceivedFrame& frame, int timeoutMs);
  size_t outstanding() const { return mOutstanding.size(); }

  // Says bye (the group exits) and closes. Also done by the destructor.
  void close();
  bool connected() const { return mSocket.valid(); }
  const std::string& lastError() const { return mError; }

 private:
  CompositorConnection(TcpSocket socket, Hello group, ConnectionOptions options);
  FrameStatus lose(const std::string& reason);

  TcpSocket mSocket;
  Hello mGroup;
  ConnectionOptions mOptions;
  RenderParameters mParameters;
  std::vector<std::optional<VolumeReady>> mVolumes;  // by slot
  uint64_t mClassificationEpoch = 0;
  struct Pending {
    uint64_t frameId;
    std::chrono::steady_clock::time_point sent;
  };
  std::deque<Pending> mOutstanding;
  std::string mError;
  // Kept across frames so that receiving and decoding allocate nothing after the largest.
  Message mMessage;
  FrameReply mReply;
  CodecScratch mScratch;
};

// The images a reply decodes to, as warpPlanToScreen takes them. Exposed for tests.
void decodeFrameImages(const FrameReply& reply, ReceivedFrame& frame, CodecScratch& scratch);

}  // namespace sw::net
