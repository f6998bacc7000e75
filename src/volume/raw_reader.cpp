// Headerless ("raw") volumes: every fact comes from the --raw-* flags in options.raw. With
// nothing in the file to cross-check, the one safeguard is its size, which must be exactly
// the header bytes plus the samples.

#include <cmath>
#include <string>

#include "core/error.h"
#include "volume/byte_order.h"
#include "volume/formats.h"
#include "volume/sample_reader.h"
#include "volume/volume_loader.h"

namespace sw::volume {

VolumeDescription describeRaw(const std::string& path, const LoadOptions& options) {
  const RawOptions& raw = options.raw;
  if (!raw.dims || !raw.type)
    fail(path,
         "a headerless raw volume needs --raw-dims NXxNYxNZ and --raw-type "
         "uint8|uint16|float32");
  for (int axis = 0; axis < 3; ++axis)
    if (!(raw.spacing[axis] > 0.0) || !std::isfinite(raw.spacing[axis]))
      fail(path, "--raw-spacing must be positive and finite on every axis");

  const SampleType type = *raw.type;
  const uint64_t sampleBytes = checkVolumeBudget(*raw.dims, type, options.memoryBudgetBytes, path);
  const uint64_t fileSize = regularFileSize(path);
  uint64_t expected = 0;
  if (__builtin_add_overflow(raw.headerBytes, sampleBytes, &expected) || fileSize != expected)
    fail(path, "header/size mismatch: the file is " + std::to_string(fileSize) +
                   " bytes, but --raw-offset " + std::to_string(raw.headerBytes) + " plus " +
                   dimsText(*raw.dims) + " " + sampleTypeName(type) + " samples (" +
                   std::to_string(sampleBytes) + " bytes) need " +
                   (expected >= raw.headerBytes ? std::to_string(expected)
                                                : std::string("more than 16 EiB")) +
                   " bytes; check --raw-dims, --raw-type and --raw-offset");

  SampleLayout layout;
  layout.type = storedTypeOf(type);
  layout.order = raw.byteOrder;
  layout.dims = *raw.dims;
  layout.spacing = raw.spacing;
  SampleSource source;
  source.path = path;
  source.offset = raw.headerBytes;
  source.exactSize = true;
  const std::string note =
      bytesPerSample(type) > 1 ? std::string(byteOrderName(raw.byteOrder)) + "-endian samples" : "";
  return describeSamples(path, "raw", source, layout, options, "", note);
}

Volume readRaw(const std::string& path, const LoadOptions& options) {
  return readVolume(describeRaw(path, options), options);
}

}  // namespace sw::volume
