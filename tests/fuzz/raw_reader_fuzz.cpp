// Fuzz target: a headerless volume. The first kControlBytes bytes choose the --raw-* options
// (small dims, each type, byte order, offset); the rest is the file. Reading succeeds only
// when the file's size matches them exactly, which the fuzzer finds from the seeds.
#include <array>

#include "core/error.h"
#include "fuzz_support.h"
#include "volume/formats.h"

namespace {

constexpr size_t kControlBytes = 6;
constexpr std::array kTypes = {sw::volume::SampleType::kUint8, sw::volume::SampleType::kUint16,
                               sw::volume::SampleType::kFloat32};

// Dims up to 16 per axis and offsets up to 255 keep each file a few KiB; sizes beyond the
// budget are the other targets' and the unit tests' concern.
sw::volume::RawOptions rawOptions(const uint8_t* control) {
  sw::volume::RawOptions raw;
  raw.dims = sw::volume::Dims{control[0] % 17, control[1] % 17, control[2] % 17};
  raw.type = kTypes[control[3] % kTypes.size()];
  raw.byteOrder = control[4] & 1 ? sw::volume::ByteOrder::kBig : sw::volume::ByteOrder::kLittle;
  raw.headerBytes = control[5];
  return raw;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < kControlBytes) return 0;
  sw::volume::LoadOptions options;
  options.memoryBudgetBytes = sw::fuzz::kFuzzMemoryBudget;
  options.progress = false;
  options.raw = rawOptions(data);
  const std::string path =
      sw::fuzz::writeInputFile("input.raw", data + kControlBytes, size - kControlBytes);
  try {
    (void)sw::volume::readRaw(path, options);
  } catch (const sw::Error&) {
  }
  return 0;
}
