#pragma once
// The "engine" synthetic volume: a CT-like cast machine part that stands in for the GE engine
// block CT (256x256x110, 8-bit) of the volume rendering literature (Lacroute & Levoy 1994;
// Schulze & Lang's parallel perspective shear-warp). It is not that data set, only its kind:
// a cast block with rounded edges on a wider base flange, cooling ribs on top, four blind
// cylinder bores from the top, two long bores through the block with denser steel shafts in
// them (sticking out through end bosses), and a row of small bolt holes along each long edge
// of the flange. About 57% of the bounding box is air (56.7% of the default size).
//
// Frame: the part is defined in "engine units", the voxels of the default 256x256x110 size,
// with the origin at the centre of the volume; any other size samples the same part stretched
// to fill its box (engine:128x128x55, the paper's small engine, is the same part at half the
// resolution). Every voxel holds material density times the fraction of the voxel the
// material covers (a linear ramp of the analytic signed distance over one voxel width along
// the surface normal), so edges are anti-aliased like a real CT.

#include "volume/volume.h"

namespace sw::volume {

// Nominal uint8 densities. The cast metal varies smoothly by about +-11 around its level and
// the steel by +-6, as a real casting's density and a CT's beam hardening do; air is exactly 0.
inline constexpr double kEngineCastDensity = 166.0;
inline constexpr double kEngineSteelDensity = 242.0;

// Fills a uint8 volume of any size with the engine. The part is mirror-symmetric in x and the
// sampling is too: voxel (i, j, k) equals voxel (nx - 1 - i, j, k) exactly. skipSaturatedRuns
// fills runs of voxels that lie wholly in air or in one material without evaluating the
// distance field at each; the result is identical either way (false is the test's oracle).
void fillEngine(Volume& volume, bool skipSaturatedRuns = true);

}  // namespace sw::volume
