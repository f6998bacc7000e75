#include "net/compositor_client.h"

#include <unistd.h>

#include <algorithm>

#include "core/error.h"
#include "core/progress.h"
#include "core/stopwatch.h"
#include "net/framing.h"
#include "net/handshake.h"
#include "net/handshake_gate.h"
#include "volume/transfer_function.h"
#include "volume/volume_description.h"
#include "volume/volume_stream.h"

namespace sw::net {

namespace {

std::string hostName() {
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  return name;
}

void zeroWindow(compositor::IntermediateImage& image, const compositor::PixelWindow& w) {
  if (w.empty()) return;
  const size_t channels = static_cast<size_t>(image.channels());
  for (int y = w.y0; y < w.y1; ++y)
    std::fill(image.rowData(y) + static_cast<size_t>(w.x0) * channels,
              image.rowData(y) + static_cast<size_t>(w.x1) * channels, 0.0f);
}

}  // namespace

void decodeFrameImages(const FrameReply& reply, ReceivedFrame& frame, CodecScratch& scratch) {
  const size_t parts = reply.parts.size();
  frame.images.resize(parts);
  frame.written.resize(parts);
  frame.regions.clear();
  for (size_t p = 0; p < parts; ++p) {
    const EncodedPart& part = reply.parts[p];
    compositor::IntermediateImage& image = frame.images[p];
    // An image of the same size and layout is reused: only what the last frame wrote is
    // cleared, so a frame costs the touched window, not the whole intermediate image. A new
    // layout reinterprets the floats, so it clears everything, as a new size does.
    if (image.width() != part.width || image.height() != part.height ||
        image.layout() != reply.layout) {
      image.resize(part.width, part.height, reply.layout);
    } else {
      for (const compositor::PixelWindow& w : frame.written[p]) zeroWindow(image, w);
    }
    image.setTint(reply.tint);
    frame.written[p].clear();
    for (const EncodedSegment& segment : part.segments) {
      frame.written[p].push_back(segment.window);  // before decoding: a throw may leave part of it
      decodeSegment(segment, reply.codec, reply.pixelFormat, image, scratch);
    }
    frame.regions.push_back(part.region);
  }
}

CompositorConnection::CompositorConnection(TcpSocket socket, Hello group, ConnectionOptions options)
    : mSocket(std::move(socket)), mGroup(std::move(group)), mOptions(options) {}

CompositorConnection::~CompositorConnection() { close(); }

CompositorConnection CompositorConnection::accept(TcpListener& listener, const SessionToken& token,
                                                  const ConnectionOptions& options) {
  GateOptions gate;
  gate.helloTimeoutMs = options.helloTimeoutMs;
  HandshakeGate door(listener, token, Role::kCompositor, Role::kDisplay, gate);
  const std::string where = "listen " + listener.address() + ":" + std::to_string(listener.port());
  // The wait in slices when there is a giveUp to ask; the gate keeps a handshake in progress
  // across its calls (handshake_gate.h), so slicing loses no peer.
  const Stopwatch waited;
  std::optional<GreetedPeer> peer;
  for (;;) {
    const int left = std::max(0, options.handshakeTimeoutMs - static_cast<int>(waited.elapsedMs()));
    const int slice = options.giveUp ? std::min(left, ConnectionOptions::kGiveUpPollMs) : left;
    peer = door.next(slice);
    if (peer || slice >= left) break;
    if (const std::string why = options.giveUp(); !why.empty())
      fail(where, "stopped waiting for the compositor group: " + why);
  }
  if (!peer)
    fail(where, "no compositor group connected within " +
                    std::to_string(options.handshakeTimeoutMs) +
                    " ms (is `mpirun ... sw-compositor --connect` running with this run's token?)");
  return CompositorConnection(std::move(peer->socket), std::move(peer->hello), options);
}

CompositorConnection CompositorConnection::connect(const Endpoint& endpoint,
                                                   const SessionToken& token,
                                                   const ConnectionOptions& options) {
  TcpSocket socket = TcpSocket::connect(endpoint.host, endpoint.port, options.handshakeTimeoutMs);
  Hello hello{token.text(), Role::kDisplay, 0, 1, 1, hostName()};
  greet(socket, hello, options.handshakeTimeoutMs);
  Hello group;
  group.role = Role::kCompositor;
  group.host = endpoint.host;
  return CompositorConnection(std::move(socket), std::move(group), options);
}

VolumeReady CompositorConnection::uploadVolume(const std::string& spec,
                                               const volume::LoadOptions& options, int slot) {
  const std::string where = "uploading " + spec;
  if (!mSocket.valid()) fail(where, "not connected");
  const volume::VolumeDescription d = volume::describeVolume(spec, options);
  VolumeBegin begin{d.synthetic, d.spec,       d.type,  d.dims, d.spacing,
                    d.info,      d.byteSize(), d.order, slot};
  std::string error;
  // A group that refuses the volume (over its memory budget) says why and closes while the
  // upload may still be on its way; a send that fails then looks for that answer, so the
  // error names the reason rather than the broken pipe.
  const auto refusal = [&]() -> std::string {
    Message reply;
    const ReceiveResult r = receiveMessage(mSocket, reply, 1000, 1000);
    return r.ok() && reply.type == MessageType::kError ? decodeError(reply.payload) : std::string();
  };
  const auto send = [&](MessageType type, const std::vector<uint8_t>& payload) {
    const IoStatus s = sendMessage(mSocket, type, payload, mOptions.sendTimeoutMs, &error);
    if (s == IoStatus::kOk) return;
    if (const std::string why = refusal(); !why.empty())
      fail(where, "compositors refused it: " + why);
    fail(where, std::string(ioStatusName(s)) + " " + error);
  };
  send(MessageType::kVolumeBegin, encodeVolumeBegin(begin));
  volume::SampleReport report;
  if (!d.synthetic) {
    uint64_t offset = 0;
    std::vector<uint8_t> payload;
    const size_t chunk = std::min<size_t>(mOptions.chunkBytes, kMaxChunkBytes);
    report = volume::streamSamples(d, options, chunk, [&](const void* data, size_t bytes) {
      payload = encodeVolumeChunkHeader(offset);
      const auto* p = static_cast<const uint8_t*>(data);
      payload.insert(payload.end(), p, p + bytes);
      send(MessageType::kVolumeChunk, payload);
      offset += bytes;
    });
  }
  send(MessageType::kVolumeEnd, encodeVolumeEnd({begin.byteSize, report.overflowed}));
  Message reply;
  const ReceiveResult r =
      receiveMessage(mSocket, reply, mOptions.volumeReadyTimeoutMs, mOptions.sendTimeoutMs);
  if (!r.ok()) fail(where, "no answer from the compositors: " + r.reason);
  if (reply.type == MessageType::kError)
    fail(where, "compositors refused it: " + decodeError(reply.payload));
  if (reply.type != MessageType::kVolumeReady)
    fail(where, std::string("expected volume ready, got ") + messageTypeName(reply.type));
  const VolumeReady ready = decodeVolumeReady(reply.payload);
  if (slot >= 0) {
    if (mVolumes.size() <= static_cast<size_t>(slot))
      mVolumes.resize(static_cast<size_t>(slot) + 1);
    mVolumes[static_cast<size_t>(slot)] = ready;
  }
  ++mClassificationEpoch;
  return ready;
}

const VolumeReady* CompositorConnection::volume(int slot) const {
  if (slot < 0 || static_cast<size_t>(slot) >= mVolumes.size()) return nullptr;
  const std::optional<VolumeReady>& v = mVolumes[static_cast<size_t>(slot)];
  return v ? &*v : nullptr;
}

void CompositorConnection::setParameters(const RenderParameters& parameters) {
  // Checked here, so a bad transfer function is the user's error on this side, named here.
  volume::TransferFunction::parse(parameters.transferFunction, "transfer function");
  if (!(parameters.quality > 0.0 && parameters.quality <= 16.0))
    fail("parameters", "quality must be in (0, 16]");
  if (!(parameters.earlyTermination > 0.0 && parameters.earlyTermination <= 1.0))
    fail("parameters", "early termination must be in (0, 1]");
  if (parameters.pipelineDepth < 1 || parameters.pipelineDepth > 8)
    fail("parameters", "pipeline depth must be 1..8");
  std::string error;
  const IoStatus s = sendMessage(mSocket, MessageType::kParameters, encodeParameters(parameters),
                                 mOptions.sendTimeoutMs, &error);
  if (s != IoStatus::kOk) fail("parameters", std::string(ioStatusName(s)) + " " + error);
  if (parameters.transferFunction != mParameters.transferFunction) ++mClassificationEpoch;
  mParameters = parameters;
}

bool CompositorConnection::requestFrame(const FrameRequest& request) {
  if (!mSocket.valid()) return false;
  if (mOutstanding.size() >= static_cast<size_t>(mParameters.pipelineDepth)) {
    mError = "frame " + std::to_string(request.frameId) + " requested with " +
             std::to_string(mOutstanding.size()) + " outstanding (pipeline depth " +
             std::to_string(mParameters.pipelineDepth) + ")";
    return false;
  }
  std::string error;
  const IoStatus s = sendMessage(mSocket, MessageType::kFrameRequest, encodeFrameRequest(request),
                                 mOptions.sendTimeoutMs, &error);
  if (s != IoStatus::kOk) {
    lose(std::string("sending frame request: ") + ioStatusName(s) + " " + error);
    return false;
  }
  mOutstanding.push_back({request.frameId, std::chrono::steady_clock::now()});
  return true;
}

FrameStatus CompositorConnection::lose(const std::string& reason) {
  mError = reason;
  mSocket.close();
  mOutstanding.clear();
  return FrameStatus::kLost;
}

FrameStatus CompositorConnection::receiveFrame(ReceivedFrame& frame, int timeoutMs) {
  if (!mSocket.valid()) return FrameStatus::kLost;
  if (mOutstanding.empty()) {
    mError = "no frame outstanding";
    return FrameStatus::kLost;
  }
  Message& message = mMessage;
  const ReceiveResult r = receiveMessage(mSocket, message, timeoutMs, mOptions.sendTimeoutMs);
  if (r.status == ReceiveStatus::kIdle) return FrameStatus::kTimeout;
  if (r.status == ReceiveStatus::kClosed)
    return lose("compositor group closed the connection (did a compositor die?)");
  if (!r.ok()) return lose(r.reason);
  if (message.type == MessageType::kError) {
    std::string reason = "compositor group error";
    try {
      reason += ": " + decodeError(message.payload);
    } catch (const Error&) {
    }
    return lose(reason);
  }
  if (message.type != MessageType::kFrameReply)
    return lose(std::string("expected a frame reply, got ") + messageTypeName(message.type));
  const Pending pending = mOutstanding.front();
  frame.roundTripMs =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - pending.sent)
          .count();
  try {
    FrameReply& reply = mReply;
    decodeFrameReply(message.payload, reply);
    if (reply.frameId != pending.frameId)
      return lose("frame reply " + std::to_string(reply.frameId) + " where frame " +
                  std::to_string(pending.frameId) + " was due");
    mOutstanding.pop_front();
    frame.frameId = reply.frameId;
    frame.error = reply.error;
    frame.bytes = message.payload.size();
    frame.reports = reply.reports;
    frame.planMs = reply.planMs;
    frame.rootEncodeMs = reply.rootEncodeMs;
    frame.groupMs = reply.groupMs;
    frame.codec = reply.codec;
    frame.pixelFormat = reply.pixelFormat;
    if (!reply.error.empty()) return FrameStatus::kOk;
    const Stopwatch decodeClock;
    decodeFrameImages(reply, frame, mScratch);
    frame.decodeMs = decodeClock.elapsedMs();
    frame.plan = reply.plan;
  } catch (const Error& e) {
    return lose(std::string("malformed frame reply: ") + e.what());
  }
  return FrameStatus::kOk;
}

void CompositorConnection::close() {
  if (!mSocket.valid()) return;
  // Best effort, unchecked on purpose: the socket closes either way, and a group that misses
  // the bye sees the connection close and exits the same.
  sendMessage(mSocket, MessageType::kBye, {}, 1000);
  mSocket.close();
}

}  // namespace sw::net
