#pragma once
// One datagram of A.R.T. DTrack2's ASCII UDP output, read strictly. A datagram is lines
// (CR LF or LF) of records, each a name and fields; this reads
//   fr  FRAME                      the tracker's frame counter (an unsigned integer)
//   ts  SECONDS                    the tracker's time stamp (seconds since midnight, finite)
//   6d  N  then N bodies           [id qu][sx sy sz][b0 .. b8]
//   6df2 NDEF N then N flysticks   [id qu nbt nct][sx sy sz][b0 .. b8][bt.. ct..]
// where id counts from 0, qu is the quality (0..1; below 0: not tracked), sx sy sz the
// position in millimetres in the tracker's room frame (a 6d position may also be
// [sx sy sz eta theta phi], with Euler angles in degrees, as older DTrack versions send it:
// read and checked, not used, since the matrix is exact), and b0 .. b8 the body's rotation
// trackerFromBody, column by column (b0 b1 b2 is the first column). A flystick has ceil(nbt / 32)
// button words (unsigned 32-bit integers, one bit a button) and nct controller values in -1..1.
// Every other record name (3d, 6dcal, gl, 6dmt, ...) is skipped as DTrack may send them.
//
// Every count is bounded and must match the groups present, every number must be finite and
// in range, and a matrix must be a rotation; a datagram that breaks any of it throws sw::Error
// naming the line, the record and the field. The caller (tracker_receiver.h) counts it and
// goes on; nothing here keeps state.

#include <cstdint>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <optional>
#include <string_view>
#include <vector>

namespace sw::stereo {

// Bounds on what a datagram may declare (a DTrack2 system tracks far fewer).
inline constexpr int64_t kMaxDTrackBodies = 256;
inline constexpr int64_t kMaxDTrackBodyId = 1'000'000;
inline constexpr int64_t kMaxFlystickButtons = 256;
inline constexpr int64_t kMaxFlystickControllers = 64;
// Positions beyond this many millimetres from the tracker's origin are refused (1 km).
inline constexpr double kMaxDTrackPositionMm = 1e6;
// A matrix whose columns are further than this from orthonormal is not a rotation (DTrack
// prints 6 decimals, so a true rotation is within about 1e-5).
inline constexpr double kRotationTolerance = 1e-3;

struct DTrackBody {
  int64_t id = 0;
  double quality = 0.0;  // below 0: not tracked
  glm::dvec3 positionMm{0.0};
  glm::dmat3 trackerFromBody{1.0};
};

struct DTrackFlystick {
  DTrackBody pose;
  int64_t buttonCount = 0;
  std::vector<uint32_t> buttonWords;  // ceil(buttonCount / 32) words
  std::vector<double> controllers;
};

struct DTrackDatagram {
  std::optional<uint64_t> frameCounter;   // fr
  std::optional<double> timestampS;       // ts
  bool hasBodies = false;                 // a 6d record was there (perhaps "6d 0")
  std::vector<DTrackBody> bodies;         // 6d, in record order
  std::vector<DTrackFlystick> flysticks;  // 6df2
  int64_t flysticksDefined = 0;
};

DTrackDatagram parseDTrackDatagram(std::string_view text);

}  // namespace sw::stereo
