// Fuzz target: A VolPack .den file: the 62-byte header in either byte order, then the samples,
// read whole by the same call sw-render makes, under a small memory budget.
#include "core/error.h"
#include "fuzz_support.h"
#include "volume/formats.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = sw::fuzz::writeInputFile("input.den", data, size);
  sw::volume::LoadOptions options;
  options.memoryBudgetBytes = sw::fuzz::kFuzzMemoryBudget;
  options.progress = false;
  try {
    (void)sw::volume::readDen(path, options);
  } catch (const sw::Error&) {
  }
  return 0;
}
