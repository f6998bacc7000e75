#include "compositor/classified_volume.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>

#include "core/check.h"

namespace sw::compositor {

int tableSizeFor(volume::SampleType type) {
  return type == volume::SampleType::kUint8 ? 255 * kByteSubsteps + 1 : kFullTableSize;
}

uint16_t TfTable::indexOf(double v) const {
  if (std::isnan(v)) return nanIndex();
  return static_cast<uint16_t>(std::lround(std::clamp(v, 0.0, 1.0) * (size - 1)));
}

TfTable::TfTable(const volume::TransferFunction& tf, int tableSize)
    : entries(static_cast<size_t>(tableSize) + 1),
      opaquePrefix(static_cast<size_t>(tableSize) + 2),
      size(tableSize) {
  SW_CHECK(tableSize >= 2 && tableSize <= kFullTableSize);
  static std::atomic<uint64_t> tablesMade{0};
  generation = ++tablesMade;
  for (int i = 0; i < size; ++i) {
    const glm::dvec4 c = tf.evaluate(static_cast<double>(i) / (size - 1));
    entries[static_cast<size_t>(i)] = {static_cast<float>(c.r), static_cast<float>(c.g),
                                       static_cast<float>(c.b),
                                       c.a >= 1.0 ? -std::numeric_limits<float>::infinity()
                                                  : static_cast<float>(std::log1p(-c.a))};
    grey = grey && c.r == c.g && c.r == c.b;
    opaquePrefix[static_cast<size_t>(i) + 1] =
        opaquePrefix[static_cast<size_t>(i)] + (c.a > 0.0 ? 1u : 0u);
  }
  // The hue: the brightest entry's colour over its largest channel (which divides to exactly
  // 1); every other entry must be a multiple of it.
  const auto brightest = std::max_element(
      entries.begin(), entries.begin() + size, [](const TfEntry& a, const TfEntry& b) {
        return std::max({a.red, a.green, a.blue}) < std::max({b.red, b.green, b.blue});
      });
  const float peak = std::max({brightest->red, brightest->green, brightest->blue});
  if (peak > 0.0f && !grey) {
    hueChannel = brightest->red == peak ? 0 : brightest->green == peak ? 1 : 2;
    tint = glm::vec3(brightest->red, brightest->green, brightest->blue) / peak;
    tint[hueChannel] = 1.0f;
    for (int i = 0; i < size && oneHue; ++i) {
      const TfEntry& e = entries[static_cast<size_t>(i)];
      const float s = hueChannel == 0 ? e.red : hueChannel == 1 ? e.green : e.blue;
      oneHue = std::abs(e.red - s * tint.r) <= kHueTolerance &&
               std::abs(e.green - s * tint.g) <= kHueTolerance &&
               std::abs(e.blue - s * tint.b) <= kHueTolerance;
    }
    if (!oneHue) {
      tint = glm::vec3(1.0f);
      hueChannel = 0;
    }
  }
  // The NaN entry is transparent, so anyVisible() over a range reaching it says "yes" only
  // through real entries; cells touching NaN are excluded separately.
  entries[static_cast<size_t>(size)] = {0.0f, 0.0f, 0.0f, 0.0f};
  opaquePrefix[static_cast<size_t>(size) + 1] = opaquePrefix[static_cast<size_t>(size)];
}

namespace {

// Table index of every stored value: integer samples through a value-to-index map built once
// per axis (256 or 65536 values, one per stored value; not the TF table, which has
// table.size + 1 entries), float samples through the volume's min/max normalisation.
template <class T>
void permute(const volume::Volume& volume, const TfTable& table, int axis,
             std::vector<uint16_t>& out) {
  const T* data = volume.samples<T>();
  const volume::Dims& d = volume.dims();
  const int ai = (axis + 1) % 3, aj = (axis + 2) % 3;
  const int64_t ni = d[ai], nj = d[aj], nk = d[axis];
  const int64_t stride[3] = {1, d.x, d.x * d.y};
  std::vector<uint16_t> map;
  if constexpr (!std::is_same_v<T, float>) {
    const size_t values = size_t{1} << (8 * sizeof(T));
    map.resize(values);
    for (size_t x = 0; x < values; ++x)
      map[x] = table.indexOf(static_cast<double>(x) / static_cast<double>(values - 1));
  }
  // kRowReadPadding zeros after the last sample: the SIMD kernel loads up to 32 samples at a
  // time from wherever a run starts (span_kernel.h).
  out.assign(static_cast<size_t>(ni * nj * nk) + kRowReadPadding, 0);
  size_t o = 0;
  for (int64_t k = 0; k < nk; ++k) {
    for (int64_t j = 0; j < nj; ++j) {
      const int64_t rowStart = j * stride[aj] + k * stride[axis];
      for (int64_t i = 0; i < ni; ++i) {
        const int64_t linear = rowStart + i * stride[ai];
        if constexpr (std::is_same_v<T, float>) {
          out[o++] = table.indexOf(volume.normalized(linear));
        } else {
          out[o++] = map[data[linear]];
        }
      }
    }
  }
}

}  // namespace

namespace {

// Index range of cells, over the corners that are not NaN; lo > hi: none.
struct CellRange {
  uint16_t lo = UINT16_MAX, hi = 0;
  bool nan = false;
  void add(uint16_t v, uint16_t nanIndex) {
    if (v == nanIndex) {
      nan = true;
      return;
    }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add(const CellRange& o) {
    lo = std::min(lo, o.lo);
    hi = std::max(hi, o.hi);
  }
};

// Each cell's range becomes the union over the cells within ri along i and rj along j: a
// running union along rows, then along columns (radius r costs 2 r + 1 unions a cell).
void dilate(std::vector<CellRange>& cells, int64_t width, int64_t height, int64_t ri, int64_t rj) {
  std::vector<CellRange> pass(cells.size());
  for (int64_t j = 0; j < height; ++j)
    for (int64_t i = 0; i < width; ++i) {
      CellRange& out = pass[static_cast<size_t>(j * width + i)];
      out = CellRange{};
      for (int64_t d = std::max<int64_t>(0, i - ri); d <= std::min(width - 1, i + ri); ++d)
        out.add(cells[static_cast<size_t>(j * width + d)]);
    }
  for (int64_t j = 0; j < height; ++j)
    for (int64_t i = 0; i < width; ++i) {
      CellRange& out = cells[static_cast<size_t>(j * width + i)];
      out = CellRange{};
      for (int64_t d = std::max<int64_t>(0, j - rj); d <= std::min(height - 1, j + rj); ++d)
        out.add(pass[static_cast<size_t>(d * width + i)]);
    }
}

// The cell ranges of a classified volume's slices, each slice's computed once while the
// runs are built slice after slice (the slab criterion reads three neighbouring slices).
class SliceRanges {
 public:
  SliceRanges(const ClassifiedVolume& volume, uint16_t nanIndex, const glm::dvec3& spacing,
              RunCriterion criterion)
      : mVolume(volume),
        mCriterion(criterion),
        mNanIndex(nanIndex),
        mCellsI(std::max<int64_t>(1, volume.ni() - 1)),
        mCellRows(std::max<int64_t>(1, volume.nj() - 1)) {
    // Between slice k and a neighbour a ray inside its pyramid moves at most s_k / s_i voxels
    // along i (its physical slope is at most 1) and s_k / s_j along j, so its samples there
    // lie in the cells within those radii of its cell.
    const int axis = volume.axis();
    mRadiusI = static_cast<int64_t>(std::ceil(spacing[axis] / spacing[(axis + 1) % 3]));
    mRadiusJ = static_cast<int64_t>(std::ceil(spacing[axis] / spacing[(axis + 2) % 3]));
  }

  // One flag per cell of slice k, rows after rows (RunCriterion).
  void visibleCells(const TfTable& table, int64_t k, std::vector<uint8_t>& visible) {
    // Slab criterion: this slice and both neighbours, within the radii; their NaN corners do
    // not hide this cell (such samples count as outside the volume, transparent).
    std::array<const std::vector<CellRange>*, 3> widen{};
    if (mCriterion == RunCriterion::kSlab)
      for (int64_t n = 0; n < 3; ++n)
        if (k - 1 + n >= 0 && k - 1 + n < mVolume.nk())
          widen[static_cast<size_t>(n)] = &slot(k - 1 + n).dilated;
    const Slot& own = slot(k);
    visible.resize(own.raw.size());
    for (size_t c = 0; c < own.raw.size(); ++c) {
      CellRange range = own.raw[c];
      for (const std::vector<CellRange>* w : widen)
        if (w != nullptr) range.add((*w)[c]);
      visible[c] = !range.nan && range.lo <= range.hi && table.anyVisible(range.lo, range.hi);
    }
  }

 private:
  struct Slot {
    int64_t slice = -1;
    std::vector<CellRange> raw, dilated;
  };

  const Slot& slot(int64_t k) {
    Slot& s = mSlots[static_cast<size_t>(k % 3)];
    if (s.slice == k) return s;
    s.slice = k;
    const int64_t di = mVolume.ni() > 1 ? 1 : 0;
    const int64_t dj = mVolume.nj() > 1 ? mVolume.ni() : 0;
    s.raw.assign(static_cast<size_t>(mCellsI * mCellRows), CellRange{});
    for (int64_t j = 0; j < mCellRows; ++j) {
      const uint16_t* r = mVolume.row(k, j);
      for (int64_t i = 0; i < mCellsI; ++i) {
        CellRange& c = s.raw[static_cast<size_t>(j * mCellsI + i)];
        for (const uint16_t v : {r[i], r[i + di], r[i + dj], r[i + di + dj]}) c.add(v, mNanIndex);
      }
    }
    if (mCriterion == RunCriterion::kSlab) {
      s.dilated = s.raw;
      dilate(s.dilated, mCellsI, mCellRows, mRadiusI, mRadiusJ);
    }
    return s;
  }

  const ClassifiedVolume& mVolume;
  RunCriterion mCriterion;
  uint16_t mNanIndex;
  int64_t mCellsI, mCellRows, mRadiusI = 1, mRadiusJ = 1;
  std::array<Slot, 3> mSlots;
};

}  // namespace

ClassifiedVolume::ClassifiedVolume(const volume::Volume& volume, const TfTable& table, int axis,
                                   RunCriterion criterion)
    : mAxis(axis) {
  const volume::Dims& d = volume.dims();
  mNi = d[(axis + 1) % 3];
  mNj = d[(axis + 2) % 3];
  mNk = d[axis];
  switch (volume.type()) {
    case volume::SampleType::kUint8:
      permute<uint8_t>(volume, table, axis, mSamples);
      break;
    case volume::SampleType::kUint16:
      permute<uint16_t>(volume, table, axis, mSamples);
      break;
    case volume::SampleType::kFloat32:
      permute<float>(volume, table, axis, mSamples);
      break;
  }
  // Cells: [i, i+1] x [j, j+1]; a one-sample axis has one degenerate cell along it.
  const int64_t cellsI = std::max<int64_t>(1, mNi - 1);
  mCellRows = std::max<int64_t>(1, mNj - 1);
  mRowStart.assign(static_cast<size_t>(mNk * mCellRows + 1), 0);
  std::vector<uint8_t> visible;
  SliceRanges ranges(*this, table.nanIndex(), volume.spacing(), criterion);
  for (int64_t k = 0; k < mNk; ++k) {
    ranges.visibleCells(table, k, visible);
    for (int64_t j = 0; j < mCellRows; ++j) {
      appendRuns(visible.data() + j * cellsI, cellsI);
      mRowStart[static_cast<size_t>(k * mCellRows + j + 1)] = mRuns.size();
    }
  }
}

void ClassifiedVolume::appendRuns(const uint8_t* visible, int64_t cells) {
  bool open = false;
  uint32_t begin = 0;
  for (int64_t i = 0; i < cells; ++i) {
    if (visible[i] && !open) {
      begin = static_cast<uint32_t>(i);
      open = true;
    } else if (!visible[i] && open) {
      mRuns.push_back({begin, static_cast<uint32_t>(i)});
      open = false;
    }
  }
  if (open) mRuns.push_back({begin, static_cast<uint32_t>(cells)});
}

size_t TfTable::memoryBytes() const {
  return entries.size() * sizeof(TfEntry) + opaquePrefix.size() * sizeof(uint32_t);
}

namespace {
// a * b + c, saturating at 2^64 - 1 (sizes from a header can be anything below 2^31 a side).
uint64_t mulAdd(uint64_t a, uint64_t b, uint64_t c) {
  uint64_t product = 0, sum = 0;
  if (__builtin_mul_overflow(a, b, &product) || __builtin_add_overflow(product, c, &sum))
    return UINT64_MAX;
  return sum;
}
}  // namespace

uint64_t ClassifiedVolume::memoryBound(const volume::Dims& dims, int axis) {
  SW_CHECK(dims.x > 0 && dims.y > 0 && dims.z > 0);
  const uint64_t ni = static_cast<uint64_t>(dims[(axis + 1) % 3]);
  const uint64_t nj = static_cast<uint64_t>(dims[(axis + 2) % 3]);
  const uint64_t nk = static_cast<uint64_t>(dims[axis]);
  const uint64_t cellsI = std::max<uint64_t>(1, ni - 1);
  const uint64_t cellRows = mulAdd(nk, std::max<uint64_t>(1, nj - 1), 0);
  const uint64_t samples = mulAdd(mulAdd(ni, nj, 0), nk, kRowReadPadding);
  const uint64_t runs = mulAdd(cellRows, (cellsI + 1) / 2, 0);
  const uint64_t bytes[] = {mulAdd(samples, sizeof(uint16_t), 0),
                            mulAdd(cellRows, sizeof(uint64_t), sizeof(uint64_t)),
                            mulAdd(runs, sizeof(CellRun), 0)};
  uint64_t total = 0;
  for (const uint64_t b : bytes)
    if (__builtin_add_overflow(total, b, &total)) return UINT64_MAX;
  return total;
}

size_t ClassifiedVolume::memoryBytes() const {
  return mSamples.size() * sizeof(uint16_t) + mRuns.size() * sizeof(CellRun) +
         mRowStart.size() * sizeof(uint64_t);
}

}  // namespace sw::compositor
