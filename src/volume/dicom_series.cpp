#include "volume/dicom_series.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <map>

#include "core/error.h"
#include "core/parse.h"
#include "volume/dicom_slice_header.h"
#include "volume/dicom_slice_stack.h"

namespace sw::volume {

namespace {

namespace fs = std::filesystem;

// Slices this far apart in direction cosines, or in Pixel Spacing relative to it, count as one.
constexpr double kSameTolerance = 1e-4;

// The first field in which `f` differs from the series' first slice, `reference`.
void checkSameFormat(const DicomSliceFormat& f, const DicomSliceFormat& reference,
                     const std::string& path, const std::string& first) {
  const auto differs = [&](const std::string& what) {
    fail(path, what + " differs from " + baseName(first) + "'s; one series must share it");
  };
  if (f.columns != reference.columns || f.rows != reference.rows) differs("the image size");
  if (f.bitsAllocated != reference.bitsAllocated ||
      f.pixelRepresentation != reference.pixelRepresentation ||
      f.photometric != reference.photometric)
    differs("the pixel format");
  if (glm::length(f.rowDirection - reference.rowDirection) > kSameTolerance ||
      glm::length(f.columnDirection - reference.columnDirection) > kSameTolerance)
    differs("Image Orientation (Patient)");
  if (std::abs(f.rowSpacing - reference.rowSpacing) > kSameTolerance * reference.rowSpacing ||
      std::abs(f.columnSpacing - reference.columnSpacing) >
          kSameTolerance * reference.columnSpacing)
    differs("Pixel Spacing");
  if (f.transferSyntax != reference.transferSyntax) differs("the transfer syntax");
}

// The regular files of the folder, sorted by name (for messages that do not depend on the
// order the file system lists them in), at most kMaxDicomFiles entries.
std::vector<std::string> folderFiles(const fs::path& folder, const std::string& where) {
  std::vector<std::string> files;
  std::error_code error;
  fs::directory_iterator it(folder, error);
  if (error) fail(where, "cannot list the folder: " + error.message());
  int64_t entries = 0;
  for (const fs::directory_entry& entry : it) {
    if (++entries > kMaxDicomFiles)
      fail(where, "more than " + std::to_string(kMaxDicomFiles) + " files in the folder");
    if (entry.is_regular_file(error)) files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

struct SeriesFiles {
  std::vector<DicomSliceHeader> headers;
  std::string seriesUid;
  int64_t skipped = 0;  // files that are not DICOM images
};

std::string uidList(const std::map<std::string, int64_t>& uids) {
  std::string text;
  int listed = 0;
  for (const auto& [uid, count] : uids) {
    if (listed++ == 4) return text + ", ...";
    text += (text.empty() ? "" : ", ") + uid + " (" + std::to_string(count) + " files)";
  }
  return text;
}

// The headers of the series: the folder's only one, or that of `chosen` (a file). A bad
// header is an error only in the series read.
SeriesFiles seriesFiles(const fs::path& folder, const std::string& chosen,
                        const LoadOptions& options, const std::string& where) {
  SeriesFiles result;
  if (!chosen.empty()) {
    const DicomFile file = readDicomFile(chosen, options);
    if (!file.image) fail(chosen, "not a DICOM image (GDCM cannot read it, or it has no Rows)");
    result.seriesUid = file.seriesUid;
  }
  std::vector<DicomFile> files;
  std::map<std::string, int64_t> uids;
  for (const std::string& path : folderFiles(folder, where)) {
    DicomFile file = readDicomFile(path, options);
    if (!file.image) {
      ++result.skipped;
      continue;
    }
    ++uids[file.seriesUid];
    if (result.seriesUid.empty() || file.seriesUid == result.seriesUid)
      files.push_back(std::move(file));
  }
  if (uids.empty()) fail(where, "no DICOM images in the folder");
  if (result.seriesUid.empty() && uids.size() > 1)
    fail(where, std::to_string(uids.size()) + " series in one folder: " + uidList(uids) +
                    "; give one file of the series to read");
  for (DicomFile& file : files) {
    if (!file.header) throw Error(file.error);
    result.headers.push_back(std::move(*file.header));
  }
  result.seriesUid = files.front().seriesUid;
  return result;
}

std::string rescaleClause(const DicomSeries& s) {
  auto [slopeMin, slopeMax] = std::minmax_element(
      s.slices.begin(), s.slices.end(),
      [](const DicomSlice& a, const DicomSlice& b) { return a.slope < b.slope; });
  auto [interMin, interMax] = std::minmax_element(
      s.slices.begin(), s.slices.end(),
      [](const DicomSlice& a, const DicomSlice& b) { return a.intercept < b.intercept; });
  const auto range = [](double a, double b) {
    return a == b ? shortestText(a) : shortestText(a) + " to " + shortestText(b);
  };
  return "rescale slope " + range(slopeMin->slope, slopeMax->slope) + ", intercept " +
         range(interMin->intercept, interMax->intercept) + " applied (samples " +
         storedTypeName(s.stored) + " rescaled to float32)";
}

void describeFormat(const DicomSliceFormat& f, const std::string& seriesUid, DicomSeries& s) {
  s.seriesUid = seriesUid;
  s.columns = f.columns;
  s.rows = f.rows;
  s.stored = storedTypeOf(f);
  s.rowDirection = f.rowDirection;
  s.columnDirection = f.columnDirection;
  s.normal = glm::normalize(glm::cross(f.rowDirection, f.columnDirection));
  // Pixel Spacing is (between rows, between columns): y first, then x.
  s.spacing = glm::dvec3(f.columnSpacing, f.rowSpacing, 1.0);
  s.transferSyntax = f.transferSyntaxName;
  if (!f.pixelSpacing) appendClause(s.note, "no Pixel Spacing: 1 x 1 assumed");
  if (f.photometric == "MONOCHROME1")
    appendClause(s.note, "MONOCHROME1 (higher values display darker; not inverted)");
}

// Stacks the slices along the normal; the z spacing and the window come from the result.
void stackSeries(const SeriesFiles& files, DicomSeries& s) {
  std::vector<glm::dvec3> positions;
  std::vector<std::string> paths;
  for (const DicomSliceHeader& h : files.headers) {
    positions.push_back(h.slice.position);
    paths.push_back(h.slice.path);
  }
  const SliceStack stack = stackSlices(positions, paths, s.normal, s.where);
  for (const size_t i : stack.order) {
    const DicomSlice& slice = files.headers[i].slice;
    s.rescaled = s.rescaled || slice.slope != 1.0 || slice.intercept != 0.0;
    s.slices.push_back(slice);
  }
  const DicomSliceHeader& first = files.headers[stack.order.front()];
  if (stack.order.size() > 1) {
    s.spacing.z = stack.spacing;
  } else if (first.sliceSpacing > 0.0) {
    s.spacing.z = first.sliceSpacing;
  } else {
    appendClause(s.note, "one slice: z spacing 1 assumed");
  }
  s.window = first.window;
  if (!first.windowNote.empty()) appendClause(s.note, first.windowNote);
}

}  // namespace

SampleType DicomSeries::loadedType() const {
  return rescaled ? SampleType::kFloat32 : volume::loadedType(stored);
}

bool hasDicomMagic(const std::string& path) {
  // Only a regular file is opened: opening a FIFO would wait for a writer.
  std::error_code error;
  if (!fs::is_regular_file(path, error)) return false;
  std::ifstream in(path, std::ios::binary);
  std::array<char, 132> prefix{};
  if (!in.read(prefix.data(), prefix.size())) return false;
  return std::memcmp(prefix.data() + 128, "DICM", 4) == 0;
}

DicomSeries scanDicomSeries(const std::string& path, const LoadOptions& options) {
  std::error_code error;
  const bool folder = fs::is_directory(path, error);
  const fs::path folderPath = folder ? fs::path(path) : fs::path(path).parent_path();
  const SeriesFiles files = seriesFiles(folderPath.empty() ? fs::path(".") : folderPath,
                                        folder ? std::string() : path, options, path);
  DicomSeries series;
  series.where = path;
  const DicomSliceHeader& first = files.headers.front();
  for (const DicomSliceHeader& h : files.headers)
    checkSameFormat(h.format, first.format, h.slice.path, first.slice.path);
  describeFormat(first.format, files.seriesUid, series);
  stackSeries(files, series);
  if (series.rescaled) appendClause(series.note, rescaleClause(series));
  if (files.skipped > 0)
    appendClause(series.note,
                 std::to_string(files.skipped) + " other file(s) in the folder skipped");
  return series;
}

}  // namespace sw::volume
