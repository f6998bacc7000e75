#pragma once
// The messages between a display pipe and its compositor group (framing.h carries them).
// Session, in order:
//   dialer -> acceptor   hello (token, role, group); acceptor -> dialer   welcome or error
//   display -> group     volume begin, volume chunk x n (consecutive offsets), volume end
//   group -> display     volume ready (or error)
//   display -> group     parameters (before the first frame, and whenever one changes)
//   display -> group     frame request x n; group -> display frame reply x n, in request order
//                        (a request may carry its own quality; the reply's plan says which)
//   display -> group     bye (or just closing the socket): the group exits cleanly
// Anything else (a frame before a volume, a chunk out of order, a second hello) is a
// protocol error: the receiver logs it, sends an error message and closes the connection.
//
// Every decode function validates what came over the network and throws sw::Error naming
// the message and the field; every length and count is bounded before anything is sized by
// it. Limits below are generous for any real installation and small enough that a bad peer
// cannot make either side allocate more than a frame's worth of memory.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compositor/frame_memory.h"
#include "compositor/parallel_compositor.h"
#include "compositor/shear_warp_renderer.h"
#include "compositor/view_spec.h"
#include "net/codec.h"
#include "net/wire.h"
#include "volume/volume.h"
#include "volume/world_axes.h"

namespace sw::net {

// Screen and intermediate, each axis; one intermediate image: the renderer's own limits
// (compositor/frame_memory.h), so a group never sends what its display refuses.
constexpr int kMaxImageExtent = compositor::kMaxIntermediateExtent;
constexpr int64_t kMaxPartPixels = compositor::kMaxIntermediatePixels;
constexpr int kMaxParts = 6;         // pyramids of a view
constexpr int kMaxSegments = 65536;  // per part
constexpr int kMaxGroupSize = 65536;
constexpr size_t kMaxTextBytes = 4096;  // names, paths, notes, reasons
constexpr size_t kMaxTransferFunctionBytes = 1 << 20;
constexpr uint32_t kMaxChunkBytes = 16u << 20;
// Volumes a group holds at once, one per slot (the timepoints of a 4-D series that
// sw-display --timepoint-step steps through); each is counted against the memory budget.
constexpr int kMaxVolumeSlots = 256;

enum class Role : uint8_t { kCompositor = 1, kDisplay = 2 };

struct Hello {
  std::string token;
  Role role = Role::kCompositor;
  int32_t groupIndex = 0, groupCount = 1, groupSize = 1;
  std::string host;
};

struct Welcome {
  Role role = Role::kDisplay;
};

struct VolumeBegin {
  bool synthetic = false;  // the group generates `spec` itself; no chunks follow
  std::string spec;
  volume::SampleType type = volume::SampleType::kUint8;
  volume::Dims dims;
  glm::dvec3 spacing{1.0};
  volume::VolumeInfo info;
  uint64_t byteSize = 0;  // of the samples that follow
  // --orientation header (volume/world_axes.h): the receivers reorder the file's samples,
  // which arrive in file order, once they are all in; the identity for voxel orientation.
  volume::AxisOrder order;
  // Which of the group's volumes this upload replaces (0 .. kMaxVolumeSlots - 1); the others
  // stay, and a frame request names the one it shows.
  int32_t slot = 0;
};

struct VolumeReady {
  volume::Dims dims;
  glm::dvec3 spacing{1.0};
  volume::SampleType type = volume::SampleType::kUint8;
  uint64_t bytesPerRank = 0;
  double loadMs = 0.0;
  std::string note;  // the loaded volume's info.note (conversions, non-finite samples)
};

// Every setting the compositors use, sent whole so that a change is one message.
struct RenderParameters {
  std::string transferFunction = "ramp";  // TransferFunction text (inline or file contents)
  compositor::Interpolation interpolation = compositor::Interpolation::kBilinear;
  double quality = 1.0;            // 0 < q <= 16
  double earlyTermination = 0.99;  // (0, 1]
  compositor::OpacityCorrection opacityCorrection = compositor::OpacityCorrection::kPerRay;
  // Pre-integrated classification and samples between slices (docs/shear-warp.md,
  // "Pre-integration and samples between slices"): sliceSamples is 0 (automatic) or
  // 1..compositor::kMaxSliceSamples, as CompositeOptions::sliceSamples.
  compositor::Classification classification = compositor::Classification::kPost;
  int32_t sliceSamples = 0;
  // false: RGBA images always; true: luminance-alpha where the TF has one hue
  // (CompositeOptions::luminance). The reply states the layout the ranks composited.
  bool luminance = true;
  Codec codec = Codec::kRleWindow;
  PixelFormat pixelFormat = PixelFormat::kFloat32;
  compositor::PartitionMode partition = compositor::PartitionMode::kEqual;
  bool encodeOnRanks = true;  // each rank encodes its own section (the paper's future work)
  // Frame requests the display may have outstanding; above 1 the root sends replies from a
  // thread while the group composites the next frame (latency hiding).
  int32_t pipelineDepth = 1;  // 1..8
};

struct FrameRequest {
  uint64_t frameId = 0;
  compositor::ViewSpec view;
  std::optional<compositor::PixelWindow> screenWindow;  // the part of the screen to cover
  // This frame's quality in (0, 16], in place of the parameters' (adaptive quality picks one a
  // frame: docs/speed-vs-accuracy.md); absent: the parameters' quality.
  std::optional<double> quality = std::nullopt;
  // The volume slot to render (VolumeBegin::slot); one the group has not loaded is a protocol
  // error.
  int32_t slot = 0;
};

// One part's encoded image as it travels.
struct EncodedPart {
  int32_t width = 0, height = 0;         // the intermediate image
  compositor::PixelWindow region;        // composited rows x columns
  std::vector<EncodedSegment> segments;  // in row order, inside the region
};

struct FrameReply {
  uint64_t frameId = 0;
  std::string error;  // empty: a frame; else why the compositors could not render it
  compositor::ViewPlan plan;
  Codec codec = Codec::kRaw;
  PixelFormat pixelFormat = PixelFormat::kFloat32;
  // Of every part's image (one transfer function colours them all): the segments' pixels are
  // in this layout (codec.h), and a luminance-alpha image's colour is tint * l. tint is in
  // [0, 1] per channel; it is sent for RGBA too, where it means nothing.
  compositor::PixelLayout layout = compositor::PixelLayout::kRgba;
  glm::vec3 tint{1.0f};
  std::vector<EncodedPart> parts;
  std::vector<compositor::RankReport> reports;  // rank order
  double planMs = 0.0;
  double rootEncodeMs = 0.0;  // serial encoding on the root (when ranks do not encode)
  double groupMs = 0.0;       // from the request's arrival to the reply's first byte
};

std::vector<uint8_t> encodeHello(const Hello& m);
Hello decodeHello(const std::vector<uint8_t>& payload);
std::vector<uint8_t> encodeWelcome(const Welcome& m);
Welcome decodeWelcome(const std::vector<uint8_t>& payload);
std::vector<uint8_t> encodeError(const std::string& reason);
std::string decodeError(const std::vector<uint8_t>& payload);
std::vector<uint8_t> encodeVolumeBegin(const VolumeBegin& m);
VolumeBegin decodeVolumeBegin(const std::vector<uint8_t>& payload);
// Chunk: u64 offset, then the samples (the rest of the payload).
std::vector<uint8_t> encodeVolumeChunkHeader(uint64_t offset);
uint64_t decodeVolumeChunkOffset(const std::vector<uint8_t>& payload);
constexpr size_t kChunkHeaderBytes = 8;
// End: the byte count sent, and how many float64 samples overflowed float32 on the way (the
// receiver's Volume notes it, as loading the file would).
struct VolumeEnd {
  uint64_t byteSize = 0;
  uint64_t overflowed = 0;
};
std::vector<uint8_t> encodeVolumeEnd(const VolumeEnd& m);
VolumeEnd decodeVolumeEnd(const std::vector<uint8_t>& payload);
std::vector<uint8_t> encodeVolumeReady(const VolumeReady& m);
VolumeReady decodeVolumeReady(const std::vector<uint8_t>& payload);
std::vector<uint8_t> encodeParameters(const RenderParameters& m);
// The ranks' compositing options from the parameters (a frame's half-space is the plan's).
compositor::CompositeOptions compositeOptionsOf(const RenderParameters& m);
RenderParameters decodeParameters(const std::vector<uint8_t>& payload);
std::vector<uint8_t> encodeFrameRequest(const FrameRequest& m);
FrameRequest decodeFrameRequest(const std::vector<uint8_t>& payload);

// A frame reply is written in pieces, so that sections encoded on the ranks are copied into
// the payload once, as they arrive.
void writeFrameReplyHead(WireWriter& w, const FrameReply& m);  // id .. layout, part count
void writePartHead(WireWriter& w, const EncodedPart& part, uint32_t segments);
// A segment as it travels: window (4 x i64), u32 length, bytes. With encoding on the ranks,
// each rank's section encoder writes its runs in exactly this form, so that the root copies
// them into the reply as they are.
void writeSegment(WireWriter& w, const EncodedSegment& segment);
void writeFrameReplyTail(WireWriter& w, const FrameReply& m);  // reports and timings
std::vector<uint8_t> encodeFrameReply(const FrameReply& m);    // all of the above
FrameReply decodeFrameReply(const std::vector<uint8_t>& payload);
// Into `reply`, reusing its vectors' capacity (segment bytes above all) across frames. Each
// segment's layout (EncodedSegment::layout, not on the wire) is set to the reply's.
void decodeFrameReply(const std::vector<uint8_t>& payload, FrameReply& reply);

}  // namespace sw::net
