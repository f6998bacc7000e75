#pragma once
// What every fuzz target shares: the libFuzzer entry point's types, a file to hand the
// readers that only take paths, and the rule that decides what counts as a finding.
//
// The rule (docs/fuzzing.md): bad input may throw sw::Error and nothing else. Any other
// exception escapes the entry point, and libFuzzer reports it as a crash, as it does every
// sanitizer report, abort (SW_CHECK), timeout and excess of -rss_limit_mb.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace sw::fuzz {

// The input as text (the parsers take string_view; the bytes are not copied).
inline std::string_view asText(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Writes the input to `name` in a private folder made once per process (mkdtemp under
// $TMPDIR or /tmp, removed at exit) and returns its path. The readers see an ordinary
// regular file, as they would on disk; one file per name, rewritten for every input.
std::string writeInputFile(const std::string& name, const uint8_t* data, size_t size);

// The memory budget the volume targets load under: headers may claim any size, and this
// keeps every accepted volume far below -rss_limit_mb.
inline constexpr uint64_t kFuzzMemoryBudget = uint64_t{64} << 20;

}  // namespace sw::fuzz

// libFuzzer calls this once per input; it returns 0 (other values are reserved).
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
