#include "test_support.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "core/error.h"

namespace sw::test {

ScratchDir::ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "scratch";
  for (char& c : name)
    if (c == '/') c = '_';
  mPath = (std::filesystem::temp_directory_path() /
           ("shearwall-test-" + std::to_string(::getpid()) + "-" + name))
              .string();
  std::filesystem::remove_all(mPath);
  std::filesystem::create_directories(mPath);
}

ScratchDir::~ScratchDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  if (info && info->result() && info->result()->Failed()) return;
  std::error_code ignored;
  std::filesystem::remove_all(mPath, ignored);
}

void writeBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path);
}

std::vector<uint8_t> readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

CommandResult runCommand(const std::string& commandLine) {
  CommandResult result;
  const std::string full = commandLine + " 2>&1";
  std::FILE* pipe = ::popen(full.c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  size_t got;
  while ((got = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) result.output.append(buffer, got);
  const int status = ::pclose(pipe);
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

double maxChannelDifference(const Image& a, const Image& b) {
  if (a.width() != b.width() || a.height() != b.height())
    throw std::invalid_argument("maxChannelDifference: images of different sizes");
  double worst = 0.0;
  for (size_t i = 0; i < a.pixels().size(); ++i)
    for (int c = 0; c < 4; ++c)
      worst = std::max(worst, std::abs(static_cast<double>(a.pixels()[i][c]) -
                                       static_cast<double>(b.pixels()[i][c])));
  return worst;
}

bool ChildResult::exited() const { return WIFEXITED(waitStatus); }

bool ChildResult::endedByAlarm() const {
  return WIFSIGNALED(waitStatus) && WTERMSIG(waitStatus) == SIGALRM;
}

ChildResult runInChild(const std::function<std::string()>& fn, unsigned alarmSeconds) {
  ChildResult result;
  int fds[2];
  if (::pipe(fds) != 0) {
    result.output = "pipe failed";
    return result;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    if (alarmSeconds > 0) ::alarm(alarmSeconds);
    const std::string out = fn();
    [[maybe_unused]] const ssize_t written = ::write(fds[1], out.data(), out.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  char buffer[4096];
  ssize_t got = 0;
  while ((got = ::read(fds[0], buffer, sizeof buffer)) > 0)
    result.output.append(buffer, static_cast<size_t>(got));
  ::close(fds[0]);
  ::waitpid(pid, &result.waitStatus, 0);
  return result;
}

std::string replacedFirst(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

int lineOf(const std::string& text, const std::string& marker) {
  const size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << marker;
  int line = 1;
  for (size_t i = 0; i < at && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no sw::Error";
  return {};
}

}  // namespace sw::test
