#include "core/progress.h"

#include <unistd.h>

namespace sw {

bool isTerminal(std::FILE* stream) { return stream && ::isatty(::fileno(stream)) == 1; }

Progress::Progress(std::string label, uint64_t total, std::FILE* stream, uint64_t minBytes,
                   bool force)
    : mLabel(std::move(label)),
      mTotal(total),
      mStream(stream),
      mActive(total > 0 && total >= minBytes && (force || isTerminal(stream))) {}

Progress::~Progress() { finish(); }

void Progress::update(uint64_t done) {
  if (!mActive) return;
  const int percent = static_cast<int>(done >= mTotal ? 100 : (done * 100) / mTotal);
  if (percent == mLastPercent) return;
  mLastPercent = percent;
  std::fprintf(mStream, "\r%s: %3d%%", mLabel.c_str(), percent);
  std::fflush(mStream);
}

void Progress::finish() {
  if (!mActive) return;
  update(mTotal);
  std::fputc('\n', mStream);
  std::fflush(mStream);
  mActive = false;
}

}  // namespace sw
