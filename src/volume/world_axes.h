#pragma once
// `--orientation header` (docs/orientation.md): the volume's samples reordered so that its
// voxel axes are the world axes the header's RAS map asks for, with
//   world +x = patient's Left, +y = Superior, +z = Anterior
// (worldFromRas below; a proper rotation, so a right-handed header stays right-handed and a
// mirrored one stays mirrored). The renderers then place the reordered volume by the
// contract's rule, voxel axes on world axes; nothing downstream knows about orientation.
//
// Only signed permutations of the axes are exact. A header whose axes are tilted from the
// nearest world axes by at most kMaxDroppedTiltDeg is placed on those axes, and the tilt it
// drops is stated in the volume's note; a larger tilt is refused (no resampling).

#include <array>
#include <string>

#include "volume/ras_from_voxel.h"
#include "volume/volume.h"

namespace sw::volume {

inline constexpr double kMaxDroppedTiltDeg = 20.0;
// Below this a tilt is rounding in the header (float32 direction cosines), not worth a note.
inline constexpr double kNegligibleTiltDeg = 1e-3;

// world = worldFromRas * ras: x = -R, y = S, z = A.
glm::dmat3 worldFromRas();

// Axis n of the reordered volume is file axis `fileAxis[n]`, running backwards where
// flip[n] (reordered index m along it is file index size - 1 - m).
struct AxisOrder {
  std::array<int, 3> fileAxis{0, 1, 2};
  std::array<bool, 3> flip{false, false, false};
  double tiltDeg = 0.0;  // largest angle between a file axis and the world axis it becomes

  bool identity() const {
    return fileAxis == std::array<int, 3>{0, 1, 2} && !flip[0] && !flip[1] && !flip[2];
  }
};

// The order that puts each file axis on the world axis it points most along. Throws
// sw::Error naming `where` when two file axes point most along one world axis, or a tilt
// exceeds kMaxDroppedTiltDeg.
AxisOrder axisOrderFromHeader(const RasFromVoxel& map, const std::string& where);

// A clause for VolumeInfo::note: which file axis became which world axis, and any tilt
// dropped (empty for the identity without tilt).
std::string axisOrderClause(const AxisOrder& order);

// "the header's axes are tilted 4.2 degrees ...; not rendered" when the order drops a tilt
// above kNegligibleTiltDeg, else empty: what the tools print as a note.
std::string droppedTiltNote(const AxisOrder& order);

Dims orderedDims(const Dims& fileDims, const AxisOrder& order);
glm::dvec3 orderedSpacing(const glm::dvec3& fileSpacing, const AxisOrder& order);

// The same RAS map in the reordered voxel indices (exactly: only signs and columns change).
RasFromVoxel orderedRasFromVoxel(const RasFromVoxel& map, const Dims& fileDims,
                                 const AxisOrder& order);

// The volume's samples in the new order (finalized, info copied, rasFromVoxel reordered).
// Allocates a second volume of the same size: callers check the budget for both.
Volume reorderAxes(const Volume& volume, const AxisOrder& order);

}  // namespace sw::volume
