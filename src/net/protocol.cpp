#include "net/protocol.h"

#include "core/error.h"

namespace sw::net {

namespace {

// Integers that are range-checked on arrival travel as i64 (WireReader::ranged); the few
// bytes this costs do not matter next to the pixels.
void writeVec3(WireWriter& w, const glm::dvec3& v) {
  for (int i = 0; i < 3; ++i) w.f64(v[i]);
}
void writeVec4(WireWriter& w, const glm::dvec4& v) {
  for (int i = 0; i < 4; ++i) w.f64(v[i]);
}
template <class Matrix>
void writeMatrix(WireWriter& w, const Matrix& m, int n) {
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < n; ++r) w.f64(m[c][r]);
}
glm::dvec3 readVec3(WireReader& r, const char* field) {
  glm::dvec3 v;
  for (int i = 0; i < 3; ++i) v[i] = r.finite(field);
  return v;
}
glm::dvec4 readVec4(WireReader& r, const char* field) {
  glm::dvec4 v;
  for (int i = 0; i < 4; ++i) v[i] = r.finite(field);
  return v;
}
template <class Matrix>
Matrix readMatrix(WireReader& r, const char* field, int n) {
  Matrix m(1.0);
  for (int c = 0; c < n; ++c)
    for (int row = 0; row < n; ++row) m[c][row] = r.finite(field);
  return m;
}
void writeWindow(WireWriter& w, const compositor::PixelWindow& p) {
  w.i64(p.x0);
  w.i64(p.y0);
  w.i64(p.x1);
  w.i64(p.y1);
}
// A window inside `bounds` with x0 <= x1 and y0 <= y1.
compositor::PixelWindow readWindow(WireReader& r, const char* field,
                                   const compositor::PixelWindow& bounds) {
  compositor::PixelWindow p;
  p.x0 = static_cast<int>(r.ranged(field, bounds.x0, bounds.x1));
  p.y0 = static_cast<int>(r.ranged(field, bounds.y0, bounds.y1));
  p.x1 = static_cast<int>(r.ranged(field, p.x0, bounds.x1));
  p.y1 = static_cast<int>(r.ranged(field, p.y0, bounds.y1));
  return p;
}
int64_t pixelsOf(const compositor::PixelWindow& p) {
  return p.empty() ? 0 : int64_t{p.x1 - p.x0} * (p.y1 - p.y0);
}

void writeFactorization(WireWriter& w, const compositor::Factorization& f) {
  w.boolean(f.perspective);
  writeVec4(w, f.eyeIndex);
  w.i64(f.principalAxis);
  w.boolean(f.reversed);
  w.i64(f.sliceBase);
  w.i64(f.ni);
  w.i64(f.nj);
  w.i64(f.nk);
  w.boolean(f.pyramid);
  for (double v : {f.leadIn, f.shearI, f.shearJ, f.shearW, f.quality, f.offsetU, f.offsetV})
    w.f64(v);
  w.i64(f.imageWidth);
  w.i64(f.imageHeight);
  writeMatrix(w, f.indexFromPermuted, 4);
  writeMatrix(w, f.screenFromIntermediate, 3);
}

compositor::Factorization readFactorization(WireReader& r) {
  compositor::Factorization f;
  constexpr int64_t kMaxVoxels = int64_t{1} << 40;
  f.perspective = r.boolean("perspective");
  f.eyeIndex = readVec4(r, "eye");
  f.principalAxis = static_cast<int>(r.ranged("principal axis", 0, 2));
  f.reversed = r.boolean("reversed");
  f.sliceBase = r.ranged("slice base", -kMaxVoxels, kMaxVoxels);
  f.ni = r.ranged("ni", 0, kMaxVoxels);
  f.nj = r.ranged("nj", 0, kMaxVoxels);
  f.nk = r.ranged("nk", 0, kMaxVoxels);
  f.pyramid = r.boolean("pyramid");
  f.leadIn = r.finite("lead-in");
  f.shearI = r.finite("shear");
  f.shearJ = r.finite("shear");
  f.shearW = r.finite("shear");
  f.quality = r.finite("quality");
  f.offsetU = r.finite("offset");
  f.offsetV = r.finite("offset");
  f.imageWidth = static_cast<int>(r.ranged("image width", 0, kMaxImageExtent));
  f.imageHeight = static_cast<int>(r.ranged("image height", 0, kMaxImageExtent));
  if (int64_t{f.imageWidth} * f.imageHeight > kMaxPartPixels)
    fail("frame reply", "intermediate image " + std::to_string(f.imageWidth) + "x" +
                            std::to_string(f.imageHeight) + " is over the limit of " +
                            std::to_string(kMaxPartPixels) + " pixels");
  f.indexFromPermuted = readMatrix<glm::dmat4>(r, "index from permuted", 4);
  f.screenFromIntermediate = readMatrix<glm::dmat3>(r, "screen from intermediate", 3);
  return f;
}

void writePlan(WireWriter& w, const compositor::ViewPlan& plan) {
  w.boolean(plan.single);
  writeVec4(w, plan.eyeIndex);
  writeMatrix(w, plan.indexFromClip, 4);
  writeVec3(w, plan.spacing);
  for (int p : plan.partOfPyramid) w.i64(p);
  w.i64(static_cast<int64_t>(plan.parts.size()));
  for (const compositor::Factorization& f : plan.parts) writeFactorization(w, f);
}

compositor::ViewPlan readPlan(WireReader& r) {
  compositor::ViewPlan plan;
  plan.single = r.boolean("single");
  plan.eyeIndex = readVec4(r, "plan eye");
  plan.indexFromClip = readMatrix<glm::dmat4>(r, "index from clip", 4);
  plan.spacing = readVec3(r, "spacing");
  for (int& p : plan.partOfPyramid)
    p = static_cast<int>(r.ranged("part of pyramid", -1, kMaxParts - 1));
  const int64_t parts = r.ranged("part count", 1, kMaxParts);
  for (int64_t p = 0; p < parts; ++p) plan.parts.push_back(readFactorization(r));
  for (int p : plan.partOfPyramid)
    if (p >= parts) fail("frame reply", "part of pyramid: " + std::to_string(p) + " names no part");
  return plan;
}

void writeReport(WireWriter& w, const compositor::RankReport& m) {
  w.i64(m.rank);
  w.i64(m.rows);
  for (double v : {m.setupMs, m.compositeMs, m.encodeMs, m.waitMs, m.gatherMs}) w.f64(v);
  w.i64(m.samples);
  w.i64(m.skippedByRle);
  w.i64(m.skippedOpaque);
}

compositor::RankReport readReport(WireReader& r, int groupSize) {
  compositor::RankReport m;
  constexpr int64_t kMaxCount = int64_t{1} << 50;
  m.rank = static_cast<int32_t>(r.ranged("rank", 0, groupSize - 1));
  m.rows = r.ranged("rows", 0, kMaxImageExtent * int64_t{kMaxParts});
  m.setupMs = r.finite("setup ms");
  m.compositeMs = r.finite("composite ms");
  m.encodeMs = r.finite("encode ms");
  m.waitMs = r.finite("wait ms");
  m.gatherMs = r.finite("gather ms");
  m.samples = r.ranged("samples", 0, kMaxCount);
  m.skippedByRle = r.ranged("skipped by RLE", 0, kMaxCount);
  m.skippedOpaque = r.ranged("skipped opaque", 0, kMaxCount);
  return m;
}

}  // namespace

std::vector<uint8_t> encodeHello(const Hello& m) {
  WireWriter w;
  w.string(m.token);
  w.u8(static_cast<uint8_t>(m.role));
  w.i64(m.groupCount);
  w.i64(m.groupIndex);
  w.i64(m.groupSize);
  w.string(m.host.substr(0, 255));
  return w.take();
}

Hello decodeHello(const std::vector<uint8_t>& payload) {
  WireReader r(payload, "hello");
  Hello m;
  m.token = r.string("token", 128);
  const auto role = r.u8("role");
  if (role != 1 && role != 2) fail("hello", "role: " + std::to_string(role) + " is not 1 or 2");
  m.role = static_cast<Role>(role);
  m.groupCount = static_cast<int32_t>(r.ranged("group count", 1, kMaxGroupSize));
  m.groupIndex = static_cast<int32_t>(r.ranged("group index", 0, m.groupCount - 1));
  m.groupSize = static_cast<int32_t>(r.ranged("group size", 1, kMaxGroupSize));
  m.host = r.string("host", 255);
  r.finish();
  return m;
}

std::vector<uint8_t> encodeWelcome(const Welcome& m) {
  WireWriter w;
  w.u8(static_cast<uint8_t>(m.role));
  return w.take();
}

Welcome decodeWelcome(const std::vector<uint8_t>& payload) {
  WireReader r(payload, "welcome");
  const auto role = r.u8("role");
  if (role != 1 && role != 2) fail("welcome", "role: " + std::to_string(role) + " is not 1 or 2");
  r.finish();
  return {static_cast<Role>(role)};
}

std::vector<uint8_t> encodeError(const std::string& reason) {
  WireWriter w;
  w.string(reason.substr(0, kMaxTextBytes));
  return w.take();
}

std::string decodeError(const std::vector<uint8_t>& payload) {
  WireReader r(payload, "error message");
  std::string reason = r.string("reason", kMaxTextBytes);
  r.finish();
  return reason;
}

std::vector<uint8_t> encodeVolumeBegin(const VolumeBegin& m) {
  WireWriter w;
  w.boolean(m.synthetic);
  w.string(m.spec.substr(0, kMaxTextBytes));
  w.u8(static_cast<uint8_t>(m.type));
  w.i64(m.dims.x);
  w.i64(m.dims.y);
  w.i64(m.dims.z);
  writeVec3(w, m.spacing);
  for (const std::string* s : {&m.info.source, &m.info.format, &m.info.orientation, &m.info.note})
    w.string(s->substr(0, kMaxTextBytes));
  w.u64(m.byteSize);
  for (int n = 0; n < 3; ++n) {
    w.u8(static_cast<uint8_t>(m.order.fileAxis[n]));
    w.boolean(m.order.flip[n]);
  }
  w.i64(m.slot);
  return w.take();
}

VolumeBegin decodeVolumeBegin(const std::vector<uint8_t>& payload) {
  WireReader r(payload, "volume begin");
  VolumeBegin m;
  m.synthetic = r.boolean("synthetic");
  m.spec = r.string("spec", kMaxTextBytes);
  const auto type = r.u8("sample type");
  if (type > 2) fail("volume begin", "sample type: " + std::to_string(type) + " is not 0..2");
  m.type = static_cast<volume::SampleType>(type);
  constexpr int64_t kMaxAxis = int64_t{1} << 31;
  m.dims.x = r.ranged("dims", 1, kMaxAxis);
  m.dims.y = r.ranged("dims", 1, kMaxAxis);
  m.dims.z = r.ranged("dims", 1, kMaxAxis);
  m.spacing = readVec3(r, "spacing");
  for (int i = 0; i < 3; ++i)
    if (!(m.spacing[i] > 0.0)) fail("volume begin", "spacing must be positive");
  m.info.source = r.string("source", kMaxTextBytes);
  m.info.format = r.string("format", kMaxTextBytes);
  m.info.orientation = r.string("orientation", kMaxTextBytes);
  m.info.note = r.string("note", kMaxTextBytes);
  m.byteSize = r.u64("byte size");
  bool seen[3] = {false, false, false};
  for (int n = 0; n < 3; ++n) {
    const int axis = r.u8("axis order");
    if (axis > 2) fail("volume begin", "axis order: " + std::to_string(axis) + " is not 0..2");
    if (seen[axis])
      fail("volume begin", "axis order names file axis " + std::to_string(axis) + " twice");
    seen[axis] = true;
    m.order.fileAxis[n] = axis;
    m.order.flip[n] = r.boolean("axis flip");
  }
  m.slot = static_cast<int32_t>(r.ranged("slot", 0, kMaxVolumeSlots - 1));
  r.finish();
  uint64_t bytes = 0;
  const bool overflow =
      __builtin_mul_overflow(static_cast<uint64_t>(m.dims.x), static_cast<uint64_t>(m.dims.y),
                             &bytes) ||
      __builtin_mul_overflow(bytes, static_cast<uint64_t>(m.dims.z), &bytes) ||
      __builtin_mul_overflow(bytes, static_cast<uint64_t>(volume::bytesPerSample(m.type)), &bytes);
  if (!m.synthetic && (overflow || bytes != m.byteSize))
    fail("volume begin", "byte size " + std::to_string(m.byteSize) + " does not match " +
                             volume::dimsText(m.dims) + " " + volume::sampleTypeName(m.type));
  return m;
}

std::vector<uint8_t> encodeVolumeChunkHeader(uint64_t offset) {
  WireWriter w;
  w.u64(offset);
  return w.take();
}

uint64_t decodeVolumeChunkOffset(const std::vector<uint8_t>& payload) {
  WireReader r(payload, "volume chunk");
  return r.u64("offset");
}

std::vector<uint8_t> encodeVolumeEnd(const VolumeEnd& m) {
  WireWriter w;
  w.u64(m.byteSize);
  w.u64(m.overflowed);
  return w.take();
}

VolumeEnd decodeVolumeEnd(const std::vector<uint8_t>& payload) {
  WireReader r(payload, "volume end");
  VolumeEnd m;
  m.byteSize = r.u64("byte size");
  m.overflowed = r.u64("overflowed samples");
  r.finish();
  return m;
}

std::vector<uint8_t> encodeVolumeReady(const VolumeReady& m) {
  WireWriter w;
  w.i64(m.dims.x);
  w.i64(m.dims.y);
  w.i64(m.dims.z);
  writeVec3(w, m.spacing);
  w.u8(static_cast<uint8_t>(m.type));
  w.u64(m.bytesPerRank);
  w.f64(m.loadMs);
  w.string(m.note.substr(0, kMaxTextBytes));
  return w.take();
}

VolumeReady decodeVolumeReady(const std::vector<uint8_t>& payload) {
  WireReader r(payload, "volume ready");
  VolumeReady m;
  constexpr int64_t kMaxAxis = int64_t{1} << 31;
  m.dims.x = r.ranged("dims", 1, kMaxAxis);
  m.dims.y = r.ranged("dims", 1, kMaxAxis);
  m.dims.z = r.ranged("dims", 1, kMaxAxis);
  m.spacing = readVec3(r, "spacing");
  const auto type = r.u8("sample type");
  if (type > 2) fail("volume ready", "sample type: " + std::to_string(type) + " is not 0..2");
  m.type = static_cast<volume::SampleType>(type);
  m.bytesPerRank = r.u64("bytes per rank");
  m.loadMs = r.finite("load ms");
  m.note = r.string("note", kMaxTextBytes);
  r.finish();
  return m;
}

std::vector<uint8_t> encodeParameters(const RenderParameters& m) {
  WireWriter w;
  w.string(m.transferFunction);
  w.u8(m.interpolation == compositor::Interpolation::kBilinear ? 1 : 0);
  w.f64(m.quality);
  w.f64(m.earlyTermination);
  w.u8(static_cast<uint8_t>(m.opacityCorrection));
  w.u8(static_cast<uint8_t>(m.classification));
  w.i64(m.sliceSamples);
  w.boolean(m.luminance);
  w.u8(static_cast<uint8_t>(m.codec));
  w.u8(static_cast<uint8_t>(m.pixelFormat));
  w.u8(m.partition == compositor::PartitionMode::kCost ? 1 : 0);
  w.boolean(m.encodeOnRanks);
  w.i64(m.pipelineDepth);
  return w.take();
}

compositor::CompositeOptions compositeOptionsOf(const RenderParameters& m) {
  compositor::CompositeOptions options;
  options.interpolation = m.interpolation;
  options.earlyTermination = static_cast<float>(m.earlyTermination);
  options.opacityCorrection = m.opacityCorrection;
  options.classification = m.classification;
  options.sliceSamples = m.sliceSamples;
  options.luminance = m.luminance;
  return options;
}

RenderParameters decodeParameters(const std::vector<uint8_t>& payload) {
  WireReader r(payload, "parameters");
  RenderParameters m;
  m.transferFunction = r.string("transfer function", kMaxTransferFunctionBytes);
  m.interpolation = r.boolean("interpolation") ? compositor::Interpolation::kBilinear
                                               : compositor::Interpolation::kNearest;
  m.quality = r.finite("quality");
  if (!(m.quality > 0.0 && m.quality <= 16.0))
    fail("parameters", "quality " + std::to_string(m.quality) + " is not in (0, 16]");
  m.earlyTermination = r.finite("early termination");
  if (!(m.earlyTermination > 0.0 && m.earlyTermination <= 1.0))
    fail("parameters",
         "early termination " + std::to_string(m.earlyTermination) + " is not in (0, 1]");
  // Enumerations as their values in the renderer's order (off, per frame, per ray; post,
  // pre-integrated): a value past the last is a peer this build does not understand.
  const auto correction = r.u8("opacity correction");
  if (correction > static_cast<uint8_t>(compositor::OpacityCorrection::kPerRay))
    fail("parameters", "opacity correction: " + std::to_string(correction) +
                           " is unknown (0 off, 1 per frame, 2 per ray)");
  m.opacityCorrection = static_cast<compositor::OpacityCorrection>(correction);
  const auto classification = r.u8("classification");
  if (classification > static_cast<uint8_t>(compositor::Classification::kPreIntegrated))
    fail("parameters", "classification: " + std::to_string(classification) +
                           " is unknown (0 post, 1 pre-integrated)");
  m.classification = static_cast<compositor::Classification>(classification);
  m.sliceSamples = static_cast<int32_t>(r.ranged("slice samples", 0, compositor::kMaxSliceSamples));
  m.luminance = r.boolean("luminance");
  const auto codec = r.u8("codec");
  if (codec > static_cast<uint8_t>(Codec::kZstdWindow))
    fail("parameters", "codec: " + std::to_string(codec) + " is unknown");
  m.codec = static_cast<Codec>(codec);
  const auto format = r.u8("pixel format");
  if (format > static_cast<uint8_t>(PixelFormat::kFloat16))
    fail("parameters", "pixel format: " + std::to_string(format) + " is unknown");
  m.pixelFormat = static_cast<PixelFormat>(format);
  m.partition =
      r.boolean("partition") ? compositor::PartitionMode::kCost : compositor::PartitionMode::kEqual;
  m.encodeOnRanks = r.boolean("encode on ranks");
  m.pipelineDepth = static_cast<int32_t>(r.ranged("pipeline depth", 1, 8));
  r.finish();
  return m;
}

std::vector<uint8_t> encodeFrameRequest(const FrameRequest& m) {
  WireWriter w;
  w.u64(m.frameId);
  writeVec3(w, m.view.eyeWorld);
  writeMatrix(w, m.view.clipFromRelative, 4);
  w.boolean(m.view.halfSpaceRelative.has_value());
  writeVec4(w, m.view.halfSpaceRelative.value_or(glm::dvec4(0.0)));
  w.i64(m.view.width);
  w.i64(m.view.height);
  w.boolean(m.screenWindow.has_value());
  writeWindow(w, m.screenWindow.value_or(compositor::PixelWindow{}));
  w.boolean(m.quality.has_value());
  w.f64(m.quality.value_or(0.0));
  w.i64(m.slot);
  return w.take();
}

FrameRequest decodeFrameRequest(const std::vector<uint8_t>& payload) {
  WireReader r(payload, "frame request");
  FrameRequest m;
  m.frameId = r.u64("frame id");
  m.view.eyeWorld = readVec3(r, "eye");
  m.view.clipFromRelative = readMatrix<glm::dmat4>(r, "clip from relative", 4);
  const bool half = r.boolean("has half-space");
  const glm::dvec4 plane = readVec4(r, "half-space");
  if (half) m.view.halfSpaceRelative = plane;
  m.view.width = static_cast<int>(r.ranged("width", 1, kMaxImageExtent));
  m.view.height = static_cast<int>(r.ranged("height", 1, kMaxImageExtent));
  const bool window = r.boolean("has screen window");
  const compositor::PixelWindow w =
      readWindow(r, "screen window", {0, 0, m.view.width, m.view.height});
  if (window) m.screenWindow = w;
  const bool hasQuality = r.boolean("has quality");
  const double quality = r.finite("quality");
  if (hasQuality && !(quality > 0.0 && quality <= 16.0))
    fail("frame request", "quality " + std::to_string(quality) + " is not in (0, 16]");
  if (!hasQuality && quality != 0.0)
    fail("frame request", "quality " + std::to_string(quality) + " without its flag (expected 0)");
  if (hasQuality) m.quality = quality;
  m.slot = static_cast<int32_t>(r.ranged("slot", 0, kMaxVolumeSlots - 1));
  r.finish();
  return m;
}

void writeFrameReplyHead(WireWriter& w, const FrameReply& m) {
  w.u64(m.frameId);
  w.string(m.error.substr(0, kMaxTextBytes));
  if (!m.error.empty()) return;
  writePlan(w, m.plan);
  w.u8(static_cast<uint8_t>(m.codec));
  w.u8(static_cast<uint8_t>(m.pixelFormat));
  w.u8(static_cast<uint8_t>(m.layout));
  // As doubles, which hold every float exactly, like the protocol's other real numbers.
  for (int c = 0; c < 3; ++c) w.f64(static_cast<double>(m.tint[c]));
  w.i64(static_cast<int64_t>(m.plan.parts.size()));
}

void writePartHead(WireWriter& w, const EncodedPart& part, uint32_t segments) {
  w.i64(part.width);
  w.i64(part.height);
  writeWindow(w, part.region);
  w.i64(segments);
}

void writeSegment(WireWriter& w, const EncodedSegment& segment) {
  writeWindow(w, segment.window);
  w.bytes(segment.bytes.data(), segment.bytes.size());
}

void writeFrameReplyTail(WireWriter& w, const FrameReply& m) {
  w.i64(static_cast<int64_t>(m.reports.size()));
  for (const compositor::RankReport& report : m.reports) writeReport(w, report);
  w.f64(m.planMs);
  w.f64(m.rootEncodeMs);
  w.f64(m.groupMs);
}

std::vector<uint8_t> encodeFrameReply(const FrameReply& m) {
  WireWriter w;
  writeFrameReplyHead(w, m);
  if (m.error.empty()) {
    for (const EncodedPart& part : m.parts) {
      writePartHead(w, part, static_cast<uint32_t>(part.segments.size()));
      for (const EncodedSegment& s : part.segments) writeSegment(w, s);
    }
  }
  writeFrameReplyTail(w, m);
  return w.take();
}

FrameReply decodeFrameReply(const std::vector<uint8_t>& payload) {
  FrameReply reply;
  decodeFrameReply(payload, reply);
  return reply;
}

void decodeFrameReply(const std::vector<uint8_t>& payload, FrameReply& m) {
  WireReader r(payload, "frame reply");
  m.frameId = r.u64("frame id");
  m.error = r.string("error", kMaxTextBytes);
  size_t partCount = 0;
  if (m.error.empty()) {
    m.plan = readPlan(r);
    const auto codec = r.u8("codec");
    if (codec > static_cast<uint8_t>(Codec::kZstdWindow))
      fail("frame reply", "codec: " + std::to_string(codec) + " is unknown");
    m.codec = static_cast<Codec>(codec);
    const auto format = r.u8("pixel format");
    if (format > static_cast<uint8_t>(PixelFormat::kFloat16))
      fail("frame reply", "pixel format: " + std::to_string(format) + " is unknown");
    m.pixelFormat = static_cast<PixelFormat>(format);
    const auto layout = r.u8("pixel layout");
    if (layout > static_cast<uint8_t>(compositor::PixelLayout::kLuminanceAlpha))
      fail("frame reply", "pixel layout: " + std::to_string(layout) + " is unknown");
    m.layout = static_cast<compositor::PixelLayout>(layout);
    for (int c = 0; c < 3; ++c) {
      const double t = r.finite("tint");
      if (!(t >= 0.0 && t <= 1.0))
        fail("frame reply",
             "tint: channel " + std::to_string(c) + " is " + std::to_string(t) + ", not in [0, 1]");
      m.tint[c] = static_cast<float>(t);
    }
    partCount =
        static_cast<size_t>(r.ranged("part count", static_cast<int64_t>(m.plan.parts.size()),
                                     static_cast<int64_t>(m.plan.parts.size())));
    if (m.parts.size() < partCount) m.parts.resize(partCount);
    for (size_t p = 0; p < partCount; ++p) {
      const compositor::Factorization& f = m.plan.parts[p];
      EncodedPart& part = m.parts[p];
      part.width = static_cast<int32_t>(r.ranged("part width", f.imageWidth, f.imageWidth));
      part.height = static_cast<int32_t>(r.ranged("part height", f.imageHeight, f.imageHeight));
      part.region = readWindow(r, "region", {0, 0, part.width, part.height});
      const size_t segments = static_cast<size_t>(r.ranged("segment count", 0, kMaxSegments));
      // Shrinking keeps the capacity of the segments that stay; growing adds empty ones.
      part.segments.resize(segments);
      for (EncodedSegment& segment : part.segments) {
        segment.window = readWindow(r, "segment window", part.region);
        const uint32_t size = r.u32("segment bytes");
        const size_t limit =
            maxEncodedBytes(m.codec, m.pixelFormat, m.layout, pixelsOf(segment.window));
        if (size > limit)
          fail("frame reply", "segment bytes: length " + std::to_string(size) +
                                  " over the limit of " + std::to_string(limit));
        const uint8_t* bytes = r.raw("segment bytes", size);
        segment.bytes.assign(bytes, bytes + size);
        segment.layout = m.layout;
      }
    }
  }
  m.parts.resize(partCount);
  const int64_t reports = r.ranged("report count", 0, kMaxGroupSize);
  m.reports.clear();
  for (int64_t i = 0; i < reports; ++i)
    m.reports.push_back(readReport(r, static_cast<int>(reports)));
  m.planMs = r.finite("plan ms");
  m.rootEncodeMs = r.finite("root encode ms");
  m.groupMs = r.finite("group ms");
  r.finish();
}

}  // namespace sw::net
