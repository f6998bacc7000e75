// VolPack density (.den) reader, after denfile.c of the VolPack examples (Lacroute 1994):
// 29 int16 header fields then one int32, 62 bytes in all, packed, followed by map_length
// uint8 samples. map_version is 1 in the byte order of the machine that wrote the file, so
// reading it as 1 or as 0x0100 decides the byte order of the whole header.

#include <string>

#include "core/error.h"
#include "volume/byte_order.h"
#include "volume/formats.h"
#include "volume/sample_reader.h"
#include "volume/volume_loader.h"

namespace sw::volume {

namespace {

constexpr size_t kHeaderBytes = 62;
constexpr int16_t kMapVersion = 1;

// Offsets of the int16 triples and the int32 that follow map_version.
constexpr size_t kOrigLen = 2 + 6 * 2;
constexpr size_t kMapLen = 2 + 24 * 2;
constexpr size_t kMapWarps = 2 + 27 * 2;
constexpr size_t kMapLength = 2 + 28 * 2;

}  // namespace

VolumeDescription describeDen(const std::string& path, const LoadOptions& options) {
  const std::vector<unsigned char> header = readPrefix(path, false, kHeaderBytes);
  if (header.size() < kHeaderBytes)
    fail(path, "truncated header: expected " + std::to_string(kHeaderBytes) +
                   " bytes of .den header, found " + std::to_string(header.size()));

  ByteOrder order = ByteOrder::kLittle;
  if (loadValue<int16_t>(header.data(), ByteOrder::kBig) == kMapVersion) {
    order = ByteOrder::kBig;
  } else if (loadValue<int16_t>(header.data(), ByteOrder::kLittle) != kMapVersion) {
    fail(path, "bad magic: not a VolPack .den file (map_version bytes " +
                   printableExcerpt(header.data(), 2) + ", expected 1 in either byte order)");
  }
  const auto i16 = [&](size_t offset) {
    return static_cast<int64_t>(loadValue<int16_t>(header.data() + offset, order));
  };
  const Dims dims{i16(kMapLen), i16(kMapLen + 2), i16(kMapLen + 4)};
  const int64_t mapLength = loadValue<int32_t>(header.data() + kMapLength, order);
  if (dims.x < 1 || dims.y < 1 || dims.z < 1 || mapLength != dims.count())
    fail(path, "inconsistent header: map_len is " + dimsText(dims) + " but map_length is " +
                   std::to_string(mapLength) + " (it must be the product of map_len)");

  SampleLayout layout;
  layout.type = StoredType::kUint8;
  layout.order = order;
  layout.dims = dims;
  SampleSource source;
  source.path = path;
  source.offset = kHeaderBytes;
  source.exactSize = true;
  const Dims original{i16(kOrigLen), i16(kOrigLen + 2), i16(kOrigLen + 4)};
  return describeSamples(path, "den", source, layout, options, "",
                         std::string(byteOrderName(order)) + "-endian header; original " +
                             dimsText(original) + ", map_warps " + std::to_string(i16(kMapWarps)));
}

Volume readDen(const std::string& path, const LoadOptions& options) {
  return readVolume(describeDen(path, options), options);
}

}  // namespace sw::volume
