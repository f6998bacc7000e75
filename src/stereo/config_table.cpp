#include "stereo/config_table.h"

#include <cmath>
#include <cstdio>
#include <utility>

#include "core/error.h"
#include "core/parse.h"
#include "stereo/tracker_recording.h"

namespace sw::stereo::detail {

const char* nodeTypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a floating-point number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date/time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

ConfigTable::ConfigTable(const toml::table& table, std::string file, std::string context,
                         LengthUnit unit, std::string keyPrefix)
    : mTable(&table),
      mFile(std::move(file)),
      mContext(std::move(context)),
      mUnit(std::move(unit)),
      mKeyPrefix(std::move(keyPrefix)) {}

int ConfigTable::line() const { return static_cast<int>(mTable->source().begin.line); }

int ConfigTable::lineOf(std::string_view key) const {
  if (const toml::node* value = mTable->get(key))
    if (value->source().begin.line > 0) return static_cast<int>(value->source().begin.line);
  return line();
}

std::string ConfigTable::where(std::string_view key) const {
  return mFile + ":" + std::to_string(lineOf(key));
}

void ConfigTable::failKey(std::string_view key, const std::string& what) const {
  const std::string prefix = mContext.empty() ? "" : mContext + ", ";
  fail(where(key), prefix + "key '" + mKeyPrefix + std::string(key) + "': " + what);
}

void ConfigTable::failTable(const std::string& what) const {
  const std::string prefix = mContext.empty() ? "" : mContext + ": ";
  fail(mFile + ":" + std::to_string(line()), prefix + what);
}

void ConfigTable::allowOnly(std::initializer_list<std::string_view> known) const {
  for (const auto& [key, value] : *mTable) {
    bool found = false;
    for (std::string_view k : known) found = found || k == key.str();
    if (found) continue;
    std::string list;
    for (std::string_view k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    const int keyLine = static_cast<int>(key.source().begin.line > 0 ? key.source().begin.line
                                                                     : value.source().begin.line);
    const std::string prefix = mContext.empty() ? "" : mContext + ", ";
    fail(mFile + ":" + std::to_string(keyLine), prefix + "unknown key '" + mKeyPrefix +
                                                    std::string(key.str()) +
                                                    "' (known here: " + list + ")");
  }
}

void ConfigTable::require(std::string_view key) const {
  if (!has(key)) failKey(key, "missing (required here)");
}

const toml::node& ConfigTable::node(std::string_view key) const {
  const toml::node* value = mTable->get(key);
  if (!value) failKey(key, "missing (required here)");
  return *value;
}

std::string ConfigTable::string(std::string_view key) const {
  const toml::node& value = node(key);
  if (!value.is_string())
    failKey(key, std::string("expected a string, got ") + nodeTypeName(value));
  return value.as_string()->get();
}

namespace {
std::optional<double> asNumber(const toml::node& value) {
  if (value.is_integer()) return static_cast<double>(value.as_integer()->get());
  if (value.is_floating_point()) return value.as_floating_point()->get();
  return std::nullopt;
}
}  // namespace

double ConfigTable::number(std::string_view key) const {
  const toml::node& value = node(key);
  const auto number = asNumber(value);
  if (!number) failKey(key, std::string("expected a number, got ") + nodeTypeName(value));
  if (!std::isfinite(*number)) failKey(key, "expected a finite number");
  return *number;
}

std::vector<double> ConfigTable::numbers(std::string_view key, size_t count,
                                         const char* form) const {
  const toml::node& value = node(key);
  const toml::array* array = value.as_array();
  if (!array) failKey(key, std::string("expected ") + form + ", got " + nodeTypeName(value));
  if (array->size() != count)
    failKey(key,
            std::string("expected ") + form + ", got an array of " + std::to_string(array->size()));
  std::vector<double> out;
  for (const toml::node& element : *array) {
    const auto number = asNumber(element);
    if (!number)
      failKey(key, std::string("expected ") + form + ", got an element that is " +
                       nodeTypeName(element));
    if (!std::isfinite(*number)) failKey(key, "every element must be finite");
    out.push_back(*number);
  }
  return out;
}

int64_t ConfigTable::integer(std::string_view key, int64_t low, int64_t high) const {
  const toml::node& value = node(key);
  if (!value.is_integer())
    failKey(key, std::string("expected an integer, got ") + nodeTypeName(value));
  const int64_t n = value.as_integer()->get();
  if (n < low || n > high)
    failKey(key,
            std::to_string(n) + " is outside " + std::to_string(low) + ".." + std::to_string(high));
  return n;
}

std::array<int64_t, 2> ConfigTable::integerPair(std::string_view key, int64_t low,
                                                int64_t high) const {
  const toml::node& value = node(key);
  const toml::array* array = value.as_array();
  const char* form = "an array of two integers [width, height]";
  if (!array) failKey(key, std::string("expected ") + form + ", got " + nodeTypeName(value));
  if (array->size() != 2 || !(*array)[0].is_integer() || !(*array)[1].is_integer())
    failKey(key, std::string("expected ") + form);
  std::array<int64_t, 2> out = {(*array)[0].as_integer()->get(), (*array)[1].as_integer()->get()};
  for (int64_t n : out)
    if (n < low || n > high)
      failKey(key, std::to_string(out[0]) + " x " + std::to_string(out[1]) + ": each must lie in " +
                       std::to_string(low) + ".." + std::to_string(high));
  return out;
}

std::string metresText(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g m", metres);
  return text;
}

double ConfigTable::length(std::string_view key, double lowM, double highM,
                           const char* what) const {
  const double m = number(key) * mUnit.metresPerUnit;
  if (!(m >= lowM && m <= highM))
    failKey(key, std::string(what) + " of " + metresText(m) + " is implausible (expected " +
                     metresText(lowM) + " to " + metresText(highM) +
                     "); are the units right? (units = \"" + mUnit.name + "\")");
  return m;
}

glm::dvec2 ConfigTable::lengthPair(std::string_view key, double lowM, double highM,
                                   const char* what) const {
  const auto v = numbers(key, 2, "an array of two numbers [width, height]");
  const glm::dvec2 m = glm::dvec2(v[0], v[1]) * mUnit.metresPerUnit;
  for (int i = 0; i < 2; ++i)
    if (!(m[i] >= lowM && m[i] <= highM))
      failKey(key, std::string(what) + " of " + metresText(m[i]) + " is implausible (expected " +
                       metresText(lowM) + " to " + metresText(highM) +
                       "); are the units right? (units = \"" + mUnit.name + "\")");
  return m;
}

glm::dvec3 ConfigTable::position(std::string_view key) const {
  const auto v = numbers(key, 3, "an array of three numbers [x, y, z]");
  const glm::dvec3 m = glm::dvec3(v[0], v[1], v[2]) * mUnit.metresPerUnit;
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(m[i]) <= kMaxCoordinate))
      failKey(key, "a coordinate of " + metresText(m[i]) + " is implausible (expected within " +
                       metresText(kMaxCoordinate) +
                       " of the room's origin); are the units right? " + "(units = \"" +
                       mUnit.name + "\")");
  return m;
}

glm::dvec3 ConfigTable::offset(std::string_view key, double maxLengthM) const {
  const auto v = numbers(key, 3, "an array of three numbers [x, y, z]");
  const glm::dvec3 m = glm::dvec3(v[0], v[1], v[2]) * mUnit.metresPerUnit;
  const double l = std::sqrt(m.x * m.x + m.y * m.y + m.z * m.z);
  if (!(l <= maxLengthM))
    failKey(key, "an offset of " + metresText(l) + " is implausible (expected at most " +
                     metresText(maxLengthM) + "); are the units right? (units = \"" + mUnit.name +
                     "\")");
  return m;
}

glm::dquat ConfigTable::quaternion(std::string_view key) const {
  const auto v = numbers(key, 4, "a unit quaternion [w, x, y, z]");
  const glm::dquat q(v[0], v[1], v[2], v[3]);
  const double l = glm::length(q);
  if (!(std::abs(l - 1.0) <= kUnitQuaternionTolerance))
    failKey(key, "the quaternion [w, x, y, z] has length " + shortestText(l) +
                     "; a unit quaternion (length 1 within 1e-3) is required");
  return q / l;
}

double ConfigTable::angleDeg(std::string_view key) const { return number(key); }

ConfigTable ConfigTable::subtable(std::string_view key) const {
  const toml::node& value = node(key);
  const toml::table* table = value.as_table();
  if (!table) failKey(key, std::string("expected a table, got ") + nodeTypeName(value));
  return ConfigTable(*table, mFile, mContext, mUnit, mKeyPrefix + std::string(key) + ".");
}

std::vector<ConfigTable> ConfigTable::tableArray(std::string_view key,
                                                 const std::string& elementContext) const {
  std::vector<ConfigTable> out;
  if (!has(key)) return out;
  const toml::node& value = node(key);
  const toml::array* array = value.as_array();
  if (!array || !array->is_array_of_tables())
    failKey(key, std::string("expected an array of tables [[") + std::string(key) + "]], got " +
                     nodeTypeName(value));
  int index = 0;
  for (const toml::node& element : *array)
    out.emplace_back(*element.as_table(), mFile, elementContext + " #" + std::to_string(++index),
                     mUnit);
  return out;
}

}  // namespace sw::stereo::detail
