#pragma once
// One compositor group's frame (Schulze & Lang, section 4): every rank plans the same view,
// composites its section of the intermediate rows with ShearWarpRenderer::compositeRows, and
// the root receives every other section straight into its intermediate image (MPI_Recv into
// the image rows: no staging copy) or, with a section encoder, every rank encodes its own
// section and the root receives the encoded bytes (the paper's future work: encoding is no
// longer serial on the root).
//
// Who sends what (tags in group_communicator.h), per frame, after the root's broadcast of the
// partition: rank r > 0 sends, for each run of rows of its section in frame-row order, either
// the rows (kTagSectionRows, full image width, floats in the image's layout: RGBA or
// luminance-alpha) or one blob (kTagSectionBlob); then one kTagRankReport blob (its
// RankReport and the measured cost of each of its rows).
// The root receives ranks in order 1 .. n-1.
//
// compositeRows gives the same pixels for any row range, so every rank count and partition
// reproduces the single-process image bit for bit.

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "compositor/group_communicator.h"
#include "compositor/intermediate_image.h"
#include "compositor/row_partition.h"
#include "compositor/shear_warp_renderer.h"
#include "compositor/view_spec.h"

namespace sw::compositor {

struct ParallelSettings {
  double quality = 1.0;
  CompositeOptions options;  // halfSpace is taken from the view
  PartitionMode partition = PartitionMode::kEqual;
  // Rows composited and timed together for the cost profile: small enough to resolve the
  // cost along the image, large enough that the clock costs nothing (16 rows of a 1024-wide
  // image take about 0.1 ms).
  int blockRows = 16;
};

// What one rank did in one frame (milliseconds). Travels as bytes inside the group.
struct RankReport {
  int32_t rank = 0;
  int64_t rows = 0;
  double setupMs = 0.0;      // classification of an axis not built before
  double compositeMs = 0.0;  // compositeRows over its section
  double encodeMs = 0.0;     // encoding its section (with a section encoder)
  double waitMs = 0.0;       // rank > 0: blocked handing its section to the root
  double gatherMs = 0.0;     // root: receiving every other section (includes waiting for it)
  int64_t samples = 0, skippedByRle = 0, skippedOpaque = 0;
};

// Encodes the pixels of `window` (one run of rows, the columns of its part's region) of one
// part's image into `out` (replacing its contents; its capacity is reused across frames).
// Each rank calls it from its own thread.
using SectionEncoder = std::function<void(const IntermediateImage& image, int part,
                                          const PixelWindow& window, std::vector<uint8_t>& out)>;

struct EncodedRun {
  RowRun run;
  PixelWindow window;
  std::vector<uint8_t> bytes;
};

struct ParallelFrame {
  FramePlan plan;
  std::vector<PixelWindow> regions;  // per part: what was composited and must be sent
  Partition partition;
  // Root only: every rank's report, in rank order, and with an encoder every run of every
  // section in frame-row order (the first `encodedRuns` entries; the vector keeps buffers of
  // earlier frames for reuse). Without an encoder the root's images() hold the frame inside
  // the regions (outside them they are stale).
  std::vector<RankReport> reports;
  std::vector<EncodedRun> encoded;
  size_t encodedRuns = 0;
  double planMs = 0.0;
  // Slowest rank's compositing time over the mean (the paper's Fig. 9 imbalance); root only.
  double imbalance() const;
};

class ParallelCompositor {
 public:
  // Both must outlive the compositor.
  ParallelCompositor(GroupCommunicator& communicator, ShearWarpRenderer& renderer);

  // Collective: every rank of the group calls it with the same arguments (the root
  // broadcasts them first). screenWindow: composite only the rows the warp reads for that
  // part of the screen. Throws sw::Error (on every rank alike) for a view planView refuses.
  const ParallelFrame& compositeFrame(const ViewSpec& view,
                                      const std::optional<PixelWindow>& screenWindow,
                                      const ParallelSettings& settings,
                                      const SectionEncoder* encoder);

  const std::vector<IntermediateImage>& images() const { return mImages; }
  // Forgets the cost profile (a new volume or transfer function changes every row's cost).
  void resetCosts() { mPreviousCost.clear(); }

 private:
  // The stages of compositeFrame, in order, on mFrame. planParts: plan the view, classify
  // any new axis, and the regions to composite; partitionRows: the root's partition,
  // broadcast; prepareImages: size and tint the intermediate images; compositeSection: this
  // rank's rows, returning each row's cost (ms); encodeSection: this rank's runs, with an
  // encoder; sendSection (rank > 0): the section and the report to the root;
  // gatherSections (root): every other rank's section and report, and the cost profile.
  void planParts(const ViewSpec& view, const std::optional<PixelWindow>& screenWindow,
                 const ParallelSettings& settings, RankReport& report);
  void partitionRows(const FrameRows& rows, const ParallelSettings& settings);
  void prepareImages(const CompositeOptions& options);
  std::vector<double> compositeSection(const std::vector<RowRun>& mine,
                                       const CompositeOptions& options, int blockRows,
                                       RankReport& report);
  void encodeSection(const std::vector<RowRun>& mine, const SectionEncoder& encoder,
                     RankReport& report);
  void sendSection(const std::vector<RowRun>& mine, bool encoded, RankReport& report,
                   const std::vector<double>& costs);
  void gatherSections(const FrameRows& rows, bool encoded, RankReport& report,
                      std::vector<double> costs);

  GroupCommunicator& mCommunicator;
  ShearWarpRenderer& mRenderer;
  std::vector<IntermediateImage> mImages;
  std::vector<double> mPreviousCost;  // root: per frame row of the last frame, ms
  std::vector<uint8_t> mReportBytes;
  ParallelFrame mFrame;
};

}  // namespace sw::compositor
