// sw-fuzz-seeds CORPUS_DIR: writes the generated seed inputs of every fuzz target into
// CORPUS_DIR/<target>/ (docs/fuzzing.md). Each seed is a small valid input made by the
// project's own writers and encoders (writeNrrd, the protocol's encode functions,
// encodeRegion), or byte by byte from the format's definition where the project has no
// writer (NIfTI-1, .den), so that the fuzzers start from inputs that get past the first
// checks. The text targets' seeds (TOML, CSV, transfer functions) are written by hand in the
// corpus, not here.
#include <zlib.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "compositor/camera_matrices.h"
#include "compositor/intermediate_image.h"
#include "core/camera_spec.h"
#include "core/error.h"
#include "net/framing.h"
#include "net/protocol.h"
#include "net/wire.h"
#include "unit/net/sample_frame_reply.h"
#include "volume/formats.h"

namespace {

namespace fs = std::filesystem;
namespace swc = sw::compositor;
namespace swn = sw::net;
namespace swv = sw::volume;
using Bytes = std::vector<uint8_t>;

fs::path gRoot;

void writeSeed(const std::string& target, const std::string& name, const Bytes& bytes) {
  const fs::path folder = gRoot / target;
  fs::create_directories(folder);
  std::ofstream out(folder / name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + (folder / name).string());
}

Bytes readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Bytes gzip(const Bytes& data) {
  z_stream z{};
  deflateInit2(&z, 9, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  Bytes out(deflateBound(&z, static_cast<uLong>(data.size())) + 32);
  z.next_in = const_cast<Bytef*>(data.data());
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  deflate(&z, Z_FINISH);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

Bytes concat(Bytes a, const Bytes& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Little- or big-endian integers and floats into a byte buffer.
void put(Bytes& b, size_t offset, uint64_t value, int width, bool big) {
  for (int i = 0; i < width; ++i)
    b[offset + static_cast<size_t>(i)] =
        static_cast<uint8_t>(value >> (8 * (big ? width - 1 - i : i)));
}
void putFloat(Bytes& b, size_t offset, float value, bool big) {
  put(b, offset, std::bit_cast<uint32_t>(value), 4, big);
}

swv::Volume smallVolume(swv::SampleType type) {
  swv::Volume volume(type, swv::Dims{4, 3, 2}, glm::dvec3(1.0, 0.5, 2.0));
  auto* bytes = static_cast<uint8_t*>(volume.data());
  for (size_t i = 0; i < volume.byteSize(); ++i) bytes[i] = static_cast<uint8_t>(i * 37 % 251);
  if (type == swv::SampleType::kFloat32)
    for (size_t i = 0; i < 24; ++i) static_cast<float*>(volume.data())[i] = 0.25f * float(i);
  return volume;
}

void nrrdSeeds() {
  const fs::path scratch = fs::temp_directory_path() / "sw-fuzz-seeds.nrrd";
  struct Case {
    const char* name;
    swv::SampleType type;
    swv::NrrdEncoding encoding;
    swv::ByteOrder order;
  };
  for (const Case& c : {Case{"uint8-raw.nrrd", swv::SampleType::kUint8, swv::NrrdEncoding::kRaw,
                             swv::ByteOrder::kLittle},
                        Case{"uint16-big-gzip.nrrd", swv::SampleType::kUint16,
                             swv::NrrdEncoding::kGzip, swv::ByteOrder::kBig},
                        Case{"float32-gzip.nrrd", swv::SampleType::kFloat32,
                             swv::NrrdEncoding::kGzip, swv::ByteOrder::kLittle}}) {
    swv::writeNrrd(smallVolume(c.type), scratch.string(), {c.encoding, c.order, false});
    writeSeed("nrrd_reader_fuzz", c.name, readFile(scratch));
  }
  fs::remove(scratch);
}

// The 348-byte NIfTI-1 header and the 4-byte extension flag (no extensions), 3 x 2 x 2.
Bytes niftiHeader(int datatype, int bitpix, bool big) {
  Bytes b(352, 0);
  put(b, 0, 348, 4, big);
  const int dim[8] = {3, 3, 2, 2, 1, 1, 1, 1};
  for (int i = 0; i < 8; ++i) put(b, 40 + 2 * size_t(i), uint16_t(dim[i]), 2, big);
  put(b, 70, uint16_t(datatype), 2, big);
  put(b, 72, uint16_t(bitpix), 2, big);
  const float pixdim[4] = {1.0f, 0.5f, 1.5f, 2.5f};
  for (int i = 0; i < 4; ++i) putFloat(b, 76 + 4 * size_t(i), pixdim[i], big);
  putFloat(b, 108, 352.0f, big);  // vox_offset
  b[123] = 2 | 8;                 // mm and s
  put(b, 252, 1, 2, big);         // qform_code
  putFloat(b, 256, 0.5f, big);    // quatern_b
  std::memcpy(b.data() + 344, "n+1", 4);
  return b;
}

void niftiSeeds() {
  const Bytes samples8 = {0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110};
  Bytes samples16(24);
  for (size_t i = 0; i < 12; ++i) put(samples16, 2 * i, 1000 * i, 2, true);
  Bytes samples32(48);
  for (size_t i = 0; i < 12; ++i) putFloat(samples32, 4 * i, 0.5f * float(i), false);
  writeSeed("nifti_reader_fuzz", "uint8.nii", concat(niftiHeader(2, 8, false), samples8));
  writeSeed("nifti_reader_fuzz", "int16-big.nii", concat(niftiHeader(4, 16, true), samples16));
  writeSeed("nifti_reader_fuzz", "float32.nii.gz",
            gzip(concat(niftiHeader(16, 32, false), samples32)));
}

// 62-byte VolPack header: map_version 1, orig_len, ..., map_len, ..., map_length.
Bytes denFile(bool big) {
  Bytes b(62, 0);
  put(b, 0, 1, 2, big);
  const uint16_t len[3] = {4, 3, 2};
  for (int i = 0; i < 3; ++i) put(b, 2 + 6 * 2 + 2 * size_t(i), len[i], 2, big);
  for (int i = 0; i < 3; ++i) put(b, 2 + 24 * 2 + 2 * size_t(i), len[i], 2, big);
  put(b, 2 + 28 * 2, 24, 4, big);
  for (uint8_t i = 0; i < 24; ++i) b.push_back(uint8_t(i * 10));
  return b;
}

void denSeeds() {
  writeSeed("den_reader_fuzz", "little.den", denFile(false));
  writeSeed("den_reader_fuzz", "big.den", denFile(true));
}

// The raw target's control bytes (raw_reader_fuzz.cpp), then the file.
void rawSeeds() {
  Bytes u8 = {4, 3, 2, 0, 0, 0};
  for (uint8_t i = 0; i < 24; ++i) u8.push_back(uint8_t(i * 9));
  Bytes u16 = {2, 2, 2, 1, 1, 4, 'h', 'd', 'r', '!'};
  for (int i = 0; i < 8; ++i) u16.insert(u16.end(), {uint8_t(i), uint8_t(200 - i)});
  Bytes f32 = {2, 2, 1, 2, 0, 0};
  for (int i = 0; i < 4; ++i) {
    Bytes v(4);
    putFloat(v, 0, 0.25f * float(i), false);
    f32.insert(f32.end(), v.begin(), v.end());
  }
  writeSeed("raw_reader_fuzz", "uint8-4x3x2", u8);
  writeSeed("raw_reader_fuzz", "uint16-big-offset4", u16);
  writeSeed("raw_reader_fuzz", "float32-2x2x1", f32);
}

// Every decodable message of the protocol, the way protocol_decode_fuzz.cpp numbers them.
std::vector<std::pair<std::string, Bytes>> sampleMessages() {
  swn::Hello hello{std::string(32, 'a'), swn::Role::kCompositor, 1, 2, 2, "node1"};
  swn::VolumeBegin begin;
  begin.spec = "ct.nrrd";
  begin.type = swv::SampleType::kUint16;
  begin.dims = {10, 20, 30};
  begin.info.format = "nrrd";
  begin.byteSize = 10 * 20 * 30 * 2;
  begin.slot = 2;
  swn::VolumeReady ready;
  ready.dims = {10, 20, 30};
  ready.bytesPerRank = 12000;
  ready.note = "converted";
  swn::RenderParameters parameters;
  parameters.transferFunction = "0:0:0:0:0,1:1:0.5:0.25:0.75";
  parameters.pipelineDepth = 2;
  // Protocol 4's fields away from their defaults, so the seed covers each one's byte.
  parameters.opacityCorrection = swc::OpacityCorrection::kPerFrame;
  parameters.classification = swc::Classification::kPreIntegrated;
  parameters.sliceSamples = 3;
  parameters.luminance = false;
  sw::CameraSpec camera;
  camera.near = 0.5;
  const swn::FrameRequest request{7, swc::viewSpecOf(camera, 64, 48),
                                  swc::PixelWindow{1, 2, 30, 40}, 0.75, 2};
  return {{"hello", swn::encodeHello(hello)},
          {"welcome", swn::encodeWelcome({swn::Role::kDisplay})},
          {"error", swn::encodeError("no volume yet")},
          {"volume-begin", swn::encodeVolumeBegin(begin)},
          {"volume-chunk", swn::encodeVolumeChunkHeader(4096)},
          {"volume-end", swn::encodeVolumeEnd({12000, 1})},
          {"volume-ready", swn::encodeVolumeReady(ready)},
          {"parameters", swn::encodeParameters(parameters)},
          {"frame-request", swn::encodeFrameRequest(request)},
          {"frame-reply", swn::encodeFrameReply(swn::sampleFrameReply(swc::PixelLayout::kRgba,
                                                                      swn::Codec::kRleWindow))},
          {"frame-reply-reused", swn::encodeFrameReply(swn::sampleFrameReply(
                                     swc::PixelLayout::kLuminanceAlpha, swn::Codec::kZstdWindow))}};
}

void protocolSeeds() {
  const auto messages = sampleMessages();
  for (size_t i = 0; i < messages.size(); ++i)
    writeSeed("protocol_decode_fuzz", messages[i].first,
              concat(Bytes{uint8_t(i)}, messages[i].second));
}

Bytes framed(swn::MessageType type, const Bytes& payload) {
  swn::WireWriter w;
  w.u32(swn::kMagic);
  w.u16(swn::kProtocolVersion);
  w.u16(static_cast<uint16_t>(type));
  w.u32(static_cast<uint32_t>(payload.size()));
  w.raw(payload.data(), payload.size());
  return w.take();
}

void framingSeeds() {
  const auto m = sampleMessages();
  using T = swn::MessageType;
  Bytes display = framed(T::kHello, m[0].second);
  display = concat(display, framed(T::kVolumeBegin, m[3].second));
  display = concat(display, framed(T::kVolumeEnd, m[5].second));
  display = concat(display, framed(T::kParameters, m[7].second));
  display = concat(display, framed(T::kFrameRequest, m[8].second));
  display = concat(display, framed(T::kBye, {}));
  Bytes group = framed(T::kWelcome, m[1].second);
  group = concat(group, framed(T::kVolumeReady, m[6].second));
  group = concat(group, framed(T::kFrameReply, m[9].second));
  group = concat(group, framed(T::kError, m[2].second));
  writeSeed("framing_fuzz", "display-to-group", display);
  writeSeed("framing_fuzz", "group-to-display", group);
}

// The codec target's control bytes (codec_decode_fuzz.cpp), then one encoded segment of an
// 8 x 6 image with a few touched pixels, for every codec, format and layout.
void codecSeeds() {
  for (int codec = 0; codec < 5; ++codec)
    for (int format = 0; format < 2; ++format)
      for (int layout = 0; layout < 2; ++layout) {
        const auto l = static_cast<swc::PixelLayout>(layout);
        swc::IntermediateImage image(8, 6, l);
        for (int y = 2; y < 5; ++y) image.rowData(y)[3] = 0.125f * float(y);
        image.rowData(3)[channelsOf(l) * 5 + 1] = 0.5f;
        const swc::PixelWindow region{1, 1, 7, 5};
        const swn::EncodedSegment s = encodeRegion(image, region, static_cast<swn::Codec>(codec),
                                                   static_cast<swn::PixelFormat>(format));
        Bytes input = {uint8_t(codec),
                       uint8_t(format),
                       uint8_t(layout),
                       7,
                       5,
                       uint8_t(s.window.x0),
                       uint8_t(s.window.y0),
                       uint8_t(s.window.x1),
                       uint8_t(s.window.y1),
                       uint8_t(codec & 1)};
        writeSeed("codec_decode_fuzz",
                  std::string(swn::codecName(static_cast<swn::Codec>(codec))) + "-" +
                      swn::pixelFormatName(static_cast<swn::PixelFormat>(format)) + "-" +
                      swc::pixelLayoutName(l),
                  concat(input, s.bytes));
      }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: sw-fuzz-seeds CORPUS_DIR\n";
    return 1;
  }
  try {
    gRoot = argv[1];
    nrrdSeeds();
    niftiSeeds();
    denSeeds();
    rawSeeds();
    protocolSeeds();
    framingSeeds();
    codecSeeds();
  } catch (const std::exception& e) {
    std::cerr << "sw-fuzz-seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
