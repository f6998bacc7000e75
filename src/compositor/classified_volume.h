#pragma once
// One principal axis's view of a volume for shear-warp compositing (Lacroute & Levoy 1994,
// section 4): the samples copied in permuted order (slice k, row j, i fastest) as 16-bit
// transfer-function indices, and for every cell row (voxel rows j and j + 1 of slice k) the
// runs of cells that can contribute. A cell is skipped when the transfer function is fully
// transparent over the whole range of its four corner values: bilinear interpolation inside
// the cell never leaves that range, so skipping it changes nothing (post-classification is
// kept exact). Cells touching a NaN voxel are skipped too: a sample touching NaN is
// transparent (docs/contract-conventions.md).
//
// Built only for the axes that views use (see ClassifiedVolumeCache), and again when the
// transfer function changes.

#include <cstdint>
#include <vector>

#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::compositor {

// Transfer-function table shared by every axis: 65536 entries over v in [0, 1], so every
// uint16 value has its own entry; NaN samples get the extra index kNanIndex.
inline constexpr uint16_t kNanIndex = 65535;
inline constexpr int kTableSize = 65535;  // entries 0 .. 65534 cover v = 0 .. 1

struct TfEntry {
  float red, green, blue;  // not premultiplied
  float logTransparency;   // ln(1 - a) per one-voxel segment (-inf for a = 1)
};

struct TfTable {
  // One 16-byte entry per index, so a classification touches one cache line.
  std::vector<TfEntry> entries;
  std::vector<uint32_t> opaquePrefix;  // count of entries with a > 0 among [0, i)
  explicit TfTable(const volume::TransferFunction& tf);
  bool anyVisible(uint16_t lo, uint16_t hi) const {
    return opaquePrefix[hi + 1u] > opaquePrefix[lo];
  }
};

struct CellRun {
  uint32_t begin, end;  // cells [begin, end) of the row are not transparent
};

class ClassifiedVolume {
 public:
  ClassifiedVolume(const volume::Volume& volume, const TfTable& table, int axis);

  int axis() const { return mAxis; }
  int64_t ni() const { return mNi; }
  int64_t nj() const { return mNj; }
  int64_t nk() const { return mNk; }
  // Sample (i, j) of slice k in un-reversed permuted order (k = x_axis).
  const uint16_t* row(int64_t k, int64_t j) const { return mSamples.data() + (k * mNj + j) * mNi; }
  // Runs of cell row j (between voxel rows j and j + 1; j = 0 when nj == 1) of slice k.
  const CellRun* runsBegin(int64_t k, int64_t j) const {
    return mRuns.data() + mRowStart[cellRow(k, j)];
  }
  const CellRun* runsEnd(int64_t k, int64_t j) const {
    return mRuns.data() + mRowStart[cellRow(k, j) + 1];
  }

  size_t memoryBytes() const;
  int64_t visibleCells() const { return mVisibleCells; }
  int64_t totalCells() const { return mTotalCells; }

 private:
  int64_t cellRow(int64_t k, int64_t j) const { return k * mCellRows + j; }

  int mAxis;
  int64_t mNi, mNj, mNk, mCellRows;
  std::vector<uint16_t> mSamples;
  std::vector<CellRun> mRuns;
  std::vector<uint64_t> mRowStart;
  int64_t mVisibleCells = 0;
  int64_t mTotalCells = 0;
};

// TF index of a normalised value v in [0, 1] (NaN -> kNanIndex).
uint16_t tfIndex(double v);

}  // namespace sw::compositor
