#pragma once
// How the slices of a DICOM series stack into a volume (docs/dicom.md, "Slice order and
// spacing"): the slice normal is row direction x column direction (the two halves of Image
// Orientation (Patient)), slices are ordered by their Image Position (Patient) projected on
// it, ascending, never by file name or Instance Number, and the slice spacing is the common
// distance between consecutive positions. A series whose gaps are not all equal (within
// kSliceGapTolerance) is refused: a gap that is a whole multiple of the others as a missing
// slice, any other as uneven spacing, a zero gap as a duplicate, and a step that leaves the
// normal as a sheared (gantry-tilted) stack. Every message names the files concerned.

#include <glm/vec3.hpp>
#include <string>
#include <vector>

namespace sw::volume {

// Relative: a gap may differ from the spacing by this fraction of it, or by 1 micrometre
// (positions are decimal strings of at most 16 characters, so rounding stays far below both).
inline constexpr double kSliceGapTolerance = 0.01;

struct SliceStack {
  std::vector<size_t> order;  // indices into the positions, first slice first
  double spacing = 0.0;       // mm between consecutive slices; 0 for a single slice
};

// positions[i] is slice i's Image Position (Patient) in mm, paths[i] its file; normal a unit
// vector. Throws sw::Error naming `where` and the files.
SliceStack stackSlices(const std::vector<glm::dvec3>& positions,
                       const std::vector<std::string>& paths, const glm::dvec3& normal,
                       const std::string& where);

}  // namespace sw::volume
