#pragma once
// Strict reading of the numbers in tracker datagrams (dtrack_datagram.h, udp_line_sample.h):
// text from the network, so every value is checked against a range, every failure names
// the field and quotes at most a short printable excerpt of what came.

#include <cstdint>
#include <glm/mat3x3.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace sw::stereo {

// Integers up to 2^53 (a frame counter at 1 kHz lasts 285,000 years).
inline constexpr int64_t kMaxExactInteger = int64_t{1} << 53;
// Tracker time stamps in seconds: finite and at most this (1e10 s: Unix times fit).
inline constexpr double kMaxTrackerTimestamp = 1e10;

// A decimal integer in [low, high]; else sw::Error "where: FIELD: ...".
int64_t trackerInteger(std::string_view text, const std::string& field, int64_t low, int64_t high,
                       const std::string& where);
// A finite decimal number in [low, high]; else sw::Error "where: FIELD: ...".
double trackerNumber(std::string_view text, const std::string& field, double low, double high,
                     const std::string& where);
// Whitespace-separated words (spaces and tabs).
std::vector<std::string_view> words(std::string_view text);
// "'TEXT'" with at most 40 characters, non-printable ones as '?', "..." when cut.
std::string excerpt(std::string_view text);
// Columns orthonormal within `tolerance` and determinant near +1.
bool isRotation(const glm::dmat3& m, double tolerance);

}  // namespace sw::stereo
