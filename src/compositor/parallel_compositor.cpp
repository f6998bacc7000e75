#include "compositor/parallel_compositor.h"

#include <algorithm>
#include <cstring>
#include <numeric>

#include "core/check.h"
#include "core/stopwatch.h"

namespace sw::compositor {

namespace {

std::vector<uint8_t> bytesOf(const Partition& partition) {
  std::vector<uint8_t> bytes(partition.size() * sizeof(int64_t));
  std::memcpy(bytes.data(), partition.data(), bytes.size());
  return bytes;
}

Partition partitionOf(const std::vector<uint8_t>& bytes, int ranks) {
  SW_CHECK_EQ(bytes.size(), (static_cast<size_t>(ranks) + 1) * sizeof(int64_t));
  Partition partition(static_cast<size_t>(ranks) + 1);
  std::memcpy(partition.data(), bytes.data(), bytes.size());
  return partition;
}

// A rank's report followed by the cost of each of its rows.
std::vector<uint8_t> reportBytes(const RankReport& report, const std::vector<double>& costs) {
  std::vector<uint8_t> bytes(sizeof report + costs.size() * sizeof(double));
  std::memcpy(bytes.data(), &report, sizeof report);
  if (!costs.empty())
    std::memcpy(bytes.data() + sizeof report, costs.data(), costs.size() * sizeof(double));
  return bytes;
}

// The next slot of frame.encoded (its buffer kept from earlier frames), for `run`.
EncodedRun& nextEncodedRun(ParallelFrame& frame, const RowRun& run, const PixelWindow& window) {
  if (frame.encodedRuns == frame.encoded.size()) frame.encoded.emplace_back();
  EncodedRun& slot = frame.encoded[frame.encodedRuns++];
  slot.run = run;
  slot.window = window;
  return slot;
}

}  // namespace

double ParallelFrame::imbalance() const {
  if (reports.empty()) return 1.0;
  double slowest = 0.0, sum = 0.0;
  for (const RankReport& r : reports) {
    slowest = std::max(slowest, r.compositeMs);
    sum += r.compositeMs;
  }
  const double mean = sum / static_cast<double>(reports.size());
  return mean > 0.0 ? slowest / mean : 1.0;
}

ParallelCompositor::ParallelCompositor(GroupCommunicator& communicator, ShearWarpRenderer& renderer)
    : mCommunicator(communicator), mRenderer(renderer) {}

const ParallelFrame& ParallelCompositor::compositeFrame(
    const ViewSpec& view, const std::optional<PixelWindow>& screenWindow,
    const ParallelSettings& settings, const SectionEncoder* encoder) {
  const int rank = mCommunicator.rank();
  ParallelFrame& frame = mFrame;
  // Everything but the encoded buffers starts afresh; those keep their capacity.
  std::vector<EncodedRun> buffers = std::move(frame.encoded);
  frame = ParallelFrame{};
  frame.encoded = std::move(buffers);
  RankReport report;
  report.rank = rank;

  planParts(view, screenWindow, settings, report);
  const FrameRows rows(frame.regions);
  partitionRows(rows, settings);
  CompositeOptions options = settings.options;
  options.halfSpace = frame.plan.halfSpaceIndex;
  prepareImages(options);
  const int64_t begin = frame.partition[static_cast<size_t>(rank)];
  const int64_t end = frame.partition[static_cast<size_t>(rank) + 1];
  const std::vector<RowRun> mine = rows.runs(begin, end);
  report.rows = end - begin;
  std::vector<double> myCosts = compositeSection(mine, options, settings.blockRows, report);
  if (encoder) encodeSection(mine, *encoder, report);
  if (rank != 0) {
    sendSection(mine, encoder != nullptr, report, myCosts);
    frame.reports = {report};
    return frame;
  }
  gatherSections(rows, encoder != nullptr, report, std::move(myCosts));
  return frame;
}

void ParallelCompositor::planParts(const ViewSpec& view,
                                   const std::optional<PixelWindow>& screenWindow,
                                   const ParallelSettings& settings, RankReport& report) {
  const volume::Volume& volume = mRenderer.volume();
  ParallelFrame& frame = mFrame;
  Stopwatch clock;
  frame.plan = planFrame(view, volume.dims(), volume.spacing(), settings.quality);
  frame.planMs = clock.elapsedMs();
  clock.restart();
  // The options pick the classified copy (slab runs for pre-integration and slice samples).
  for (const Factorization& f : frame.plan.plan.parts) mRenderer.prepare(f, settings.options);
  report.setupMs = clock.elapsedMs();
  for (const Factorization& f : frame.plan.plan.parts)
    frame.regions.push_back(screenWindow ? intermediateRegionFor(f, *screenWindow)
                                         : PixelWindow{0, 0, f.imageWidth, f.imageHeight});
}

void ParallelCompositor::partitionRows(const FrameRows& rows, const ParallelSettings& settings) {
  const int ranks = mCommunicator.size();
  // The root decides the partition (only it has the cost profile) and every rank uses it.
  std::vector<uint8_t> partitionBytes;
  if (mCommunicator.rank() == 0) {
    const bool cost = settings.partition == PartitionMode::kCost && !mPreviousCost.empty();
    partitionBytes = bytesOf(cost ? costPartition(resampleCosts(mPreviousCost, rows.count()), ranks)
                                  : equalPartition(rows.count(), ranks));
  }
  mCommunicator.broadcast(partitionBytes);
  mFrame.partition = partitionOf(partitionBytes, ranks);
  SW_CHECK_EQ(mFrame.partition.back(), rows.count());
}

void ParallelCompositor::prepareImages(const CompositeOptions& options) {
  const std::vector<Factorization>& parts = mFrame.plan.plan.parts;
  const PixelLayout layout = mRenderer.intermediateLayout(options);
  mImages.resize(parts.size());
  for (size_t p = 0; p < parts.size(); ++p) {
    if (mImages[p].width() != parts[p].imageWidth || mImages[p].height() != parts[p].imageHeight ||
        mImages[p].layout() != layout)
      mImages[p].resize(parts[p].imageWidth, parts[p].imageHeight, layout);
    mImages[p].setTint(mRenderer.intermediateTint(options));
  }
}

std::vector<double> ParallelCompositor::compositeSection(const std::vector<RowRun>& mine,
                                                         const CompositeOptions& options,
                                                         int blockRows, RankReport& report) {
  const std::vector<Factorization>& parts = mFrame.plan.plan.parts;
  std::vector<double> costs;
  costs.reserve(static_cast<size_t>(report.rows));
  CompositeStats stats;
  const int block = std::max(1, blockRows);
  const Stopwatch clock;
  for (const RowRun& run : mine) {
    IntermediateImage& image = mImages[static_cast<size_t>(run.part)];
    image.clearRows(run.first, run.last);
    for (int first = run.first; first < run.last; first += block) {
      const int last = std::min(run.last, first + block);
      const Stopwatch rowsClock;
      mRenderer.compositeRows(parts[static_cast<size_t>(run.part)], options, image, first, last,
                              &stats);
      const double perRow = rowsClock.elapsedMs() / (last - first);
      costs.insert(costs.end(), static_cast<size_t>(last - first), perRow);
    }
  }
  report.compositeMs = clock.elapsedMs();
  report.samples = stats.samples;
  report.skippedByRle = stats.skippedByRle;
  report.skippedOpaque = stats.skippedOpaque;
  return costs;
}

void ParallelCompositor::encodeSection(const std::vector<RowRun>& mine,
                                       const SectionEncoder& encoder, RankReport& report) {
  const Stopwatch clock;
  for (const RowRun& run : mine) {
    const PixelWindow& region = mFrame.regions[static_cast<size_t>(run.part)];
    const PixelWindow window{region.x0, run.first, region.x1, run.last};
    EncodedRun& slot = nextEncodedRun(mFrame, run, window);
    encoder(mImages[static_cast<size_t>(run.part)], run.part, window, slot.bytes);
  }
  report.encodeMs = clock.elapsedMs();
}

void ParallelCompositor::sendSection(const std::vector<RowRun>& mine, bool encoded,
                                     RankReport& report, const std::vector<double>& costs) {
  const Stopwatch clock;
  for (size_t i = 0; i < mine.size(); ++i) {
    const RowRun& run = mine[i];
    if (encoded) {
      mCommunicator.sendBlob(0, kTagSectionBlob, mFrame.encoded[i].bytes);
    } else {
      const IntermediateImage& image = mImages[static_cast<size_t>(run.part)];
      mCommunicator.send(
          0, kTagSectionRows, image.rowData(run.first),
          static_cast<size_t>(run.last - run.first) * image.rowFloats() * sizeof(float));
    }
  }
  report.waitMs = clock.elapsedMs();
  mCommunicator.sendBlob(0, kTagRankReport, reportBytes(report, costs));
}

void ParallelCompositor::gatherSections(const FrameRows& rows, bool encoded, RankReport& report,
                                        std::vector<double> costs) {
  // Root: its own section first, then every other rank's, in frame-row order.
  const Stopwatch clock;
  ParallelFrame& frame = mFrame;
  const int ranks = mCommunicator.size();
  costs.resize(static_cast<size_t>(rows.count()), 0.0);
  std::vector<RankReport> reports(static_cast<size_t>(ranks));
  for (int r = 1; r < ranks; ++r) {
    const int64_t rBegin = frame.partition[static_cast<size_t>(r)];
    const int64_t rEnd = frame.partition[static_cast<size_t>(r) + 1];
    for (const RowRun& run : rows.runs(rBegin, rEnd)) {
      IntermediateImage& image = mImages[static_cast<size_t>(run.part)];
      const size_t bytes =
          static_cast<size_t>(run.last - run.first) * image.rowFloats() * sizeof(float);
      if (encoded) {
        const PixelWindow& region = frame.regions[static_cast<size_t>(run.part)];
        // An encoding never exceeds raw float pixels plus a small header and LZ4's worst
        // case growth of one byte in 255 (net/codec.h maxEncodedBytes is below this).
        EncodedRun& slot = nextEncodedRun(frame, run, {region.x0, run.first, region.x1, run.last});
        mCommunicator.receiveBlob(r, kTagSectionBlob, bytes + bytes / 128 + 4096, slot.bytes);
      } else {
        mCommunicator.receive(r, kTagSectionRows, image.rowData(run.first), bytes);
      }
    }
    const size_t reportSize =
        sizeof(RankReport) + static_cast<size_t>(rEnd - rBegin) * sizeof(double);
    mCommunicator.receiveBlob(r, kTagRankReport, reportSize, mReportBytes);
    SW_CHECK_EQ(mReportBytes.size(), reportSize);
    std::memcpy(&reports[static_cast<size_t>(r)], mReportBytes.data(), sizeof(RankReport));
    if (rEnd > rBegin)
      std::memcpy(costs.data() + rBegin, mReportBytes.data() + sizeof(RankReport),
                  static_cast<size_t>(rEnd - rBegin) * sizeof(double));
  }
  report.gatherMs = clock.elapsedMs();
  reports[0] = report;
  frame.reports = std::move(reports);
  mPreviousCost = std::move(costs);
}

}  // namespace sw::compositor
