#include "volume/ras_from_voxel.h"

#include <algorithm>
#include <cmath>
#include <glm/matrix.hpp>

#include "core/parse.h"

namespace sw::volume {

RasFromVoxel rasFromLps(const glm::dmat3& axesLps, const glm::dvec3& originLps) {
  // RAS = diag(-1, -1, 1) * LPS, for the axes' columns and the origin alike.
  RasFromVoxel map;
  for (int a = 0; a < 3; ++a) map.axes[a] = glm::dvec3(-axesLps[a].x, -axesLps[a].y, axesLps[a].z);
  map.originRas = glm::dvec3(-originLps.x, -originLps.y, originLps.z);
  return map;
}

RasFromVoxel niftiQuaternionForm(const glm::dvec3& bcd, const glm::dvec3& qoffset,
                                 const glm::dvec3& pixdim, double qfac) {
  const double b = bcd.x, c = bcd.y, d = bcd.z;
  // nifti1.h: a = sqrt(1 - b^2 - c^2 - d^2), a 180-degree rotation (a = 0) when that is < 0
  // by rounding; the quaternion is then renormalised as nifti1_io.c does.
  double a = 1.0 - (b * b + c * c + d * d);
  double bb = b, cc = c, dd = d;
  if (a < 1e-7) {
    const double norm = std::sqrt(b * b + c * c + d * d);
    a = 0.0;
    bb = b / norm;
    cc = c / norm;
    dd = d / norm;
  } else {
    a = std::sqrt(a);
  }
  // Rows of the rotation as nifti1.h writes R; glm stores columns.
  const glm::dmat3 rotation = glm::transpose(glm::dmat3(
      a * a + bb * bb - cc * cc - dd * dd, 2 * (bb * cc - a * dd), 2 * (bb * dd + a * cc),
      2 * (bb * cc + a * dd), a * a + cc * cc - bb * bb - dd * dd, 2 * (cc * dd - a * bb),
      2 * (bb * dd - a * cc), 2 * (cc * dd + a * bb), a * a + dd * dd - cc * cc - bb * bb));
  RasFromVoxel map;
  const double scale[3] = {pixdim.x, pixdim.y, (qfac < 0.0 ? -1.0 : 1.0) * pixdim.z};
  for (int axis = 0; axis < 3; ++axis) map.axes[axis] = rotation[axis] * scale[axis];
  map.originRas = qoffset;
  return map;
}

std::string axisCodes(const RasFromVoxel& map) {
  std::string codes;
  for (int axis = 0; axis < 3; ++axis) {
    const glm::dvec3& column = map.axes[axis];
    int dominant = 0;
    for (int c = 1; c < 3; ++c)
      if (std::fabs(column[c]) > std::fabs(column[dominant])) dominant = c;
    static const char kPositive[] = "RAS", kNegative[] = "LPI";
    codes += column[dominant] >= 0.0 ? kPositive[dominant] : kNegative[dominant];
  }
  return codes;
}

std::string rasFromVoxelText(const RasFromVoxel& map) {
  const auto vec = [](const glm::dvec3& v) {
    // + 0.0 turns a negated zero (-0, from LPS or a flip) into 0.
    return "(" + shortestText(v.x + 0.0) + ", " + shortestText(v.y + 0.0) + ", " +
           shortestText(v.z + 0.0) + ")";
  };
  std::string text = "x " + vec(map.axes[0]) + " mm, y " + vec(map.axes[1]) + " mm, z " +
                     vec(map.axes[2]) + " mm, origin " + vec(map.originRas) + " mm, " +
                     axisCodes(map);
  if (glm::determinant(map.axes) < 0.0) text += ", mirrored (left-handed)";
  return text;
}

}  // namespace sw::volume
