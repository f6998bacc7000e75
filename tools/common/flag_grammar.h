#pragma once
// The grammar of the flags several tools share (render_flags.h, volume_flags.h): the words a
// value may be, the ranges numbers must lie in, and the one error text for a bad value,
//   FLAG: expected WHAT, got 'VALUE'
// which names the flag and quotes the value as given. Every function throws sw::Error with that
// text; the tools print it as one line, "PROGRAM: FLAG: expected ..., got '...'", and exit 1
// (tools/cli_support.h). Booleans that take a value take on | off, nothing else.

#include <cstdint>
#include <glm/vec3.hpp>
#include <initializer_list>
#include <string>

namespace sw::tools {

// A range of numbers, each end open or closed; text() is "(0, 16]".
struct Interval {
  double low = 0.0, high = 0.0;
  bool lowOpen = false, highOpen = false;
  bool contains(double value) const;
  std::string text() const;
};

// "FLAG: expected WHAT, got 'VALUE'".
[[noreturn]] void badValue(const std::string& flag, const std::string& expected,
                           const std::string& value);

// A finite number in `range`; `what` says what it counts ("pixels per voxel").
double numberIn(const std::string& text, const std::string& flag, const std::string& what,
                const Interval& range);
// An integer in [low, high]; `what` as for numberIn, `note` says what a special value means
// ("0: all cores").
int64_t integerIn(const std::string& text, const std::string& flag, const std::string& what,
                  int64_t low, int64_t high, const std::string& note = "");
// on | off.
bool onOff(const std::string& text, const std::string& flag);
// One of `words`: its index in the list.
size_t oneOf(const std::string& text, const std::string& flag,
             std::initializer_list<const char*> words);
// "R,G,B", each channel in [0, 1].
glm::dvec3 colourIn01(const std::string& text, const std::string& flag);
// "X,Y,Z", each component > 0.
glm::dvec3 positiveVec3(const std::string& text, const std::string& flag);

}  // namespace sw::tools
