#pragma once
// Internal to sw_stereo (it includes toml++, which no public header does): typed, checked
// access to one TOML table of a display configuration. Every failure throws sw::Error as
//   "<file>:<line>: <context>, key '<key>': <what>"
// with the line of the key's value, or of the table itself when the key is missing. Lengths
// are scaled by the file's unit and checked against a plausible range in metres, so a file
// written in millimetres without `units = "mm"` fails on its first length.

#include <toml++/toml.h>

#include <array>
#include <cstdint>
#include <glm/gtc/quaternion.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sw::stereo::detail {

struct LengthUnit {
  double metresPerUnit = 1.0;
  std::string name = "m";
};

// Plausible ranges, metres.
inline constexpr double kMaxCoordinate = 1000.0;

class ConfigTable {
 public:
  ConfigTable(const toml::table& table, std::string file, std::string context, LengthUnit unit,
              std::string keyPrefix = "");

  const toml::table& raw() const { return *mTable; }
  const std::string& context() const { return mContext; }
  int line() const;
  int lineOf(std::string_view key) const;
  std::string where(std::string_view key) const;

  [[noreturn]] void failKey(std::string_view key, const std::string& what) const;
  [[noreturn]] void failTable(const std::string& what) const;

  bool has(std::string_view key) const { return mTable->contains(key); }
  // Fails on the first key not in `known`, listing the known ones.
  void allowOnly(std::initializer_list<std::string_view> known) const;
  void require(std::string_view key) const;

  std::string string(std::string_view key) const;
  double number(std::string_view key) const;
  int64_t integer(std::string_view key, int64_t low, int64_t high) const;
  std::array<int64_t, 2> integerPair(std::string_view key, int64_t low, int64_t high) const;
  // A length in the file's unit, returned in metres, checked against [lowM, highM].
  double length(std::string_view key, double lowM, double highM, const char* what) const;
  glm::dvec2 lengthPair(std::string_view key, double lowM, double highM, const char* what) const;
  // A point (each coordinate within +-kMaxCoordinate) or an offset (length <= maxLengthM).
  glm::dvec3 position(std::string_view key) const;
  glm::dvec3 offset(std::string_view key, double maxLengthM) const;
  // [w, x, y, z], length 1 within 1e-3 (renormalised).
  glm::dquat quaternion(std::string_view key) const;
  // Angles in degrees, finite.
  double angleDeg(std::string_view key) const;

  ConfigTable subtable(std::string_view key) const;
  // An array of tables ([[name]]); empty when the key is absent.
  std::vector<ConfigTable> tableArray(std::string_view key,
                                      const std::string& elementContext) const;
  // For a table read from an array, to name it once its name is known.
  void setContext(std::string context) { mContext = std::move(context); }

  const LengthUnit& unit() const { return mUnit; }
  const std::string& file() const { return mFile; }

 private:
  const toml::node& node(std::string_view key) const;
  std::vector<double> numbers(std::string_view key, size_t count, const char* form) const;

  const toml::table* mTable;
  std::string mFile;
  std::string mContext;
  LengthUnit mUnit;
  std::string mKeyPrefix;
};

// A length for messages: "0.005 m" (6 significant digits, so 0.3 - 0.295 prints as 0.005).
std::string metresText(double metres);

// "a string", "an integer", ... for messages.
const char* nodeTypeName(const toml::node& node);

}  // namespace sw::stereo::detail
