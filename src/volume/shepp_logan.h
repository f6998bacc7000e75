#pragma once
// The 3D modified Shepp-Logan head phantom: a sum of ten uniform ellipsoids in the cube
// [-1,1]^3. Sources: L. A. Shepp and B. F. Logan, "The Fourier reconstruction of a head
// section", IEEE Trans. Nucl. Sci. NS-21 (1974) (the 2D head); the higher-contrast
// "modified" intensities of P. Toft, "The Radon Transform: Theory and Implementation", PhD
// thesis, DTU (1996), pp. 199-200; the 3D ellipsoid set (semi-axes, centres, Euler angles) as
// published with M. Schabel's phantom3d (MATLAB Central File Exchange 9416, 2005), the
// de-facto standard 3D version.
//
// Frame: phantom coordinates (x, y, z) in [-1,1]^3 are the volume's index axes (i, j, k),
// voxel 0 at -1 and voxel n-1 at +1 on each axis. The skull's long axis is y; the three
// small "nose" ellipsoids lie toward -y.

#include <glm/vec3.hpp>
#include <span>

#include "volume/volume.h"

namespace sw::volume {

struct Ellipsoid {
  double intensity;     // added to every point inside
  glm::dvec3 semiAxes;  // along the ellipsoid's own axes before rotation
  glm::dvec3 centre;
  // Z-X-Z Euler angles of the ellipsoid's rotation about its centre, in degrees:
  // worldFromEllipsoid = Rz(phiDeg) * Rx(thetaDeg) * Rz(psiDeg).
  double phiDeg, thetaDeg, psiDeg;
};

// The ten ellipsoids of the modified phantom, in the published order (outer skull first).
std::span<const Ellipsoid> modifiedSheppLoganEllipsoids();

// Sum of the intensities of the ellipsoids containing `point` (boundary included), before
// any clamping; point in phantom coordinates.
double sheppLoganDensity(const glm::dvec3& point);

// Fills a uint8 volume of any size: round(255 * clamp(density, 0, 1)) at each voxel centre
// (point sampled, as the published phantom generators do: no partial-volume averaging).
void fillSheppLogan(Volume& volume);

}  // namespace sw::volume
