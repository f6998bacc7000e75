#pragma once
// One principal axis's view of a volume for shear-warp compositing (Lacroute & Levoy 1994,
// section 4): the samples copied in permuted order (slice k, row j, i fastest) as 16-bit
// transfer-function table indices (TfTable::indexOf), and for every cell row (voxel rows j and j +
// 1 of slice k) the runs of cells that can contribute. A cell is skipped when the transfer function
// is fully transparent over the whole range of its four corner values: bilinear interpolation
// inside the cell never leaves that range, so skipping it changes nothing (post-classification is
// kept exact). Cells touching a NaN voxel are skipped too: a sample touching NaN is
// transparent (docs/rendering-contract.md).
//
// Built only for the axes that views use (ShearWarpRenderer::prepare, lazily per principal
// axis), and again when the transfer function changes (ShearWarpRenderer::setTransferFunction).

#include <cstdint>
#include <glm/vec3.hpp>
#include <vector>

#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::compositor {

// Transfer-function table shared by every axis: `size` entries over v in [0, 1] (entry i is
// v = i / (size - 1); indexOf rounds v (size - 1)) and one more, the transparent NaN entry, at
// index size: size + 1 entries in all, every index a uint16. The resolution follows the data
// (docs/shear-warp.md, "Table sizes"). A uint16 or float volume gets
// kFullTableSize = 65535 entries, 65536 with the NaN entry (all that 16-bit indices address):
// uint16 value x goes to entry round(x 65534 / 65535), its own for every x except 32767 and
// 32768, which share entry 32767, and an interpolated value is rounded by at most
// 1 / (2 * 65534) = 7.6e-6. A uint8 volume gets 255 * 16 + 1 = 4081 entries, so every stored
// value is an exact entry (16 x) and an interpolated value is rounded to 1/16 of a data step:
// |dv| <= 1 / (2 * 4080) = 1.2e-4, which moves a sample's colour and opacity by at most that
// times the TF's slope. The 4082 entries of 16 bytes (64 KiB) stay in the second-level cache
// where the 65536 (1 MiB) missed it on every sample.
inline constexpr int kFullTableSize = 65535;
// How far (per channel, colours in [0, 1]) an entry may lie from a multiple of the tint and
// still count as one hue: a few float roundings of a TF built as multiples of one colour.
inline constexpr float kHueTolerance = 1e-6f;
inline constexpr int kByteSubsteps = 16;
int tableSizeFor(volume::SampleType type);

struct TfEntry {
  float red, green, blue;  // not premultiplied
  float logTransparency;   // ln(1 - a) per one-voxel segment (-inf for a = 1)
};

struct TfTable {
  // One 16-byte entry per index, so a classification touches one cache line.
  std::vector<TfEntry> entries;
  std::vector<uint32_t> opaquePrefix;  // count of entries with a > 0 among [0, i)
  int size = 0;                        // entries over v in [0, 1]
  bool grey = true;                    // red == green == blue in every entry
  // One hue (docs/performance.md, "the luminance path"): every entry's colour is a multiple
  // of `tint` to within kHueTolerance per channel, tint's largest channel `hueChannel` being
  // exactly 1, so an entry's intensity is its colour in that channel. A grey table has tint
  // (1, 1, 1) and hue channel 0, exactly; a table whose colours are all black is grey.
  bool oneHue = true;
  glm::vec3 tint{1.0f};
  int hueChannel = 0;
  // Unique to this table among every table the process makes (never 0): what a cache of
  // values derived from the table is keyed on, since a new table may reuse an old address.
  uint64_t generation = 0;
  TfTable(const volume::TransferFunction& tf, int size);
  uint16_t nanIndex() const { return static_cast<uint16_t>(size); }
  // Entry of a normalised value v: round(clamp(v, 0, 1) (size - 1)); NaN -> nanIndex().
  uint16_t indexOf(double v) const;
  bool anyVisible(uint16_t lo, uint16_t hi) const {
    return opaquePrefix[hi + 1u] > opaquePrefix[lo];
  }
  size_t memoryBytes() const;
};

// Samples readable past the last one (zeros), so that the span kernel's corner loads (2 x 16
// samples from any sample, span_kernel.h's kSpanMaxLanes) stay inside the allocation.
inline constexpr size_t kRowReadPadding = 32;

struct CellRun {
  uint32_t begin, end;  // cells [begin, end) of the row are not transparent
};

// Which cells the runs keep. kCell: a cell is kept where the TF is visible somewhere in the
// range of its four corners (one sample per slice, post-classification). kSlab, for
// pre-integration (pre_integration.h): the slab a pixel composites at slice k runs from its
// sample in the previous slice (k - 1 or k + 1, by the view's direction) to its sample in k,
// and a ray moves at most one cell per slice inside its pyramid, so a cell is kept where the
// TF is visible anywhere in the range of its corners and of the 3 x 3 cells around it in both
// neighbouring slices: every slab that can be visible is visited, and skipping stays exact.
enum class RunCriterion { kCell, kSlab };

class ClassifiedVolume {
 public:
  ClassifiedVolume(const volume::Volume& volume, const TfTable& table, int axis,
                   RunCriterion criterion = RunCriterion::kCell);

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
  // What memoryBytes() can be for a volume of `dims` classified for `axis`, from the sizes
  // alone, so that a memory budget can count it before classifying (frame_memory.h). The
  // samples and the row starts are exact; the runs are counted at their most, one run in
  // every second cell of a row (a run needs a transparent cell after it), which a volume
  // alternating two transparent values across a visible one reaches: an upper bound that
  // classified_volume_test compares with memoryBytes(). Dims must be positive; the product
  // saturates at 2^64 - 1 instead of wrapping.
  static uint64_t memoryBound(const volume::Dims& dims, int axis);

 private:
  int64_t cellRow(int64_t k, int64_t j) const { return k * mCellRows + j; }
  void appendRuns(const uint8_t* visible, int64_t cells);

  int mAxis;
  int64_t mNi, mNj, mNk, mCellRows;
  std::vector<uint16_t> mSamples;
  std::vector<CellRun> mRuns;
  std::vector<uint64_t> mRowStart;
};

}  // namespace sw::compositor
