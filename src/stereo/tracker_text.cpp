#include "stereo/tracker_text.h"

#include <charconv>
#include <cmath>
#include <glm/glm.hpp>

#include "core/error.h"
#include "core/parse.h"

namespace sw::stereo {

int64_t trackerInteger(std::string_view text, const std::string& field, int64_t low, int64_t high,
                       const std::string& where) {
  int64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    fail(where, field + ": expected an integer, got " + excerpt(text));
  if (value < low || value > high)
    fail(where, field + ": " + std::to_string(value) + " is outside " + std::to_string(low) + ".." +
                    std::to_string(high));
  return value;
}

double trackerNumber(std::string_view text, const std::string& field, double low, double high,
                     const std::string& where) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size())
    fail(where, field + ": expected a number, got " + excerpt(text));
  if (!std::isfinite(value)) fail(where, field + ": " + excerpt(text) + " is not finite");
  if (value < low || value > high)
    fail(where, field + ": " + excerpt(text) + " is outside " + shortestText(low) + " .. " +
                    shortestText(high));
  return value;
}

std::vector<std::string_view> words(std::string_view text) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    const size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
    if (i > start) out.push_back(text.substr(start, i - start));
  }
  return out;
}

std::string excerpt(std::string_view text) {
  constexpr size_t kLongest = 40;
  std::string out = "'";
  for (size_t i = 0; i < text.size() && i < kLongest; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    out += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
  }
  return out + (text.size() > kLongest ? "...'" : "'");
}

bool isRotation(const glm::dmat3& m, double tolerance) {
  const glm::dmat3 gram = glm::transpose(m) * m;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r)
      if (!(std::abs(gram[c][r] - (c == r ? 1.0 : 0.0)) <= tolerance)) return false;
  return std::abs(glm::determinant(m) - 1.0) <= 3.0 * tolerance;
}

}  // namespace sw::stereo
