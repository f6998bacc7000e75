// NIfTI-1 single-file reader (.nii, .nii.gz), after the NIfTI-1 header definition nifti1.h
// (nifti.nimh.nih.gov/nifti-1). The 348-byte header is little or big endian, which
// sizeof_hdr == 348 decides; the samples start at vox_offset in the file, or in the decoded
// stream when the whole file is gzip (detected by its magic bytes, not its name).
// qform/sform, units and scl_slope/scl_inter are reported in Volume::info, never applied
// (docs/rendering-contract.md: voxel axes are world axes, scalars are normalised by type).

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "core/error.h"
#include "volume/byte_order.h"
#include "volume/formats.h"
#include "volume/sample_reader.h"
#include "volume/volume_loader.h"

namespace sw::volume {

namespace {

constexpr size_t kHeaderBytes = 348;
constexpr int32_t kNifti2HeaderBytes = 540;
constexpr double kMinVoxOffset = 352.0;  // header + the 4-byte extension flag
// Larger offsets cannot be a real header plus extensions; they also keep the cast exact.
constexpr double kMaxVoxOffset = 1099511627776.0;  // 2^40

// Byte offsets of the nifti_1_header fields used here.
constexpr size_t kDim = 40;
constexpr size_t kDatatype = 70;
constexpr size_t kPixdim = 76;
constexpr size_t kVoxOffset = 108;
constexpr size_t kSclSlope = 112;
constexpr size_t kSclInter = 116;
constexpr size_t kXyztUnits = 123;
constexpr size_t kQformCode = 252;
constexpr size_t kSformCode = 254;
constexpr size_t kQuatern = 256;  // quatern_b, c, d, then qoffset_x, y, z
constexpr size_t kSrow = 280;     // srow_x[4], srow_y[4], srow_z[4]
constexpr size_t kMagic = 344;

struct Datatype {
  int code;
  const char* name;
  bool supported;
  StoredType type;
};

constexpr Datatype kDatatypes[] = {
    {2, "uint8", true, StoredType::kUint8},
    {512, "uint16", true, StoredType::kUint16},
    {16, "float32", true, StoredType::kFloat32},
    {256, "int8", true, StoredType::kInt8},
    {4, "int16", true, StoredType::kInt16},
    {8, "int32", true, StoredType::kInt32},
    {768, "uint32", true, StoredType::kUint32},
    {64, "float64", true, StoredType::kFloat64},
    {0, "unknown", false, StoredType::kUint8},
    {1, "binary", false, StoredType::kUint8},
    {32, "complex64", false, StoredType::kUint8},
    {128, "RGB24", false, StoredType::kUint8},
    {1024, "int64", false, StoredType::kUint8},
    {1280, "uint64", false, StoredType::kUint8},
    {1536, "float128", false, StoredType::kUint8},
    {1792, "complex128", false, StoredType::kUint8},
    {2048, "complex256", false, StoredType::kUint8},
    {2304, "RGBA32", false, StoredType::kUint8},
};

const char* xformName(int code) {
  switch (code) {
    case 1:
      return "scanner";
    case 2:
      return "aligned";
    case 3:
      return "talairach";
    case 4:
      return "mni_152";
    default:
      return "unknown";
  }
}

const char* spaceUnitName(int units) {
  switch (units & 0x07) {
    case 1:
      return "m";
    case 2:
      return "mm";
    case 3:
      return "um";
    default:
      return nullptr;
  }
}

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

class HeaderView {
 public:
  HeaderView(const unsigned char* bytes, ByteOrder order) : mBytes(bytes), mOrder(order) {}
  int16_t i16(size_t offset) const { return loadValue<int16_t>(mBytes + offset, mOrder); }
  double f32(size_t offset) const {
    return static_cast<double>(loadValue<float>(mBytes + offset, mOrder));
  }
  std::string floats(size_t offset, int count) const {
    std::string text = "(";
    for (int i = 0; i < count; ++i)
      text += (i ? "," : "") + number(f32(offset + 4 * static_cast<size_t>(i)));
    return text + ")";
  }

 private:
  const unsigned char* mBytes;
  ByteOrder mOrder;
};

std::string orientationText(const HeaderView& h) {
  std::string text;
  const int qform = h.i16(kQformCode);
  const int sform = h.i16(kSformCode);
  if (qform > 0)
    appendClause(text, "qform_code " + std::to_string(qform) + " (" + xformName(qform) +
                           "): quatern " + h.floats(kQuatern, 3) + ", qoffset " +
                           h.floats(kQuatern + 12, 3) + ", qfac " +
                           number(h.f32(kPixdim) < 0.0 ? -1.0 : 1.0));
  if (sform > 0)
    appendClause(text, "sform_code " + std::to_string(sform) + " (" + xformName(sform) +
                           "): srow_x " + h.floats(kSrow, 4) + ", srow_y " +
                           h.floats(kSrow + 16, 4) + ", srow_z " + h.floats(kSrow + 32, 4));
  if (text.empty()) text = "no qform or sform (qform_code and sform_code are 0)";
  return text + " (reported, not applied)";
}

// The header's byte order, which sizeof_hdr == 348 decides.
ByteOrder headerOrder(const std::vector<unsigned char>& bytes, const std::string& path) {
  const int32_t little = loadValue<int32_t>(bytes.data(), ByteOrder::kLittle);
  const int32_t big = loadValue<int32_t>(bytes.data(), ByteOrder::kBig);
  if (big == static_cast<int32_t>(kHeaderBytes)) return ByteOrder::kBig;
  if (little == static_cast<int32_t>(kHeaderBytes)) return ByteOrder::kLittle;
  if (little == kNifti2HeaderBytes || big == kNifti2HeaderBytes)
    fail(path, "NIfTI-2 files (sizeof_hdr 540) are not supported; save it as NIfTI-1");
  fail(path, "bad magic: not a NIfTI-1 file (sizeof_hdr is " + std::to_string(little) +
                 ", expected 348)");
}

void checkMagic(const unsigned char* magic, const std::string& path) {
  if (std::memcmp(magic, "ni1\0", 4) == 0)
    fail(path,
         "this is the header of a NIfTI-1 .hdr/.img pair (magic 'ni1'); use the "
         "single-file .nii form (for example: nifti_tool -copy_im, or fslchfiletype "
         "NIFTI)");
  if (std::memcmp(magic, "n+1\0", 4) != 0)
    fail(path, "bad magic '" + printableExcerpt(magic, 4) +
                   "': not a single-file NIfTI-1 image (expected 'n+1'; ANALYZE 7.5 is not "
                   "supported)");
}

// dim[0] (the rank, 1 to 7) and the sizes of the first three axes into dims; any further
// axis must have size 1.
int readDims(const HeaderView& h, const std::string& path, int64_t (&dims)[3]) {
  const int rank = h.i16(kDim);
  if (rank < 1 || rank > 7)
    fail(path, "dim[0] is " + std::to_string(rank) + ", expected 1 to 7 (a corrupt header?)");
  for (int i = 1; i <= rank; ++i) {
    const int size = h.i16(kDim + 2 * static_cast<size_t>(i));
    if (size < 1)
      fail(path,
           "dim[" + std::to_string(i) + "] is " + std::to_string(size) + ", must be at least 1");
    if (i <= 3) {
      dims[i - 1] = size;
    } else if (size != 1) {
      fail(path, "only 3-D volumes are supported: dim[" + std::to_string(i) + "] is " +
                     std::to_string(size) + " (a time series or vector image?)");
    }
  }
  return rank;
}

const Datatype& readDatatype(const HeaderView& h, const std::string& path) {
  const int code = h.i16(kDatatype);
  const Datatype* datatype = nullptr;
  for (const Datatype& candidate : kDatatypes)
    if (candidate.code == code) datatype = &candidate;
  if (!datatype || !datatype->supported)
    fail(path, "unsupported datatype " + std::to_string(code) + " (" +
                   (datatype ? datatype->name : "unknown") +
                   "; supported: uint8, uint16, float32, and int8, int16, int32, uint32, "
                   "float64 converted to float32)");
  return *datatype;
}

glm::dvec3 readSpacing(const HeaderView& h, const std::string& path, int rank) {
  double spacing[3] = {1.0, 1.0, 1.0};
  for (int i = 1; i <= 3; ++i) {
    const double pixdim = std::fabs(h.f32(kPixdim + 4 * static_cast<size_t>(i)));
    const bool valid = std::isfinite(pixdim) && pixdim > 0.0;
    if (i <= rank && !valid)
      fail(path, "pixdim[" + std::to_string(i) + "] is " + number(pixdim) +
                     "; voxel spacing must be non-zero and finite");
    // A missing axis (dim[0] < 3) keeps a valid slice thickness, else spacing 1.
    if (valid) spacing[i - 1] = pixdim;
  }
  return glm::dvec3(spacing[0], spacing[1], spacing[2]);
}

double readVoxOffset(const HeaderView& h, const std::string& path) {
  const double voxOffset = h.f32(kVoxOffset);
  if (!(voxOffset >= kMinVoxOffset) || voxOffset > kMaxVoxOffset ||
      voxOffset != std::floor(voxOffset))
    fail(path,
         "vox_offset is " + number(voxOffset) + ", expected a whole number of bytes, at least 352");
  return voxOffset;
}

// The spatial unit and a scaling that is not the identity, reported, never applied.
std::string unitsAndScalingNote(const HeaderView& h, const std::vector<unsigned char>& bytes) {
  std::string note;
  const int units = bytes[kXyztUnits];
  if (const char* unit = spaceUnitName(units))
    appendClause(note, std::string("spacing in ") + unit);
  const double slope = h.f32(kSclSlope);
  const double inter = h.f32(kSclInter);
  if (slope != 0.0 && (slope != 1.0 || inter != 0.0))
    appendClause(note,
                 "scl_slope " + number(slope) + ", scl_inter " + number(inter) + " (not applied)");
  return note;
}

}  // namespace

VolumeDescription describeNifti(const std::string& path, const LoadOptions& options) {
  const bool gzip = hasGzipMagic(path);
  const std::vector<unsigned char> bytes = readPrefix(path, gzip, kHeaderBytes);
  if (bytes.size() < kHeaderBytes)
    fail(path, "truncated header: expected " + std::to_string(kHeaderBytes) +
                   " bytes of NIfTI-1 header, found " + std::to_string(bytes.size()));
  const ByteOrder order = headerOrder(bytes, path);
  const HeaderView h(bytes.data(), order);
  checkMagic(bytes.data() + kMagic, path);
  int64_t dims[3] = {1, 1, 1};
  const int rank = readDims(h, path, dims);
  const Datatype& datatype = readDatatype(h, path);
  const glm::dvec3 spacing = readSpacing(h, path, rank);
  const double voxOffset = readVoxOffset(h, path);

  SampleLayout layout;
  layout.type = datatype.type;
  layout.order = order;
  layout.dims = Dims{dims[0], dims[1], dims[2]};
  layout.spacing = spacing;
  SampleSource source;
  source.path = path;
  source.gzip = gzip;
  if (gzip) {
    source.skip = static_cast<uint64_t>(voxOffset);
  } else {
    source.offset = static_cast<uint64_t>(voxOffset);
    source.exactSize = true;
  }
  return describeSamples(path, "nifti", source, layout, options, orientationText(h),
                         unitsAndScalingNote(h, bytes));
}

Volume readNifti(const std::string& path, const LoadOptions& options) {
  return readVolume(describeNifti(path, options), options);
}

}  // namespace sw::volume
