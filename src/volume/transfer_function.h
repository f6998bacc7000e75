#pragma once
// Transfer functions as docs/rendering-contract.md defines them: piecewise-linear RGBA over the
// normalised scalar v in [0, 1], given as control points v:r:g:b:a (inline comma list, a file with
// one point per line and # comments, or "ramp"). Colour is not premultiplied; a is the opacity of
// a one-voxel segment d0 = min(s)/m. Below the first control point and above the last the end
// values hold (as VTK's piecewise functions clamp). Two points at the same v make a step: v
// below it takes the left point, v at or above it the right one.

#include <glm/vec4.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace sw::volume {

struct TfPoint {
  double v, r, g, b, a;
};

class TransferFunction {
 public:
  // "ramp" or "v:r:g:b:a,..."; `where` names the source in errors (a flag or file:line).
  static TransferFunction parse(std::string_view spec, const std::string& where = "--tf");
  static TransferFunction fromFile(const std::string& path);
  static TransferFunction ramp();
  explicit TransferFunction(std::vector<TfPoint> points, const std::string& where = "--tf");

  // Exact piecewise-linear evaluation in double; v is clamped to [0, 1]. NaN gives (0,0,0,0).
  glm::dvec4 evaluate(double v) const;

  // The function sampled at entries v_i = i / (count - 1): with count = 65536 every uint16
  // value (and with 256 every uint8 value) lands exactly on an entry.
  std::vector<glm::vec4> sampleTable(size_t count) const;

  bool fullyTransparent() const;
  const std::vector<TfPoint>& points() const { return mPoints; }
  std::string text() const;  // canonical inline form, for logs and stats

 private:
  std::vector<TfPoint> mPoints;
};

}  // namespace sw::volume
