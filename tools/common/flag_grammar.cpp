#include "common/flag_grammar.h"

#include <cmath>

#include "core/error.h"
#include "core/parse.h"

namespace sw::tools {

namespace {

// "a or b", "a, b or c".
std::string wordList(std::initializer_list<const char*> words) {
  std::string list;
  size_t i = 0;
  for (const char* word : words) {
    if (i > 0) list += i + 1 == words.size() ? " or " : ", ";
    list += word;
    ++i;
  }
  return list;
}

// sw::parseDouble's own message says "a finite number"; the grammar says what the flag wants.
double numberOrBad(const std::string& text, const std::string& flag, const std::string& expected) {
  try {
    return parseDouble(text, flag);
  } catch (const Error&) {
    badValue(flag, expected, text);
  }
}

// Whole numbers in full ("1000000", not "1e+06"): a range is read by people.
std::string numberText(double value) {
  if (value == std::floor(value) && std::fabs(value) < 1e15)
    return std::to_string(static_cast<int64_t>(value));
  return shortestText(value);
}

}  // namespace

bool Interval::contains(double value) const {
  if (!std::isfinite(value)) return false;
  const bool aboveLow = lowOpen ? value > low : value >= low;
  const bool belowHigh = highOpen ? value < high : value <= high;
  return aboveLow && belowHigh;
}

std::string Interval::text() const {
  return std::string(lowOpen ? "(" : "[") + numberText(low) + ", " + numberText(high) +
         (highOpen ? ")" : "]");
}

void badValue(const std::string& flag, const std::string& expected, const std::string& value) {
  fail(flag, "expected " + expected + ", got '" + value + "'");
}

double numberIn(const std::string& text, const std::string& flag, const std::string& what,
                const Interval& range) {
  const std::string expected = what + " in " + range.text();
  const double value = numberOrBad(text, flag, expected);
  if (!range.contains(value)) badValue(flag, expected, text);
  return value;
}

int64_t integerIn(const std::string& text, const std::string& flag, const std::string& what,
                  int64_t low, int64_t high, const std::string& note) {
  const std::string expected = what + " in [" + std::to_string(low) + ", " + std::to_string(high) +
                               "]" + (note.empty() ? "" : " (" + note + ")");
  int64_t value = 0;
  try {
    value = parseInt(text, flag);
  } catch (const Error&) {
    badValue(flag, expected, text);
  }
  if (value < low || value > high) badValue(flag, expected, text);
  return value;
}

bool onOff(const std::string& text, const std::string& flag) {
  return oneOf(text, flag, {"on", "off"}) == 0;
}

size_t oneOf(const std::string& text, const std::string& flag,
             std::initializer_list<const char*> words) {
  size_t i = 0;
  for (const char* word : words) {
    if (text == word) return i;
    ++i;
  }
  badValue(flag, wordList(words), text);
}

glm::dvec3 colourIn01(const std::string& text, const std::string& flag) {
  const std::string expected = "R,G,B with each channel in [0, 1]";
  const auto parts = split(text, ',');
  if (parts.size() != 3) badValue(flag, expected, text);
  glm::dvec3 colour;
  for (int c = 0; c < 3; ++c) {
    colour[c] = numberOrBad(std::string(parts[static_cast<size_t>(c)]), flag, expected);
    if (!(colour[c] >= 0.0 && colour[c] <= 1.0)) badValue(flag, expected, text);
  }
  return colour;
}

glm::dvec3 positiveVec3(const std::string& text, const std::string& flag) {
  const std::string expected = "X,Y,Z with each component > 0";
  const auto parts = split(text, ',');
  if (parts.size() != 3) badValue(flag, expected, text);
  glm::dvec3 v;
  for (int c = 0; c < 3; ++c) {
    v[c] = numberOrBad(std::string(parts[static_cast<size_t>(c)]), flag, expected);
    if (!(v[c] > 0.0)) badValue(flag, expected, text);
  }
  return v;
}

}  // namespace sw::tools
