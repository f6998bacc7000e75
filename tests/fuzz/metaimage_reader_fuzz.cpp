// Fuzz target: a MetaImage file (.mha: the header, then the samples inline after
// "ElementDataFile = LOCAL", raw or zlib; a detached ElementDataFile can only name the input
// itself or files that are not there), read whole by the same call sw-render makes, under a
// small memory budget.
#include "core/error.h"
#include "fuzz_support.h"
#include "volume/formats.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = sw::fuzz::writeInputFile("input.mha", data, size);
  sw::volume::LoadOptions options;
  options.memoryBudgetBytes = sw::fuzz::kFuzzMemoryBudget;
  options.progress = false;
  try {
    (void)sw::volume::readMetaImage(path, options);
  } catch (const sw::Error&) {
  }
  return 0;
}
