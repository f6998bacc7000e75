#include "stereo/dtrack_datagram.h"

#include <charconv>
#include <cmath>
#include <string>

#include "core/error.h"
#include "core/parse.h"
#include "stereo/tracker_text.h"

namespace sw::stereo {

namespace {

// Reads one record's fields: bare words and bracketed groups, left to right; every failure
// names the record's line and name.
class RecordReader {
 public:
  RecordReader(std::string_view fields, int line, std::string_view name)
      : mRest(fields),
        mWhere("DTrack datagram line " + std::to_string(line) + " (" + excerpt(name) + ")") {}

  [[noreturn]] void failHere(const std::string& what) const { fail(mWhere, what); }

  int64_t integer(const char* field, int64_t low, int64_t high) {
    return trackerInteger(word(field), field, low, high, mWhere);
  }
  double real(const char* field, double low, double high) {
    return trackerNumber(word(field), field, low, high, mWhere);
  }

  // "[a b c ...]" with exactly `count` values (or `otherCount`, where that is not 0).
  std::vector<std::string_view> group(size_t count, const std::string& what,
                                      size_t otherCount = 0) {
    skipSpace();
    if (mRest.empty() || mRest.front() != '[')
      failHere(what + ": expected '[' with " + std::to_string(count) + " values, got " +
               excerpt(mRest));
    const size_t close = mRest.find(']');
    if (close == std::string_view::npos) failHere(what + ": no closing ']'");
    const std::vector<std::string_view> values = words(mRest.substr(1, close - 1));
    if (values.size() != count && (otherCount == 0 || values.size() != otherCount))
      failHere(what + ": expected " + std::to_string(count) +
               (otherCount ? " or " + std::to_string(otherCount) : std::string()) +
               " values, got " + std::to_string(values.size()));
    mRest.remove_prefix(close + 1);
    return values;
  }

  void expectEnd() {
    skipSpace();
    if (!mRest.empty()) failHere("unexpected text after the last field: " + excerpt(mRest));
  }

  const std::string& where() const { return mWhere; }

 private:
  std::string_view word(const char* field) {
    skipSpace();
    const size_t end = mRest.find_first_of(" \t[");
    const std::string_view w = mRest.substr(0, end);
    if (w.empty()) failHere(std::string("missing ") + field);
    mRest.remove_prefix(w.size());
    return w;
  }
  void skipSpace() {
    while (!mRest.empty() && (mRest.front() == ' ' || mRest.front() == '\t'))
      mRest.remove_prefix(1);
  }

  std::string_view mRest;
  std::string mWhere;
};

double number(std::string_view text, const std::string& field, double low, double high,
              const RecordReader& reader) {
  return trackerNumber(text, field, low, high, reader.where());
}

glm::dmat3 rotationColumns(const std::vector<std::string_view>& b, const std::string& what,
                           const RecordReader& reader) {
  glm::dmat3 m(1.0);
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      m[c][r] = number(b[static_cast<size_t>(3 * c + r)], what + " b" + std::to_string(3 * c + r),
                       -1.0 - kRotationTolerance, 1.0 + kRotationTolerance, reader);
  if (!isRotation(m, kRotationTolerance))
    reader.failHere(what +
                    ": [b0 .. b8] is not a rotation matrix (columns not orthonormal "
                    "within 1e-3, or a reflection)");
  return m;
}

// [id qu ...] already split; the position group and the matrix group follow. A 6d position
// may carry the three Euler angles after it (older DTrack output), a 6df2 position never.
DTrackBody readPose(RecordReader& reader, const std::vector<std::string_view>& head,
                    bool anglesAllowed, const std::string& what) {
  DTrackBody body;
  body.id = trackerInteger(head[0], (what + " id").c_str(), 0, kMaxDTrackBodyId, reader.where());
  body.quality = number(head[1], what + " quality", -1.0, 1.0, reader);
  const std::vector<std::string_view> s =
      reader.group(3, what + " position", anglesAllowed ? 6 : 0);
  for (int i = 0; i < 3; ++i)
    body.positionMm[i] = number(s[static_cast<size_t>(i)], what + " position",
                                -kMaxDTrackPositionMm, kMaxDTrackPositionMm, reader);
  for (size_t i = 3; i < s.size(); ++i) number(s[i], what + " angle", -360.0, 360.0, reader);
  body.trackerFromBody = rotationColumns(reader.group(9, what + " rotation"), what, reader);
  return body;
}

void read6d(RecordReader& reader, DTrackDatagram& out) {
  const int64_t count = reader.integer("the body count", 0, kMaxDTrackBodies);
  for (int64_t i = 0; i < count; ++i) {
    const std::string what = "body " + std::to_string(i + 1) + " of " + std::to_string(count);
    const std::vector<std::string_view> head = reader.group(2, what + " [id qu]");
    out.bodies.push_back(readPose(reader, head, true, what));
  }
  reader.expectEnd();
}

DTrackFlystick readFlystick(RecordReader& reader, const std::string& what) {
  const std::vector<std::string_view> head = reader.group(4, what + " [id qu nbt nct]");
  DTrackFlystick stick;
  stick.buttonCount =
      trackerInteger(head[2], (what + " nbt").c_str(), 0, kMaxFlystickButtons, reader.where());
  const int64_t controllers =
      trackerInteger(head[3], (what + " nct").c_str(), 0, kMaxFlystickControllers, reader.where());
  stick.pose = readPose(reader, head, false, what);
  const size_t words = static_cast<size_t>((stick.buttonCount + 31) / 32);
  const std::vector<std::string_view> inputs =
      reader.group(words + static_cast<size_t>(controllers), what + " buttons and controllers");
  for (size_t i = 0; i < words; ++i)
    stick.buttonWords.push_back(static_cast<uint32_t>(trackerInteger(
        inputs[i], (what + " button word").c_str(), 0, 0xffffffffLL, reader.where())));
  for (size_t i = words; i < inputs.size(); ++i)
    stick.controllers.push_back(number(inputs[i], what + " controller", -1.0, 1.0, reader));
  return stick;
}

void read6df2(RecordReader& reader, DTrackDatagram& out) {
  out.flysticksDefined = reader.integer("the defined flystick count", 0, kMaxDTrackBodies);
  const int64_t count = reader.integer("the flystick count", 0, out.flysticksDefined);
  for (int64_t i = 0; i < count; ++i)
    out.flysticks.push_back(
        readFlystick(reader, "flystick " + std::to_string(i + 1) + " of " + std::to_string(count)));
  reader.expectEnd();
}

// Each record may appear once in a datagram.
struct SeenRecords {
  bool bodies = false, flysticks = false;
};

void readRecord(std::string_view name, RecordReader& reader, DTrackDatagram& out,
                SeenRecords& seen) {
  if (name == "fr") {
    if (out.frameCounter) reader.failHere("a second frame counter");
    out.frameCounter =
        static_cast<uint64_t>(reader.integer("the frame counter", 0, kMaxExactInteger));
    reader.expectEnd();
  } else if (name == "ts") {
    if (out.timestampS) reader.failHere("a second time stamp");
    out.timestampS = reader.real("the time stamp", 0.0, kMaxTrackerTimestamp);
    reader.expectEnd();
  } else if (name == "6d") {
    if (seen.bodies) reader.failHere("a second 6d record");
    seen.bodies = true;
    read6d(reader, out);
  } else if (name == "6df2") {
    if (seen.flysticks) reader.failHere("a second 6df2 record");
    seen.flysticks = true;
    read6df2(reader, out);
  }
}

}  // namespace

DTrackDatagram parseDTrackDatagram(std::string_view text) {
  DTrackDatagram out;
  SeenRecords seen;
  int line = 0;
  for (std::string_view rest = text; !rest.empty();) {
    const size_t end = rest.find('\n');
    std::string_view record = rest.substr(0, end);
    rest.remove_prefix(end == std::string_view::npos ? rest.size() : end + 1);
    ++line;
    if (!record.empty() && record.back() == '\r') record.remove_suffix(1);
    record = trim(record);
    if (record.empty()) continue;
    const size_t nameEnd = record.find_first_of(" \t");
    const std::string_view name = record.substr(0, nameEnd);
    RecordReader reader(nameEnd == std::string_view::npos ? "" : record.substr(nameEnd), line,
                        name);
    readRecord(name, reader, out, seen);
  }
  out.hasBodies = seen.bodies;
  return out;
}

}  // namespace sw::stereo
