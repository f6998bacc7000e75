#include "core/parse.h"

#include <charconv>
#include <cmath>

#include "core/error.h"
#include "core/text_file.h"

namespace sw {

std::string_view trim(std::string_view text) {
  const char* space = " \t\r\n";
  const size_t first = text.find_first_not_of(space);
  if (first == std::string_view::npos) return {};
  const size_t last = text.find_last_not_of(space);
  return text.substr(first, last - first + 1);
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end == std::string_view::npos ? end : end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return parts;
}

std::string shortestText(double value) {
  char text[32];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

double parseDouble(std::string_view text, const std::string& where) {
  const std::string_view t = trim(text);
  double value = 0.0;
  const char* begin = t.data();
  const char* end = t.data() + t.size();
  if (!t.empty() && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (t.empty() || ec != std::errc() || ptr != end || !std::isfinite(value))
    fail(where, "expected a finite number, got '" + printableExcerpt(text) + "'");
  return value;
}

int64_t parseInt(std::string_view text, const std::string& where) {
  const std::string_view t = trim(text);
  int64_t value = 0;
  const char* begin = t.data();
  const char* end = t.data() + t.size();
  if (!t.empty() && *begin == '+') ++begin;
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  if (t.empty() || ec != std::errc() || ptr != end)
    fail(where, "expected an integer, got '" + printableExcerpt(text) + "'");
  return value;
}

glm::dvec3 parseVec3(std::string_view text, const std::string& where) {
  const auto parts = split(text, ',');
  if (parts.size() != 3) fail(where, "expected X,Y,Z, got '" + std::string(text) + "'");
  return {parseDouble(parts[0], where), parseDouble(parts[1], where), parseDouble(parts[2], where)};
}

namespace {
void parseSizeN(std::string_view text, const std::string& where, int64_t maxEach, int64_t* out,
                size_t count, const char* form) {
  const auto parts = split(text, 'x');
  if (parts.size() != count)
    fail(where, std::string("expected ") + form + ", got '" + std::string(text) + "'");
  for (size_t i = 0; i < count; ++i) {
    out[i] = parseInt(parts[i], where);
    if (out[i] < 1 || out[i] > maxEach)
      fail(where, "each size must lie in [1, " + std::to_string(maxEach) + "], got '" +
                      std::string(text) + "'");
  }
}
}  // namespace

void parseSize2(std::string_view text, const std::string& where, int64_t maxEach, int64_t& w,
                int64_t& h) {
  int64_t v[2];
  parseSizeN(text, where, maxEach, v, 2, "WxH");
  w = v[0];
  h = v[1];
}

void parseSize3(std::string_view text, const std::string& where, int64_t maxEach, int64_t& nx,
                int64_t& ny, int64_t& nz) {
  int64_t v[3];
  parseSizeN(text, where, maxEach, v, 3, "NXxNYxNZ");
  nx = v[0];
  ny = v[1];
  nz = v[2];
}

}  // namespace sw
