#pragma once
// Where a file header puts its voxel grid in patient space, as one affine map in RAS
// millimetres (x towards the patient's Right, y Anterior, z Superior; docs/orientation.md):
//   pointRas = axes * index + originRas
// index (i, j, k) being the voxel's centre in voxel-index space (voxel (0, 0, 0) at 0, 0, 0).
// Column a of `axes` is the step in RAS mm along voxel axis a: direction times spacing. A
// header in LPS (DICOM, ITK's MetaImage, NRRD left-posterior-superior) is converted by
// negating its x and y rows. det(axes) < 0 is a mirrored (left-handed) grid, which is
// kept as it is: the reorientation (world_axes.h) flips samples, never the sign of the map.

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <string>

namespace sw::volume {

struct RasFromVoxel {
  glm::dmat3 axes{1.0};
  glm::dvec3 originRas{0.0};

  glm::dvec3 pointRas(const glm::dvec3& index) const { return axes * index + originRas; }
  bool operator==(const RasFromVoxel&) const = default;
};

// From an LPS header's axes (columns, mm per voxel step) and origin (LPS mm).
RasFromVoxel rasFromLps(const glm::dmat3& axesLps, const glm::dvec3& originLps);

// NIfTI-1's quaternion form ("method 2" of nifti1.h): the rotation of the unit quaternion
// (a, b, c, d), a = sqrt(1 - b^2 - c^2 - d^2), times diag(pixdim1, pixdim2, qfac * pixdim3),
// the origin qoffset. NIfTI's x, y, z are RAS already.
RasFromVoxel niftiQuaternionForm(const glm::dvec3& bcd, const glm::dvec3& qoffset,
                                 const glm::dvec3& pixdim, double qfac);

// "R", "A", "S" or "L", "P", "I" for the direction each voxel axis points most towards, the
// three together ("RAS", "LPS", "LAS"): nibabel's axis codes, shown by sw-volume info.
std::string axisCodes(const RasFromVoxel& map);

// "x (-2, 0, 0) mm, y (0, 2, 0) mm, z (0, 0, 2) mm, origin (90, -126, -72) mm, LAS, mirrored"
std::string rasFromVoxelText(const RasFromVoxel& map);

}  // namespace sw::volume
