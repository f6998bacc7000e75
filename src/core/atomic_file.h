#pragma once
// Writes a whole file or nothing: data goes to "<path>.tmp-<pid>" beside the target, is
// flushed, and is renamed over the target only on success. On failure the temporary file is
// removed and sw::Error names the path and the system error.

#include <cstdio>
#include <functional>
#include <string>

namespace sw {

// Calls write(FILE*) on the temporary file; write may throw, which aborts the whole write.
void writeFileAtomically(const std::string& path, const std::function<void(std::FILE*)>& write);

}  // namespace sw
