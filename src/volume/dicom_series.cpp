#include "volume/dicom_series.h"

#include <gdcmJPEG2000Codec.h>
#include <gdcmJPEGCodec.h>
#include <gdcmJPEGLSCodec.h>
#include <gdcmRLECodec.h>
#include <gdcmReader.h>
#include <gdcmStringFilter.h>
#include <gdcmUIDs.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <map>
#include <memory>

#include "core/error.h"
#include "core/parse.h"
#include "volume/dicom_slice_stack.h"
#include "volume/memory_budget.h"

namespace sw::volume {

namespace {

namespace fs = std::filesystem;

// A unit vector may be off by this much in length, two may be this far from orthogonal, and
// slices this far apart in direction cosines count as one orientation.
constexpr double kDirectionTolerance = 1e-4;

struct TagName {
  uint16_t group, element;
  const char* name;
};
constexpr TagName kSeriesUid{0x0020, 0x000e, "Series Instance UID"};
constexpr TagName kPosition{0x0020, 0x0032, "Image Position (Patient)"};
constexpr TagName kOrientation{0x0020, 0x0037, "Image Orientation (Patient)"};
constexpr TagName kSamplesPerPixel{0x0028, 0x0002, "Samples per Pixel"};
constexpr TagName kPhotometric{0x0028, 0x0004, "Photometric Interpretation"};
constexpr TagName kFrames{0x0028, 0x0008, "Number of Frames"};
constexpr TagName kRows{0x0028, 0x0010, "Rows"};
constexpr TagName kColumns{0x0028, 0x0011, "Columns"};
constexpr TagName kPixelSpacing{0x0028, 0x0030, "Pixel Spacing"};
constexpr TagName kBitsAllocated{0x0028, 0x0100, "Bits Allocated"};
constexpr TagName kPixelRepresentation{0x0028, 0x0103, "Pixel Representation"};
constexpr TagName kWindowCenter{0x0028, 0x1050, "Window Center"};
constexpr TagName kWindowWidth{0x0028, 0x1051, "Window Width"};
constexpr TagName kIntercept{0x0028, 0x1052, "Rescale Intercept"};
constexpr TagName kSlope{0x0028, 0x1053, "Rescale Slope"};
constexpr TagName kSliceThickness{0x0018, 0x0050, "Slice Thickness"};
constexpr TagName kSliceSpacing{0x0018, 0x0088, "Spacing Between Slices"};
constexpr uint16_t kPixelDataGroup = 0x7fe0;

std::string tagText(const TagName& t) {
  char code[16];
  std::snprintf(code, sizeof code, "(%04x,%04x)", t.group, t.element);
  return std::string(t.name) + " " + code;
}

// One file's header, read up to its pixel data.
class SliceHeader {
 public:
  explicit SliceHeader(std::string path) : mPath(std::move(path)) {}

  // False for a file GDCM cannot parse or one without Rows (not an image).
  bool read() {
    mReader.SetFileName(mPath.c_str());
    if (!mReader.ReadUpToTag(gdcm::Tag(kPixelDataGroup, 0x0010))) return false;
    mFilter.SetFile(mReader.GetFile());
    return has(kRows);
  }
  const std::string& path() const { return mPath; }
  const gdcm::File& file() const { return mReader.GetFile(); }

  bool has(const TagName& t) const {
    return mReader.GetFile().GetDataSet().FindDataElement(gdcm::Tag(t.group, t.element));
  }
  // The value as text, trimmed; empty when absent. Bounded before it is converted.
  std::string text(const TagName& t) const {
    if (!has(t)) return {};
    const gdcm::DataElement& de =
        mReader.GetFile().GetDataSet().GetDataElement(gdcm::Tag(t.group, t.element));
    if (de.GetVL().IsUndefined() || static_cast<uint32_t>(de.GetVL()) > kMaxDicomValueChars)
      fail(mPath, tagText(t) + " is longer than " + std::to_string(kMaxDicomValueChars) + " bytes");
    const std::string value = mFilter.ToString(gdcm::Tag(t.group, t.element));
    return std::string(trim(std::string_view(value.c_str())));
  }
  std::string required(const TagName& t) const {
    std::string value = text(t);
    if (value.empty()) fail(mPath, "no " + tagText(t) + " (it is needed to stack the slices)");
    return value;
  }
  std::vector<double> decimals(const TagName& t, size_t count) const {
    const std::string value = required(t);
    std::vector<double> result;
    for (std::string_view part : split(value, '\\'))
      result.push_back(parseDouble(trim(part), mPath + ": " + tagText(t)));
    if (result.size() != count)
      fail(mPath, tagText(t) + " has " + std::to_string(result.size()) + " values, expected " +
                      std::to_string(count));
    return result;
  }
  // The first of a multi-valued decimal, or `otherwise` when absent.
  double firstDecimal(const TagName& t, double otherwise) const {
    const std::string value = text(t);
    if (value.empty()) return otherwise;
    return parseDouble(trim(split(value, '\\').front()), mPath + ": " + tagText(t));
  }
  int64_t integer(const TagName& t, int64_t otherwise) const {
    const std::string value = text(t);
    return value.empty() ? otherwise : parseInt(value, mPath + ": " + tagText(t));
  }

 private:
  std::string mPath;
  gdcm::Reader mReader;
  gdcm::StringFilter mFilter;
};

glm::dvec3 vec3(const std::vector<double>& v, size_t first) {
  return {v[first], v[first + 1], v[first + 2]};
}

std::string vecText(const glm::dvec3& v) {
  return "(" + shortestText(v.x) + ", " + shortestText(v.y) + ", " + shortestText(v.z) + ")";
}

// The facts every slice of a series must share, from one file.
struct SliceFormat {
  int64_t columns = 0, rows = 0, bitsAllocated = 0, pixelRepresentation = 0;
  std::string photometric;
  glm::dvec3 rowDirection{0.0}, columnDirection{0.0};
  double rowSpacing = 1.0, columnSpacing = 1.0;  // Pixel Spacing's two values, in its order
  bool pixelSpacing = false;
  gdcm::TransferSyntax::TSType transferSyntax = gdcm::TransferSyntax::TS_END;
};

void readDirections(const SliceHeader& h, SliceFormat& f) {
  const std::vector<double> iop = h.decimals(kOrientation, 6);
  f.rowDirection = vec3(iop, 0);
  f.columnDirection = vec3(iop, 3);
  const double rowLength = glm::length(f.rowDirection);
  const double columnLength = glm::length(f.columnDirection);
  if (std::abs(rowLength - 1.0) > kDirectionTolerance ||
      std::abs(columnLength - 1.0) > kDirectionTolerance ||
      std::abs(glm::dot(f.rowDirection, f.columnDirection)) > kDirectionTolerance)
    fail(h.path(), tagText(kOrientation) + " is not two orthogonal unit vectors: " +
                       vecText(f.rowDirection) + " and " + vecText(f.columnDirection));
  f.rowDirection /= rowLength;
  f.columnDirection /= columnLength;
}

// "MPEG2 Main Profile @ Main Level (1.2.840.10008.1.2.4.100)".
std::string transferSyntaxText(gdcm::TransferSyntax::TSType type) {
  const char* uid = gdcm::TransferSyntax::GetTSString(type);
  gdcm::UIDs name;
  if (!uid || !name.SetFromUID(uid) || !name.GetName()) return uid ? uid : "unknown";
  return std::string(name.GetName()) + " (" + uid + ")";
}

bool decodable(gdcm::TransferSyntax::TSType type) {
  const gdcm::TransferSyntax ts(type);
  if (!ts.IsEncapsulated()) return true;
  return gdcm::JPEGCodec().CanDecode(ts) || gdcm::JPEG2000Codec().CanDecode(ts) ||
         gdcm::JPEGLSCodec().CanDecode(ts) || gdcm::RLECodec().CanDecode(ts);
}

void readTransferSyntax(const SliceHeader& h, SliceFormat& f) {
  const gdcm::TransferSyntax& ts = h.file().GetHeader().GetDataSetTransferSyntax();
  f.transferSyntax = ts;
  if (f.transferSyntax == gdcm::TransferSyntax::TS_END)
    fail(h.path(),
         "a transfer syntax GDCM does not know; convert the series to an "
         "uncompressed one");
  if (!decodable(f.transferSyntax))
    fail(h.path(), "GDCM cannot decode the transfer syntax " +
                       transferSyntaxText(f.transferSyntax) +
                       "; convert the series to an uncompressed one");
}

void readPixelFormat(const SliceHeader& h, SliceFormat& f) {
  if (const int64_t frames = h.integer(kFrames, 1); frames != 1)
    fail(h.path(), "a multi-frame image (" + std::to_string(frames) +
                       " frames); only series of single-frame slices are read");
  if (const int64_t spp = h.integer(kSamplesPerPixel, 1); spp != 1)
    fail(h.path(), tagText(kSamplesPerPixel) + " is " + std::to_string(spp) +
                       "; only one channel (MONOCHROME1 or MONOCHROME2) is read");
  f.photometric = h.text(kPhotometric);
  if (f.photometric != "MONOCHROME1" && f.photometric != "MONOCHROME2")
    fail(h.path(), tagText(kPhotometric) + " is '" + f.photometric +
                       "'; only MONOCHROME1 and MONOCHROME2 are read");
  f.columns = h.integer(kColumns, 0);
  f.rows = h.integer(kRows, 0);
  if (f.columns < 1 || f.rows < 1)
    fail(h.path(), "the image is " + std::to_string(f.columns) + " x " + std::to_string(f.rows) +
                       " pixels (" + tagText(kColumns) + ", " + tagText(kRows) + ")");
  f.bitsAllocated = h.integer(kBitsAllocated, 0);
  if (f.bitsAllocated != 8 && f.bitsAllocated != 16 && f.bitsAllocated != 32)
    fail(h.path(), tagText(kBitsAllocated) + " is " + std::to_string(f.bitsAllocated) +
                       "; 8, 16 or 32 are read");
  f.pixelRepresentation = h.integer(kPixelRepresentation, 0);
  if (f.pixelRepresentation != 0 && f.pixelRepresentation != 1)
    fail(h.path(), tagText(kPixelRepresentation) + " is " + std::to_string(f.pixelRepresentation) +
                       ", expected 0 (unsigned) or 1 (signed)");
}

SliceFormat readFormat(const SliceHeader& h) {
  SliceFormat f;
  readTransferSyntax(h, f);
  readPixelFormat(h, f);
  readDirections(h, f);
  if (h.has(kPixelSpacing)) {
    const std::vector<double> ps = h.decimals(kPixelSpacing, 2);
    if (!(ps[0] > 0.0) || !(ps[1] > 0.0))
      fail(h.path(), tagText(kPixelSpacing) + " must be positive, is " + shortestText(ps[0]) +
                         "\\" + shortestText(ps[1]));
    f.rowSpacing = ps[0];
    f.columnSpacing = ps[1];
    f.pixelSpacing = true;
  }
  return f;
}

// The first field in which `f` differs from the series' first slice, `reference`.
void checkSameFormat(const SliceFormat& f, const SliceFormat& reference, const std::string& path,
                     const std::string& first) {
  const auto differs = [&](const std::string& what) {
    fail(path, what + " differs from " + baseName(first) + "'s; one series must share it");
  };
  if (f.columns != reference.columns || f.rows != reference.rows) differs("the image size");
  if (f.bitsAllocated != reference.bitsAllocated ||
      f.pixelRepresentation != reference.pixelRepresentation ||
      f.photometric != reference.photometric)
    differs("the pixel format");
  if (glm::length(f.rowDirection - reference.rowDirection) > kDirectionTolerance ||
      glm::length(f.columnDirection - reference.columnDirection) > kDirectionTolerance)
    differs(tagText(kOrientation));
  if (std::abs(f.rowSpacing - reference.rowSpacing) > kDirectionTolerance * reference.rowSpacing ||
      std::abs(f.columnSpacing - reference.columnSpacing) >
          kDirectionTolerance * reference.columnSpacing)
    differs(tagText(kPixelSpacing));
  if (f.transferSyntax != reference.transferSyntax) differs("the transfer syntax");
}

StoredType storedTypeOf(const SliceFormat& f) {
  const bool sign = f.pixelRepresentation == 1;
  if (f.bitsAllocated == 8) return sign ? StoredType::kInt8 : StoredType::kUint8;
  if (f.bitsAllocated == 16) return sign ? StoredType::kInt16 : StoredType::kUint16;
  return sign ? StoredType::kInt32 : StoredType::kUint32;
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

// The header of one file, or nullptr for a file that is not a DICOM image.
std::unique_ptr<SliceHeader> readHeader(const std::string& path, const LoadOptions& options) {
  const uint64_t limit = std::min(options.memoryBudgetBytes, kMaxDicomFileBytes);
  if (const uint64_t size = regularFileSize(path); size > limit)
    fail(path, "the file is " + bytesText(size) + ", more than a DICOM slice may be here (" +
                   bytesText(limit) + ")");
  auto header = std::make_unique<SliceHeader>(path);
  if (!header->read()) return nullptr;
  return header;
}

struct SeriesFiles {
  std::vector<std::unique_ptr<SliceHeader>> headers;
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

// The headers of the series: the folder's only one, or that of `chosen` (a file).
SeriesFiles seriesFiles(const fs::path& folder, const std::string& chosen,
                        const LoadOptions& options, const std::string& where) {
  std::string uid;
  if (!chosen.empty()) {
    const auto header = readHeader(chosen, options);
    if (!header) fail(chosen, "not a DICOM image (GDCM cannot read it, or it has no Rows)");
    uid = header->required(kSeriesUid);
  }
  SeriesFiles result;
  std::map<std::string, int64_t> uids;
  for (const std::string& path : folderFiles(folder, where)) {
    auto header = readHeader(path, options);
    if (!header) {
      ++result.skipped;
      continue;
    }
    const std::string own = header->required(kSeriesUid);
    ++uids[own];
    if (uid.empty() || own == uid) result.headers.push_back(std::move(header));
  }
  if (uids.empty()) fail(where, "no DICOM images in the folder");
  if (uid.empty() && uids.size() > 1)
    fail(where, std::to_string(uids.size()) + " series in one folder: " + uidList(uids) +
                    "; give one file of the series to read");
  return result;
}

void readRescale(const SliceHeader& h, DicomSlice& slice) {
  slice.slope = h.firstDecimal(kSlope, 1.0);
  slice.intercept = h.firstDecimal(kIntercept, 0.0);
  if (slice.slope == 0.0) fail(h.path(), tagText(kSlope) + " is 0");
}

void readWindow(const SliceHeader& h, DicomSeries& series) {
  if (!h.has(kWindowCenter) || !h.has(kWindowWidth)) return;
  const double width = h.firstDecimal(kWindowWidth, 0.0);
  if (!(width > 0.0)) {
    appendClause(series.note, "Window Width " + shortestText(width) + " ignored");
    return;
  }
  series.window = VolumeWindow{h.firstDecimal(kWindowCenter, 0.0), width};
}

// z spacing of a single slice: Spacing Between Slices, else Slice Thickness, else 1.
double singleSliceSpacing(const SliceHeader& h, std::string& note) {
  for (const TagName& t : {kSliceSpacing, kSliceThickness}) {
    const double value = h.firstDecimal(t, 0.0);
    if (value > 0.0) return value;
  }
  appendClause(note, "one slice: z spacing 1 assumed");
  return 1.0;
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

void describeFormat(const SliceFormat& f, const SliceHeader& first, DicomSeries& s) {
  s.columns = f.columns;
  s.rows = f.rows;
  s.stored = storedTypeOf(f);
  s.rowDirection = f.rowDirection;
  s.columnDirection = f.columnDirection;
  s.normal = glm::normalize(glm::cross(f.rowDirection, f.columnDirection));
  // Pixel Spacing is (between rows, between columns): y first, then x.
  s.spacing = glm::dvec3(f.columnSpacing, f.rowSpacing, 1.0);
  s.transferSyntax = transferSyntaxText(f.transferSyntax);
  s.seriesUid = first.required(kSeriesUid);
  if (!f.pixelSpacing) appendClause(s.note, "no Pixel Spacing: 1 x 1 assumed");
  if (f.photometric == "MONOCHROME1")
    appendClause(s.note, "MONOCHROME1 (higher values display darker; not inverted)");
}

// Stacks the slices along the normal and reads what each one carries of its own.
void stackSeries(const SeriesFiles& files, DicomSeries& s) {
  std::vector<glm::dvec3> positions;
  std::vector<std::string> paths;
  for (const auto& h : files.headers) {
    positions.push_back(vec3(h->decimals(kPosition, 3), 0));
    paths.push_back(h->path());
  }
  const SliceStack stack = stackSlices(positions, paths, s.normal, s.where);
  for (const size_t i : stack.order) {
    DicomSlice slice{paths[i], positions[i]};
    readRescale(*files.headers[i], slice);
    s.rescaled = s.rescaled || slice.slope != 1.0 || slice.intercept != 0.0;
    s.slices.push_back(slice);
  }
  const SliceHeader& first = *files.headers[stack.order.front()];
  s.spacing.z = stack.order.size() > 1 ? stack.spacing : singleSliceSpacing(first, s.note);
  readWindow(first, s);
}

}  // namespace

SampleType DicomSeries::loadedType() const {
  return rescaled ? SampleType::kFloat32 : volume::loadedType(stored);
}

bool hasDicomMagic(const std::string& path) {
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
  const SliceHeader& first = *files.headers.front();
  const SliceFormat format = readFormat(first);
  for (const auto& h : files.headers)
    checkSameFormat(readFormat(*h), format, h->path(), first.path());
  describeFormat(format, first, series);
  stackSeries(files, series);
  if (series.rescaled) appendClause(series.note, rescaleClause(series));
  if (files.skipped > 0)
    appendClause(series.note,
                 std::to_string(files.skipped) + " other file(s) in the folder skipped");
  return series;
}

}  // namespace sw::volume
