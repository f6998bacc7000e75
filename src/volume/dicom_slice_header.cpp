#include "volume/dicom_slice_header.h"

#include <gdcmJPEG2000Codec.h>
#include <gdcmJPEGCodec.h>
#include <gdcmJPEGLSCodec.h>
#include <gdcmRLECodec.h>
#include <gdcmReader.h>
#include <gdcmStringFilter.h>
#include <gdcmTrace.h>
#include <gdcmUIDs.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <memory>
#include <mutex>
#include <vector>

#include "core/error.h"
#include "core/parse.h"
#include "volume/memory_budget.h"

namespace sw::volume {

namespace {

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

  // Reads up to the Pixel Data element, not into it (the element is in the skip set: without
  // that, GDCM reads it too). False for a file GDCM cannot parse or one without Rows (not an
  // image).
  bool read(uint64_t fileSize) {
    mFileSize = fileSize;
    mReader.SetFileName(mPath.c_str());
    const gdcm::Tag pixelData(kPixelDataGroup, 0x0010);
    if (!mReader.ReadUpToTag(pixelData, {pixelData})) return false;
    mPixelDataOffset = mReader.GetStreamCurrentPosition();
    mFilter.SetFile(mReader.GetFile());
    return has(kRows);
  }
  // Bytes from the start of the Pixel Data value (where GDCM stops, having read the element's
  // tag, VR and length) to the end of the file.
  uint64_t pixelDataBytes() const {
    return mFileSize > mPixelDataOffset ? mFileSize - mPixelDataOffset : 0;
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
  uint64_t mFileSize = 0;
  uint64_t mPixelDataOffset = 0;
  gdcm::Reader mReader;
  gdcm::StringFilter mFilter;
};

glm::dvec3 vec3(const std::vector<double>& v, size_t first) {
  return {v[first], v[first + 1], v[first + 2]};
}

std::string vecText(const glm::dvec3& v) {
  return "(" + shortestText(v.x) + ", " + shortestText(v.y) + ", " + shortestText(v.z) + ")";
}

void readDirections(const SliceHeader& h, DicomSliceFormat& f) {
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

void readTransferSyntax(const SliceHeader& h, DicomSliceFormat& f) {
  const gdcm::TransferSyntax& ts = h.file().GetHeader().GetDataSetTransferSyntax();
  f.transferSyntax = static_cast<int>(gdcm::TransferSyntax::TSType(ts));
  if (ts == gdcm::TransferSyntax::TS_END)
    fail(h.path(),
         "a transfer syntax GDCM does not know; convert the series to an "
         "uncompressed one");
  f.transferSyntaxName = transferSyntaxText(ts);
  if (!decodable(ts))
    fail(h.path(), "GDCM cannot decode the transfer syntax " + f.transferSyntaxName +
                       "; convert the series to an uncompressed one");
}

void readPixelFormat(const SliceHeader& h, DicomSliceFormat& f) {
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

DicomSliceFormat readFormat(const SliceHeader& h) {
  DicomSliceFormat f;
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

// The header of one file, or nullptr for a file that is not a DICOM image.
std::unique_ptr<SliceHeader> readHeader(const std::string& path, const LoadOptions& options) {
  const uint64_t limit = std::min(options.memoryBudgetBytes, kMaxDicomFileBytes);
  const uint64_t size = regularFileSize(path);
  if (size > limit)
    fail(path, "the file is " + bytesText(size) + ", more than one slice may take (" +
                   bytesText(limit) + ": the memory budget, at most 1 GiB)");
  auto header = std::make_unique<SliceHeader>(path);
  if (!header->read(size)) return nullptr;
  return header;
}

void readRescale(const SliceHeader& h, DicomSlice& slice) {
  slice.slope = h.firstDecimal(kSlope, 1.0);
  slice.intercept = h.firstDecimal(kIntercept, 0.0);
  if (slice.slope == 0.0) fail(h.path(), tagText(kSlope) + " is 0");
}

void readWindow(const SliceHeader& h, DicomSliceHeader& out) {
  if (!h.has(kWindowCenter) || !h.has(kWindowWidth)) return;
  const double width = h.firstDecimal(kWindowWidth, 0.0);
  if (!(width > 0.0)) {
    out.windowNote = "Window Width " + shortestText(width) + " ignored";
    return;
  }
  out.window = VolumeWindow{h.firstDecimal(kWindowCenter, 0.0), width};
}

// Spacing Between Slices, else Slice Thickness, else 0.
double headerSliceSpacing(const SliceHeader& h) {
  for (const TagName& t : {kSliceSpacing, kSliceThickness}) {
    const double value = h.firstDecimal(t, 0.0);
    if (value > 0.0) return value;
  }
  return 0.0;
}

// GDCM decodes uncompressed pixel data that the file cuts short as a zero-filled image (with a
// warning only), so the length is checked here, from the file's size: what follows the start
// of the Pixel Data value must hold the image. Encapsulated (compressed) data has no plain
// length; its codecs fail on a short stream.
void checkPixelDataLength(const SliceHeader& h, const DicomSliceFormat& f) {
  const gdcm::TransferSyntax ts(static_cast<gdcm::TransferSyntax::TSType>(f.transferSyntax));
  if (ts.IsEncapsulated()) return;
  const uint64_t image = static_cast<uint64_t>(f.columns * f.rows * (f.bitsAllocated / 8));
  if (h.pixelDataBytes() < image)
    fail(h.path(), "truncated pixel data: the file holds " + std::to_string(h.pixelDataBytes()) +
                       " bytes of it, the image needs " + std::to_string(image));
}

}  // namespace

void silenceGdcm() {
  static std::once_flag once;
  std::call_once(once, [] {
    gdcm::Trace::DebugOff();
    gdcm::Trace::WarningOff();
    gdcm::Trace::ErrorOff();
  });
}

DicomFile readDicomFile(const std::string& path, const LoadOptions& options) {
  silenceGdcm();
  DicomFile file;
  file.path = path;
  const auto h = readHeader(path, options);
  if (!h) return file;
  file.image = true;
  file.seriesUid = h->required(kSeriesUid);
  try {
    DicomSliceHeader header;
    header.format = readFormat(*h);
    checkPixelDataLength(*h, header.format);
    header.slice = DicomSlice{path, vec3(h->decimals(kPosition, 3), 0)};
    readRescale(*h, header.slice);
    readWindow(*h, header);
    header.sliceSpacing = headerSliceSpacing(*h);
    file.header = std::move(header);
  } catch (const Error& e) {
    file.error = e.what();
  }
  return file;
}

StoredType storedTypeOf(const DicomSliceFormat& f) {
  const bool sign = f.pixelRepresentation == 1;
  if (f.bitsAllocated == 8) return sign ? StoredType::kInt8 : StoredType::kUint8;
  if (f.bitsAllocated == 16) return sign ? StoredType::kInt16 : StoredType::kUint16;
  return sign ? StoredType::kInt32 : StoredType::kUint32;
}

}  // namespace sw::volume
