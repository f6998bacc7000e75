// Reading the small text files every tool takes (configurations, transfer functions, tracker
// recordings): only a regular file is read, never more than the limit, and a FIFO, a device
// or an oversized file gives one sw::Error naming the path (docs/architecture.md "Errors").
// Oracle: the message substrings a user needs; a FIFO must be refused, not waited on, so each
// read runs in a child process that an alarm ends (a hang fails the test instead of hanging
// it).
#include "core/text_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "core/error.h"
#include "test_support.h"

namespace sw {
namespace {

using testing::AllOf;
using testing::HasSubstr;

// The sw::Error message of readTextFile(path, maxBytes) read in a child process that may run
// at most 10 s; "OK:<size>" when it reads the file, "HUNG" when the alarm ends it.
std::string childRead(const std::string& path, uint64_t maxBytes) {
  const test::ChildResult child = test::runInChild(
      [&]() -> std::string {
        try {
          return "OK:" + std::to_string(readTextFile(path, maxBytes, "the test file").size());
        } catch (const Error& e) {
          return e.what();
        }
      },
      10);
  if (child.endedByAlarm()) return "HUNG";
  if (!child.exited()) return "SIGNAL";
  return child.output;
}

TEST(TextFile, ReadsARegularFileWhole) {
  const test::ScratchDir dir;
  test::writeText(dir.file("a.txt"), "hello\nworld\n");
  EXPECT_EQ(readTextFile(dir.file("a.txt"), 100, "the test file"), "hello\nworld\n");
  EXPECT_EQ(readTextFile(dir.file("a.txt"), 12, "the test file"), "hello\nworld\n");
}

TEST(TextFile, AFifoIsRefusedWithoutWaitingForAWriter) {
  const test::ScratchDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THAT(childRead(fifo, 1000), AllOf(HasSubstr(fifo + ": not a regular file")));
}

TEST(TextFile, DevicesAndFoldersAreRefused) {
  const test::ScratchDir dir;
  EXPECT_THAT(childRead("/dev/zero", 1000), HasSubstr("/dev/zero: not a regular file"));
  EXPECT_THAT(childRead(dir.path(), 1000), HasSubstr(dir.path() + ": not a regular file"));
  EXPECT_THAT(childRead(dir.file("none"), 1000),
              HasSubstr(dir.file("none") + ": cannot open the test file"));
}

TEST(TextFile, AFileOverTheLimitIsRefusedBeforeItIsRead) {
  const test::ScratchDir dir;
  const std::string big = dir.file("big.txt");
  test::writeText(big, "x");
  std::filesystem::resize_file(big, uint64_t{1} << 30);  // sparse: costs no disk
  EXPECT_THAT(childRead(big, uint64_t{4} << 20),
              AllOf(HasSubstr(big + ": the test file is larger than 4 MiB")));
  test::writeText(big, std::string(101, 'a'));
  EXPECT_THAT(childRead(big, 100), HasSubstr(big + ": the test file is larger than 100 bytes"));
}

TEST(TextFile, ExcerptsArePrintableAndShort) {
  EXPECT_EQ(printableExcerpt("abc"), "abc");
  EXPECT_EQ(printableExcerpt(std::string("a\x01z", 3)), "a\\x01z");
  EXPECT_EQ(printableExcerpt(std::string(100, 'q'), 10), std::string(10, 'q') + "...");
}

}  // namespace
}  // namespace sw
