#include "stereo/tracker_recording.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <utility>

#include "core/check.h"
#include "core/error.h"
#include "core/parse.h"
#include "core/text_file.h"

namespace sw::stereo {

TrackerRecording::TrackerRecording(std::vector<TrackerSample> samples)
    : mSamples(std::move(samples)) {
  SW_CHECK(!mSamples.empty());
  for (size_t i = 1; i < mSamples.size(); ++i) SW_CHECK_LT(mSamples[i - 1].time, mSamples[i].time);
}

HeadPose TrackerRecording::at(double time) const {
  if (!(time > mSamples.front().time)) return mSamples.front().head;
  if (!(time < mSamples.back().time)) return mSamples.back().head;
  // The first sample later than `time`; it has a predecessor because time > the first.
  const auto after =
      std::upper_bound(mSamples.begin(), mSamples.end(), time,
                       [](double t, const TrackerSample& sample) { return t < sample.time; });
  const TrackerSample& a = *(after - 1);
  const TrackerSample& b = *after;
  const double f = (time - a.time) / (b.time - a.time);
  HeadPose pose;
  pose.positionRoom = a.head.positionRoom + f * (b.head.positionRoom - a.head.positionRoom);
  // glm::slerp negates one end when their dot product is negative: the shorter arc.
  pose.roomFromHead = glm::normalize(glm::slerp(a.head.roomFromHead, b.head.roomFromHead, f));
  return pose;
}

namespace {
constexpr std::array<std::string_view, 8> kColumns = {"time", "x",  "y",  "z",
                                                      "qw",   "qx", "qy", "qz"};

bool isHeader(const std::vector<std::string_view>& fields) {
  if (fields.size() != kColumns.size()) return false;
  for (size_t i = 0; i < fields.size(); ++i) {
    const std::string_view field = trim(fields[i]);
    if (field.size() != kColumns[i].size()) return false;
    for (size_t k = 0; k < field.size(); ++k)
      if (std::tolower(static_cast<unsigned char>(field[k])) != kColumns[i][k]) return false;
  }
  return true;
}
}  // namespace

TrackerRecording parseTrackerCsv(std::string_view text, const std::string& fileName,
                                 double metresPerUnit) {
  std::vector<TrackerSample> samples;
  std::vector<int> sampleLines;
  int lineNumber = 0;
  bool firstContentLine = true;
  size_t start = 0;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++lineNumber;
    if (const size_t hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    const std::string where = fileName + ":" + std::to_string(lineNumber);
    const auto fields = split(line, ',');
    if (firstContentLine && isHeader(fields)) {
      firstContentLine = false;
      continue;
    }
    firstContentLine = false;
    if (fields.size() != kColumns.size())
      fail(where, "expected 8 comma-separated values time,x,y,z,qw,qx,qy,qz, got " +
                      std::to_string(fields.size()) + " in '" + printableExcerpt(line) + "'");
    double values[8];
    for (size_t i = 0; i < 8; ++i)
      values[i] = parseDouble(fields[i], where + " (column " + std::string(kColumns[i]) + ")");
    if (!(std::abs(values[0]) <= kMaxTrackerTime))
      fail(where, "time " + shortestText(values[0]) + " is outside [" +
                      shortestText(-kMaxTrackerTime) + ", " + shortestText(kMaxTrackerTime) +
                      "] s (seconds; Unix times fit)");
    TrackerSample sample;
    sample.time = values[0];
    sample.head.positionRoom = metresPerUnit * glm::dvec3(values[1], values[2], values[3]);
    const glm::dquat q(values[4], values[5], values[6], values[7]);
    const double length = glm::length(q);
    if (!(std::abs(length - 1.0) <= kUnitQuaternionTolerance))
      fail(where, "the orientation qw,qx,qy,qz has length " + shortestText(length) +
                      "; a unit quaternion (length 1 within 1e-3) is required");
    sample.head.roomFromHead = q / length;
    if (!samples.empty() && !(sample.time > samples.back().time))
      fail(where, "time " + shortestText(sample.time) + " does not increase (line " +
                      std::to_string(sampleLines.back()) + " has time " +
                      shortestText(samples.back().time) + "); samples must be in time order");
    samples.push_back(sample);
    sampleLines.push_back(lineNumber);
  }
  if (samples.empty()) fail(fileName, "the tracker file holds no samples (time,x,y,z,qw,qx,qy,qz)");
  return TrackerRecording(std::move(samples));
}

TrackerRecording loadTrackerCsv(const std::string& path, double metresPerUnit) {
  return parseTrackerCsv(readTextFile(path, kMaxTrackerFileBytes, "the tracker file"), path,
                         metresPerUnit);
}

}  // namespace sw::stereo
