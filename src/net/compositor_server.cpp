#include "net/compositor_server.h"

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <thread>

#include "compositor/frame_memory.h"
#include "compositor/parallel_compositor.h"
#include "compositor/shear_warp_renderer.h"
#include "compositor/view_spec.h"
#include "core/check.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/stopwatch.h"
#include "net/framing.h"
#include "net/protocol.h"
#include "volume/memory_budget.h"
#include "volume/sample_reader.h"
#include "volume/transfer_function.h"
#include "volume/volume_loader.h"

namespace sw::net {

namespace {

namespace swc = sw::compositor;

// What the root broadcasts to its group: one byte of command, then the message's payload.
enum class Command : uint8_t {
  kQuit = 0,
  kVolumeBegin,
  kVolumeChunk,
  kVolumeEnd,
  kParameters,
  kFrame
};

// Replies leave the root from this thread when pipelining, so that the group composites the
// next frame while the last one is on the wire. Replies keep their order (one FIFO queue).
class ReplySender {
 public:
  ReplySender(TcpSocket& socket, int timeoutMs, size_t depth)
      : mSocket(socket), mTimeoutMs(timeoutMs), mDepth(depth), mThread([this] { run(); }) {}
  ~ReplySender() {
    {
      const std::lock_guard<std::mutex> lock(mMutex);
      mStopping = true;
    }
    mChanged.notify_all();
    mThread.join();
  }
  // Waits while `depth` replies are queued. False once a send has failed.
  bool push(std::vector<uint8_t> payload) {
    std::unique_lock<std::mutex> lock(mMutex);
    mChanged.wait(lock, [&] { return mQueue.size() < mDepth || !mError.empty(); });
    if (!mError.empty()) return false;
    mQueue.push_back(std::move(payload));
    mChanged.notify_all();
    return true;
  }
  std::string error() {
    const std::lock_guard<std::mutex> lock(mMutex);
    return mError;
  }
  // A buffer of a reply already sent, for the next reply to write into (empty if none).
  std::vector<uint8_t> spare() {
    const std::lock_guard<std::mutex> lock(mMutex);
    return std::move(mSpare);
  }

 private:
  void run() {
    std::unique_lock<std::mutex> lock(mMutex);
    for (;;) {
      mChanged.wait(lock, [&] { return !mQueue.empty() || mStopping; });
      if (mQueue.empty()) return;  // stopping, and everything queued has been sent
      std::vector<uint8_t> payload = std::move(mQueue.front());
      mQueue.pop_front();
      lock.unlock();
      std::string error;
      const IoStatus s =
          sendMessage(mSocket, MessageType::kFrameReply, payload, mTimeoutMs, &error);
      lock.lock();
      if (s != IoStatus::kOk) {
        mError = std::string("sending a frame reply: ") + ioStatusName(s) + " " + error;
        mQueue.clear();
        mChanged.notify_all();
        return;
      }
      mSpare = std::move(payload);
      mChanged.notify_all();
    }
  }

  TcpSocket& mSocket;
  int mTimeoutMs;
  size_t mDepth;
  std::mutex mMutex;
  std::condition_variable mChanged;
  std::deque<std::vector<uint8_t>> mQueue;
  std::vector<uint8_t> mSpare;
  std::string mError;
  bool mStopping = false;
  std::thread mThread;
};

class GroupSession {
 public:
  GroupSession(swc::GroupCommunicator& group, TcpSocket* socket, const ServerOptions& options)
      : mGroup(group), mSocket(socket), mOptions(options), mTf(volume::TransferFunction::ramp()) {}

  int runRoot();
  int runMember();

 private:
  void log(const std::string& line) const {
    std::fprintf(mOptions.log, "%s: %s\n", mOptions.name.c_str(), line.c_str());
  }
  void broadcast(Command command, const std::vector<uint8_t>& payload) {
    std::vector<uint8_t> bytes(payload.size() + 1);
    bytes[0] = static_cast<uint8_t>(command);
    if (!payload.empty()) std::memcpy(bytes.data() + 1, payload.data(), payload.size());
    mGroup.broadcast(bytes);
  }
  // Root: tells the group to stop, with the status every rank returns.
  int quit(int status) {
    broadcast(Command::kQuit, {static_cast<uint8_t>(status)});
    return status;
  }
  // Root: tells the pipe why, closes, and tells the group to stop.
  int refuse(const std::string& reason) {
    log("closing the connection: " + reason);
    // Best effort: the connection may be what failed. The reason is logged either way.
    std::string error;
    if (sendMessage(*mSocket, MessageType::kError, encodeError(reason), 1000, &error) !=
        IoStatus::kOk)
      log("could not tell the pipe: " + error);
    // The pipe may still be sending (a volume's last messages): drained for a while, so it
    // reads the reason instead of a reset.
    mSocket->closeAfterDraining(2000);
    return quit(1);
  }
  // State changes every rank applies identically. Throws sw::Error for a command that cannot
  // be carried out.
  void apply(Command command, const uint8_t* payload, size_t size);
  void beginUpload(VolumeBegin begin);
  // What the slots other than `except` hold: their volumes and classified copies.
  std::vector<volume::MemoryItem> otherSlotItems(size_t except) const;
  void frame(const FrameRequest& request, const Stopwatch& arrived);
  // Throws sw::Error (on every rank alike: planning is deterministic, and every rank has
  // classified the same axes) for a view whose intermediate image the display could not
  // take, or whose frame would take the rank over its memory budget with the volume, the
  // classified copies and the images (compositor/frame_memory.h), before anything is
  // allocated for it. The session goes on: the reply carries the error.
  void checkFrameMemory(const FrameRequest& request, const swc::ParallelSettings& settings) const;
  // The principal axes the frame classifies (ServerOptions::beforeFrame).
  std::vector<int> newAxes(const FrameRequest& request,
                           const swc::ParallelSettings& settings) const;
  // Root: the reply to a finished upload (a failure to send is kept in mSendError).
  void sendVolumeReady();
  std::vector<uint8_t> replyPayload(const FrameRequest& request, const swc::ParallelFrame& frame,
                                    const Stopwatch& arrived);

  swc::GroupCommunicator& mGroup;
  TcpSocket* mSocket;
  ServerOptions mOptions;
  volume::TransferFunction mTf;
  RenderParameters mParameters;
  std::optional<VolumeBegin> mUpload;
  uint64_t mReceived = 0;
  // One per volume slot (protocol.h VolumeBegin::slot): with sw-display --timepoint-step, a
  // 4-D series' timepoints, each classified once by its own renderer and kept across frames.
  struct Slot {
    std::unique_ptr<volume::Volume> volume;
    std::unique_ptr<swc::ShearWarpRenderer> renderer;
    std::unique_ptr<swc::ParallelCompositor> parallel;
  };
  std::vector<Slot> mSlots;
  size_t mUploadSlot = 0;  // the slot mUpload fills
  size_t mFrameSlot = 0;   // the slot of the frame in progress
  std::unique_ptr<ReplySender> mSender;
  size_t mSenderDepth = 0;
  std::unique_ptr<Progress> mProgress;
  Stopwatch mLoadClock;
  // Per-frame buffers kept across frames (each rank is one thread): see codec.h CodecScratch.
  EncodedSegment mSegment;
  CodecScratch mScratch;
  std::vector<uint8_t> mReplyBuffer;
  // Why the last reply or notice could not be sent: the pipe is gone, so the root stops.
  std::string mSendError;
};

// The received volume, and with --orientation header its reordered copy (world_axes.h).
// With the volumes of the other slots (`others`), which stay.
void checkUploadBudget(const VolumeBegin& begin, uint64_t budgetBytes,
                       std::vector<volume::MemoryItem> others) {
  const std::string where = "volume " + begin.spec;
  const uint64_t bytes = volume::checkMemoryBudget(begin.dims, begin.type, budgetBytes, where);
  if (begin.order.identity() && others.empty()) return;
  others.push_back({"the volume as its file stores it", bytes});
  if (!begin.order.identity())
    others.push_back({"its copy on the header's axes (--orientation header)", bytes});
  volume::checkMemoryTotal(others, budgetBytes, where,
                           begin.order.identity() ? "load fewer timepoints"
                                                  : "use --orientation voxel, which needs no copy");
}

// A file volume's samples are all in: finished, then with --orientation header put on the
// header's axes (the one copy checkUploadBudget counted), before anything classifies it.
void finishReceived(std::unique_ptr<volume::Volume>& received, const VolumeBegin& upload,
                    uint64_t overflowed) {
  volume::finishVolume(*received, volume::SampleReport{overflowed});
  if (!upload.order.identity())
    received = std::make_unique<volume::Volume>(volume::reorderAxes(*received, upload.order));
}

std::vector<volume::MemoryItem> GroupSession::otherSlotItems(size_t except) const {
  std::vector<volume::MemoryItem> items;
  for (size_t s = 0; s < mSlots.size(); ++s) {
    if (s == except || !mSlots[s].volume) continue;
    const std::string what = "the volume of slot " + std::to_string(s);
    items.push_back({what, mSlots[s].volume->byteSize()});
    if (mSlots[s].renderer)
      items.push_back({what + "'s classified copies", mSlots[s].renderer->classifiedMemoryBytes()});
  }
  return items;
}

void GroupSession::beginUpload(VolumeBegin begin) {
  mUploadSlot = static_cast<size_t>(begin.slot);
  if (mSlots.size() <= mUploadSlot) mSlots.resize(mUploadSlot + 1);
  Slot& slot = mSlots[mUploadSlot];
  slot.parallel.reset();
  slot.renderer.reset();
  slot.volume.reset();
  mLoadClock.restart();
  volume::LoadOptions load;
  load.progress = false;
  if (mOptions.memoryBudgetBytes > 0) load.memoryBudgetBytes = mOptions.memoryBudgetBytes;
  if (begin.synthetic) {
    if (begin.spec.rfind("synthetic:", 0) != 0)
      fail("volume begin", "'" + begin.spec + "' is not a synthetic:NAME volume");
    slot.volume = std::make_unique<volume::Volume>(volume::loadVolume(begin.spec, load));
    // A synthetic volume's size is known once it is made (its loader checked it alone); with
    // other slots held, the session is refused here if they do not all fit.
    const std::vector<volume::MemoryItem> others = otherSlotItems(mUploadSlot);
    if (!others.empty()) {
      std::vector<volume::MemoryItem> items = others;
      items.push_back({"the volume", slot.volume->byteSize()});
      volume::checkMemoryTotal(items, load.memoryBudgetBytes, "volume " + begin.spec,
                               "load fewer timepoints");
    }
  } else {
    checkUploadBudget(begin, load.memoryBudgetBytes, otherSlotItems(mUploadSlot));
    // Not zero-filled: the chunks must cover every byte (consecutive offsets, and volume
    // end checks the count) before a renderer is made, so nothing reads an unwritten one;
    // an upload that stops short costs only what it sent.
    slot.volume = std::make_unique<volume::Volume>(begin.type, begin.dims, begin.spacing,
                                                   volume::Volume::ForOverwrite{});
    slot.volume->info = begin.info;
    if (mGroup.rank() == 0)
      mProgress =
          std::make_unique<Progress>("receiving " + volume::baseName(begin.spec), begin.byteSize);
  }
  mReceived = 0;
  mUpload = std::move(begin);
}

void GroupSession::apply(Command command, const uint8_t* payload, size_t size) {
  const std::vector<uint8_t> bytes(payload, payload + size);
  switch (command) {
    case Command::kVolumeBegin:
      beginUpload(decodeVolumeBegin(bytes));
      return;
    case Command::kVolumeChunk: {
      const uint64_t offset = decodeVolumeChunkOffset(bytes);
      const size_t count = size - kChunkHeaderBytes;
      if (!mUpload || mUpload->synthetic) fail("volume chunk", "no file volume upload in progress");
      if (offset != mReceived)
        fail("volume chunk",
             "offset " + std::to_string(offset) + ", expected " + std::to_string(mReceived));
      if (count > mUpload->byteSize - mReceived)
        fail("volume chunk",
             "samples beyond the volume's " + std::to_string(mUpload->byteSize) + " bytes");
      std::memcpy(static_cast<uint8_t*>(mSlots[mUploadSlot].volume->data()) + offset,
                  payload + kChunkHeaderBytes, count);
      mReceived += count;
      if (mProgress) mProgress->update(mReceived);
      return;
    }
    case Command::kVolumeEnd: {
      const VolumeEnd end = decodeVolumeEnd(bytes);
      if (!mUpload) fail("volume end", "no volume upload in progress");
      if (!mUpload->synthetic &&
          (end.byteSize != mUpload->byteSize || mReceived != mUpload->byteSize))
        fail("volume end", "received " + std::to_string(mReceived) + " of " +
                               std::to_string(mUpload->byteSize) + " bytes");
      Slot& slot = mSlots[mUploadSlot];
      if (!mUpload->synthetic) finishReceived(slot.volume, *mUpload, end.overflowed);
      mProgress.reset();
      mUpload.reset();
      slot.renderer = std::make_unique<swc::ShearWarpRenderer>(*slot.volume, mTf);
      slot.parallel = std::make_unique<swc::ParallelCompositor>(mGroup, *slot.renderer);
      return;
    }
    case Command::kParameters: {
      RenderParameters p = decodeParameters(bytes);
      if (p.transferFunction != mParameters.transferFunction) {
        mTf = volume::TransferFunction::parse(p.transferFunction, "parameters: transfer function");
        for (Slot& slot : mSlots) {
          if (slot.renderer) slot.renderer->setTransferFunction(mTf);
          if (slot.parallel) slot.parallel->resetCosts();
        }
      }
      mParameters = std::move(p);
      return;
    }
    case Command::kQuit:
    case Command::kFrame:
      break;
  }
  SW_CHECK(false);
}

std::vector<uint8_t> GroupSession::replyPayload(const FrameRequest& request,
                                                const swc::ParallelFrame& frame,
                                                const Stopwatch& arrived) {
  FrameReply reply;
  reply.frameId = request.frameId;
  reply.plan = frame.plan.plan;
  reply.codec = mParameters.codec;
  reply.pixelFormat = mParameters.pixelFormat;
  reply.reports = frame.reports;
  reply.planMs = frame.planMs;
  const std::vector<swc::Factorization>& parts = frame.plan.plan.parts;
  // Every rank composites with the same transfer function, so the root's images have the
  // layout and tint the ranks' sections were encoded with. The reply states them once for
  // all parts; the parts agree by construction (one renderer, one table), checked here (a
  // tint only matters to luminance-alpha; RGBA sends white).
  const swc::ParallelCompositor& parallel = *mSlots[mFrameSlot].parallel;
  const std::vector<swc::IntermediateImage>& images = parallel.images();
  SW_CHECK(!parts.empty());
  SW_CHECK_GE(images.size(), parts.size());
  const bool luminance = images[0].layout() == swc::PixelLayout::kLuminanceAlpha;
  reply.layout = images[0].layout();
  reply.tint = luminance ? images[0].tint() : glm::vec3(1.0f);
  for (size_t p = 1; p < parts.size(); ++p) {
    SW_CHECK(images[p].layout() == reply.layout);
    SW_CHECK(!luminance || images[p].tint() == reply.tint);
  }
  WireWriter w(mSender ? mSender->spare() : std::move(mReplyBuffer));
  writeFrameReplyHead(w, reply);
  const Stopwatch encodeClock;
  for (size_t p = 0; p < parts.size(); ++p) {
    EncodedPart part{parts[p].imageWidth, parts[p].imageHeight, frame.regions[p], {}};
    if (mParameters.encodeOnRanks) {
      // The ranks' blobs are segments in their wire form already: copied in as they are.
      const auto runs = std::span(frame.encoded).first(frame.encodedRuns);
      uint32_t count = 0;
      for (const swc::EncodedRun& run : runs) count += run.run.part == static_cast<int>(p) ? 1 : 0;
      writePartHead(w, part, count);
      for (const swc::EncodedRun& run : runs)
        if (run.run.part == static_cast<int>(p)) w.raw(run.bytes.data(), run.bytes.size());
    } else {
      writePartHead(w, part, 1);
      encodeRegion(parallel.images()[p], frame.regions[p], mParameters.codec,
                   mParameters.pixelFormat, mSegment, mScratch);
      writeSegment(w, mSegment);
    }
  }
  reply.rootEncodeMs = mParameters.encodeOnRanks ? 0.0 : encodeClock.elapsedMs();
  reply.groupMs = arrived.elapsedMs();
  writeFrameReplyTail(w, reply);
  if (w.data().size() > maxPayload(MessageType::kFrameReply)) {
    FrameReply tooLarge;
    tooLarge.frameId = request.frameId;
    tooLarge.error = "frame reply of " + std::to_string(w.data().size()) +
                     " bytes is over the protocol's limit; use a window codec or a lower quality";
    return encodeFrameReply(tooLarge);
  }
  return w.take();
}

void GroupSession::checkFrameMemory(const FrameRequest& request,
                                    const swc::ParallelSettings& settings) const {
  const Slot& slot = mSlots[mFrameSlot];
  const swc::FramePlan plan =
      swc::planFrame(request.view, slot.volume->dims(), slot.volume->spacing(), settings.quality);
  const std::string where = "frame " + std::to_string(request.frameId);
  swc::checkIntermediateLimits(plan.plan, settings.quality, where);
  const uint64_t budget =
      mOptions.memoryBudgetBytes > 0 ? mOptions.memoryBudgetBytes : volume::defaultMemoryBudget();
  // No screen image here: the pipe warps. The other slots' volumes stay while this one
  // renders. The options say which classified copies the frame builds: pre-integration and
  // slice samples composite from the slab-run copies, beside the cell-run ones an earlier
  // frame built, and pre-integration adds its table.
  std::vector<volume::MemoryItem> items = otherSlotItems(mFrameSlot);
  for (volume::MemoryItem& item : swc::frameMemoryItems(
           *slot.renderer, plan.plan, slot.renderer->intermediateLayout(settings.options), 0, 0,
           settings.options))
    items.push_back(std::move(item));
  volume::checkMemoryTotal(items, budget, where,
                           "lower the quality (sw-compositor --memory-budget is per rank)");
}

std::vector<int> GroupSession::newAxes(const FrameRequest& request,
                                       const swc::ParallelSettings& settings) const {
  const Slot& slot = mSlots[mFrameSlot];
  const swc::FramePlan plan =
      swc::planFrame(request.view, slot.volume->dims(), slot.volume->spacing(), settings.quality);
  std::vector<int> axes;
  for (const swc::Factorization& f : plan.plan.parts)
    if (!slot.renderer->classifiedAxis(f.principalAxis) &&
        std::find(axes.begin(), axes.end(), f.principalAxis) == axes.end())
      axes.push_back(f.principalAxis);
  return axes;
}

void GroupSession::frame(const FrameRequest& request, const Stopwatch& arrived) {
  // The root checked that the slot holds a volume before broadcasting the request.
  mFrameSlot = static_cast<size_t>(request.slot);
  SW_CHECK(mFrameSlot < mSlots.size() && mSlots[mFrameSlot].parallel);
  swc::ParallelSettings settings;
  settings.quality = request.quality.value_or(mParameters.quality);
  settings.options = compositeOptionsOf(mParameters);
  settings.partition = mParameters.partition;
  const Codec codec = mParameters.codec;
  const PixelFormat format = mParameters.pixelFormat;
  const swc::SectionEncoder encoder = [this, codec, format](const swc::IntermediateImage& image,
                                                            int, const swc::PixelWindow& window,
                                                            std::vector<uint8_t>& out) {
    encodeRegion(image, window, codec, format, mSegment, mScratch);
    WireWriter w(std::move(out));
    writeSegment(w, mSegment);
    out = w.take();
  };
  std::vector<uint8_t> payload;
  try {
    checkFrameMemory(request, settings);
    if (mOptions.beforeFrame && mGroup.rank() == 0)
      mOptions.beforeFrame(newAxes(request, settings));
    const swc::ParallelFrame& f =
        mSlots[mFrameSlot].parallel->compositeFrame(request.view, request.screenWindow, settings,
                                                    mParameters.encodeOnRanks ? &encoder : nullptr);
    if (mGroup.rank() != 0) return;
    payload = replyPayload(request, f, arrived);
  } catch (const Error& e) {
    // planFrame is deterministic: every rank refuses the same view, so none is left waiting.
    if (mGroup.rank() != 0) return;
    FrameReply failed;
    failed.frameId = request.frameId;
    failed.error = e.what();
    payload = encodeFrameReply(failed);
  }
  if (mSender) {
    mSender->push(std::move(payload));
  } else {
    std::string error;
    const IoStatus s =
        sendMessage(*mSocket, MessageType::kFrameReply, payload, mOptions.sendTimeoutMs, &error);
    if (s != IoStatus::kOk)
      mSendError = std::string("sending a frame reply: ") + ioStatusName(s) + " " + error;
    mReplyBuffer = std::move(payload);
  }
}

int GroupSession::runRoot() {
  for (;;) {
    if (mSender && !mSender->error().empty()) mSendError = mSender->error();
    if (!mSendError.empty()) {
      log(mSendError);
      mSocket->close();
      return quit(1);
    }
    Message message;
    const ReceiveResult r = receiveMessage(*mSocket, message, 1000, mOptions.messageTimeoutMs);
    if (r.status == ReceiveStatus::kIdle) continue;
    if (r.status == ReceiveStatus::kClosed) {
      log("the pipe closed the connection; exiting");
      mSender.reset();
      return quit(0);
    }
    if (!r.ok()) return refuse(r.reason);
    const Stopwatch arrived;
    Command command;
    switch (message.type) {
      case MessageType::kBye:
        mSender.reset();  // sends what is queued first
        return quit(0);
      case MessageType::kVolumeBegin:
        if (mUpload) return refuse("volume begin during another volume upload");
        command = Command::kVolumeBegin;
        break;
      case MessageType::kVolumeChunk:
        if (message.payload.size() < kChunkHeaderBytes) return refuse("volume chunk: no offset");
        command = Command::kVolumeChunk;
        break;
      case MessageType::kVolumeEnd:
        command = Command::kVolumeEnd;
        break;
      case MessageType::kParameters:
        command = Command::kParameters;
        break;
      case MessageType::kFrameRequest:
        command = Command::kFrame;
        break;
      default:
        return refuse(std::string("unexpected ") + messageTypeName(message.type) + " message");
    }
    if (command == Command::kFrame) {
      FrameRequest request;
      try {
        request = decodeFrameRequest(message.payload);
        const auto slot = static_cast<size_t>(request.slot);
        if (slot >= mSlots.size() || !mSlots[slot].parallel)
          fail("frame request", slot == 0 ? std::string("no volume has been loaded yet")
                                          : "volume slot " + std::to_string(slot) +
                                                " holds no volume (none was uploaded into it)");
      } catch (const Error& e) {
        return refuse(e.what());
      }
      // A new depth gets a new sender; the old one's destructor sends what it still holds
      // first, so replies keep their order.
      const size_t depth = static_cast<size_t>(mParameters.pipelineDepth);
      if (mSender && mSenderDepth != depth) mSender.reset();
      if (depth > 1 && !mSender) {
        mSender = std::make_unique<ReplySender>(*mSocket, mOptions.sendTimeoutMs, depth);
        mSenderDepth = depth;
      }
      broadcast(Command::kFrame, message.payload);
      frame(request, arrived);
      continue;
    }
    // The root applies a command first: if it cannot, the group never sees it.
    try {
      apply(command, message.payload.data(), message.payload.size());
    } catch (const Error& e) {
      return refuse(e.what());
    }
    broadcast(command, message.payload);
    if (command == Command::kVolumeEnd) sendVolumeReady();
  }
}

void GroupSession::sendVolumeReady() {
  const Slot& slot = mSlots[mUploadSlot];
  VolumeReady ready{
      slot.volume->dims(),    slot.volume->spacing(),
      slot.volume->type(),    slot.volume->byteSize() + slot.renderer->classifiedMemoryBytes(),
      mLoadClock.elapsedMs(), slot.volume->info.note};
  std::string error;
  const IoStatus s = sendMessage(*mSocket, MessageType::kVolumeReady, encodeVolumeReady(ready),
                                 mOptions.sendTimeoutMs, &error);
  if (s != IoStatus::kOk)
    mSendError = std::string("sending volume ready: ") + ioStatusName(s) + " " + error;
}

int GroupSession::runMember() {
  for (;;) {
    std::vector<uint8_t> bytes;
    mGroup.broadcast(bytes);
    SW_CHECK(!bytes.empty());
    const auto command = static_cast<Command>(bytes[0]);
    if (command == Command::kQuit) return bytes.size() > 1 ? bytes[1] : 0;
    if (command == Command::kFrame) {
      const std::vector<uint8_t> payload(bytes.begin() + 1, bytes.end());
      frame(decodeFrameRequest(payload), Stopwatch());
      continue;
    }
    try {
      apply(command, bytes.data() + 1, bytes.size() - 1);
    } catch (const Error& e) {
      // The root carried this command out; a rank that cannot (its own memory budget) would
      // leave the group inconsistent, so the job ends.
      mGroup.abort(std::string("rank ") + std::to_string(mGroup.rank()) + ": " + e.what());
    }
  }
}

}  // namespace

int serveGroup(compositor::GroupCommunicator& group, TcpSocket* socket,
               const ServerOptions& options) {
  GroupSession session(group, socket, options);
  if (group.rank() == 0) {
    SW_CHECK(socket != nullptr);
    return session.runRoot();
  }
  return session.runMember();
}

}  // namespace sw::net
