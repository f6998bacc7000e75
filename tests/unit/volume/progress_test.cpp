// Progress on a terminal: percentages rewritten in place, printed only when they change, and
// nothing at all for small jobs or non-terminal streams (so logs stay clean). The oracle is
// the exact text written to a temporary stream.

#include "core/progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace sw {
namespace {

std::string captured(std::FILE* file) {
  std::fflush(file);
  std::rewind(file);
  std::string text;
  char buffer[256];
  size_t got;
  while ((got = std::fread(buffer, 1, sizeof buffer, file)) > 0) text.append(buffer, got);
  return text;
}

TEST(Progress, PrintsEachPercentOnceAndFinishesWithANewline) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    Progress progress("loading x", 200, file, 0, /*force=*/true);
    progress.update(1);    // 0%
    progress.update(2);    // 1%
    progress.update(3);    // still 1%: nothing new
    progress.update(100);  // 50%
  }                        // destructor finishes at 100%
  EXPECT_EQ(captured(file),
            "\rloading x:   0%\rloading x:   1%\rloading x:  50%\rloading x: 100%\n");
  std::fclose(file);
}

TEST(Progress, SilentForSmallJobsAndNonTerminals) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  {
    Progress small("small", 10, file, 1000, /*force=*/true);
    small.update(5);
    Progress notTerminal("file", 1 << 30, file);  // a temporary file is not a terminal
    notTerminal.update(1 << 29);
  }
  EXPECT_EQ(captured(file), "");
  std::fclose(file);
}

}  // namespace
}  // namespace sw
