#include "volume/world_axes.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/parse.h"

namespace sw::volume {

namespace {

constexpr double kPi = 3.14159265358979323846;

const char* worldAxisName(int axis) {
  static const char* const kNames[] = {"x (left)", "y (superior)", "z (anterior)"};
  return kNames[axis];
}

// Copies the samples of `from` into `to` in the new order, one reordered row (x) at a time;
// `T` is the sample type.
template <class T>
void copyReordered(const Volume& from, Volume& to, const AxisOrder& order) {
  const Dims& fileDims = from.dims();
  const Dims& dims = to.dims();
  const T* source = from.samples<T>();
  T* target = to.samples<T>();
  // File-index stride of one step along each reordered axis (negative when flipped), and the
  // file index of reordered voxel (0, 0, 0).
  const int64_t fileStride[3] = {1, fileDims.x, fileDims.x * fileDims.y};
  int64_t step[3] = {};
  int64_t start = 0;
  for (int n = 0; n < 3; ++n) {
    const int a = order.fileAxis[n];
    step[n] = order.flip[n] ? -fileStride[a] : fileStride[a];
    if (order.flip[n]) start += (fileDims[a] - 1) * fileStride[a];
  }
  for (int64_t k = 0; k < dims.z; ++k)
    for (int64_t j = 0; j < dims.y; ++j) {
      int64_t file = start + j * step[1] + k * step[2];
      T* row = target + to.index(0, j, k);
      for (int64_t i = 0; i < dims.x; ++i, file += step[0]) row[i] = source[file];
    }
}

}  // namespace

glm::dmat3 worldFromRas() {
  // Columns: where R, A and S go.
  return glm::dmat3(glm::dvec3(-1.0, 0.0, 0.0), glm::dvec3(0.0, 0.0, 1.0),
                    glm::dvec3(0.0, 1.0, 0.0));
}

AxisOrder axisOrderFromHeader(const RasFromVoxel& map, const std::string& where) {
  AxisOrder order;
  int fileAxisOf[3] = {-1, -1, -1};
  for (int a = 0; a < 3; ++a) {
    const glm::dvec3 column = worldFromRas() * map.axes[a];
    const double length =
        std::sqrt(column.x * column.x + column.y * column.y + column.z * column.z);
    if (!(length > 0.0) || !std::isfinite(length))
      fail(where, "--orientation header: voxel axis " + std::to_string(a) +
                      " has no direction in the header's transform (a zero or non-finite "
                      "column); use --orientation voxel");
    int dominant = 0;
    for (int c = 1; c < 3; ++c)
      if (std::fabs(column[c]) > std::fabs(column[dominant])) dominant = c;
    if (fileAxisOf[dominant] >= 0)
      fail(where, "--orientation header: voxel axes " + std::to_string(fileAxisOf[dominant]) +
                      " and " + std::to_string(a) + " both point most along world " +
                      worldAxisName(dominant) +
                      " (an oblique header); resample the volume onto its anatomical axes, "
                      "or use --orientation voxel");
    fileAxisOf[dominant] = a;
    order.fileAxis[dominant] = a;
    order.flip[dominant] = column[dominant] < 0.0;
    const double cosine = std::min(1.0, std::fabs(column[dominant]) / length);
    order.tiltDeg = std::max(order.tiltDeg, std::acos(cosine) * 180.0 / kPi);
  }
  if (order.tiltDeg > kMaxDroppedTiltDeg)
    fail(where, "--orientation header: the header's axes are tilted " +
                    shortestText(std::round(order.tiltDeg * 100.0) / 100.0) +
                    " degrees from the nearest anatomical axes, more than the " +
                    shortestText(kMaxDroppedTiltDeg) +
                    " degrees that are placed on them (nothing is resampled); resample the "
                    "volume onto its anatomical axes, or use --orientation voxel");
  return order;
}

std::string axisOrderClause(const AxisOrder& order) {
  if (order.identity() && order.tiltDeg <= kNegligibleTiltDeg)
    return "orientation header: the file's axes are already the world axes";
  std::string text = "orientation header: world";
  for (int n = 0; n < 3; ++n)
    text += std::string(n == 0 ? " " : ", ") + "xyz"[n] + " = " + (order.flip[n] ? "-" : "+") +
            "file " + "xyz"[order.fileAxis[n]];
  const std::string tilt = droppedTiltNote(order);
  return tilt.empty() ? text : text + "; " + tilt;
}

std::string droppedTiltNote(const AxisOrder& order) {
  if (order.tiltDeg <= kNegligibleTiltDeg) return {};
  return "the header's axes are tilted " +
         shortestText(std::round(order.tiltDeg * 1000.0) / 1000.0) +
         " degrees from the anatomical axes; the volume is placed on those axes and the tilt "
         "is not rendered (docs/orientation.md)";
}

Dims orderedDims(const Dims& fileDims, const AxisOrder& order) {
  return Dims{fileDims[order.fileAxis[0]], fileDims[order.fileAxis[1]],
              fileDims[order.fileAxis[2]]};
}

glm::dvec3 orderedSpacing(const glm::dvec3& fileSpacing, const AxisOrder& order) {
  return glm::dvec3(fileSpacing[order.fileAxis[0]], fileSpacing[order.fileAxis[1]],
                    fileSpacing[order.fileAxis[2]]);
}

RasFromVoxel orderedRasFromVoxel(const RasFromVoxel& map, const Dims& fileDims,
                                 const AxisOrder& order) {
  // file index a = m (or size - 1 - m when flipped) for reordered index m along n.
  RasFromVoxel ordered;
  ordered.originRas = map.originRas;
  for (int n = 0; n < 3; ++n) {
    const int a = order.fileAxis[n];
    ordered.axes[n] = order.flip[n] ? -map.axes[a] : map.axes[a];
    if (order.flip[n]) ordered.originRas += static_cast<double>(fileDims[a] - 1) * map.axes[a];
  }
  return ordered;
}

Volume reorderAxes(const Volume& volume, const AxisOrder& order) {
  Volume reordered(volume.type(), orderedDims(volume.dims(), order),
                   orderedSpacing(volume.spacing(), order), Volume::ForOverwrite{});
  switch (volume.type()) {
    case SampleType::kUint8:
      copyReordered<uint8_t>(volume, reordered, order);
      break;
    case SampleType::kUint16:
      copyReordered<uint16_t>(volume, reordered, order);
      break;
    case SampleType::kFloat32:
      copyReordered<float>(volume, reordered, order);
      break;
  }
  reordered.info = volume.info;
  if (volume.info.rasFromVoxel)
    reordered.info.rasFromVoxel =
        orderedRasFromVoxel(*volume.info.rasFromVoxel, volume.dims(), order);
  reordered.finalize();
  return reordered;
}

}  // namespace sw::volume
