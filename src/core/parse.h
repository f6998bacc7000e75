#pragma once
// Strict parsing of the small textual values flags and headers carry. Every function throws
// sw::Error naming `where` (a flag or file:line) and the offending text; none accepts
// trailing garbage, and numbers must be finite.

#include <cstdint>
#include <glm/vec3.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace sw {

double parseDouble(std::string_view text, const std::string& where);
int64_t parseInt(std::string_view text, const std::string& where);
// "X,Y,Z"
glm::dvec3 parseVec3(std::string_view text, const std::string& where);
// "WxH", both in [1, maxEach]
void parseSize2(std::string_view text, const std::string& where, int64_t maxEach, int64_t& w,
                int64_t& h);
// "NXxNYxNZ", each in [1, maxEach]
void parseSize3(std::string_view text, const std::string& where, int64_t maxEach, int64_t& nx,
                int64_t& ny, int64_t& nz);

std::vector<std::string_view> split(std::string_view text, char separator);

// The shortest decimal text that parses back to exactly `value` (for headers and logs).
std::string shortestText(double value);
std::string_view trim(std::string_view text);

}  // namespace sw
