// NIfTI single-file reader (.nii, .nii.gz), after the header definitions nifti1.h
// (nifti.nimh.nih.gov/nifti-1) and nifti2.h (nifti.nimh.nih.gov/nifti-2). sizeof_hdr decides
// the version (348: NIfTI-1, 540: NIfTI-2, whose dims and offset are 64-bit and whose
// pixdim and transforms are float64) and the byte order; the samples start at vox_offset in
// the file, or in the decoded stream when the whole file is gzip (detected by its magic
// bytes, not its name). A 4-D series (dim[4] > 1) stores its volumes one after the other.
// qform/sform, units and scl_slope/scl_inter are reported in Volume::info, never applied
// (docs/rendering-contract.md: voxel axes are world axes, scalars are normalised by type).

#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "volume/byte_order.h"
#include "volume/formats.h"
#include "volume/sample_reader.h"
#include "volume/volume_loader.h"

namespace sw::volume {

namespace {

constexpr size_t kNifti1Bytes = 348;
constexpr size_t kNifti2Bytes = 540;
// The smallest vox_offset: the header and the 4-byte extension flag after it.
constexpr int64_t kMinVoxOffset1 = 352;
constexpr int64_t kMinVoxOffset2 = 544;
// Larger offsets cannot be a real header plus extensions; they also keep the cast exact.
constexpr double kMaxVoxOffset = 1099511627776.0;  // 2^40

// Byte offsets of the nifti_1_header fields used here.
namespace v1 {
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
}  // namespace v1

// Byte offsets of the nifti_2_header fields (nifti2.h): the same fields, 64-bit wide.
namespace v2 {
constexpr size_t kMagic = 4;
constexpr size_t kDatatype = 12;
constexpr size_t kDim = 16;
constexpr size_t kPixdim = 104;
constexpr size_t kVoxOffset = 168;
constexpr size_t kSclSlope = 176;
constexpr size_t kSclInter = 184;
constexpr size_t kQformCode = 344;
constexpr size_t kSformCode = 348;
constexpr size_t kQuatern = 352;  // quatern_b, c, d, then qoffset_x, y, z
constexpr size_t kSrow = 400;     // srow_x[4], srow_y[4], srow_z[4]
constexpr size_t kXyztUnits = 500;
}  // namespace v2

// The fields this reader uses, whichever version held them.
struct NiftiHeader {
  int version = 1;
  ByteOrder order = ByteOrder::kLittle;
  int64_t dim[8] = {};
  int datatype = 0;
  double pixdim[8] = {};
  double voxOffset = 0.0;
  double sclSlope = 0.0, sclInter = 0.0;
  int xyztUnits = 0;
  int qformCode = 0, sformCode = 0;
  double quatern[6] = {};  // quatern_b, c, d, qoffset_x, y, z
  double srow[12] = {};
};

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

std::string numbers(const double* values, int count) {
  std::string text = "(";
  for (int i = 0; i < count; ++i) text += (i ? "," : "") + number(values[i]);
  return text + ")";
}

template <class T>
T load(const std::vector<unsigned char>& bytes, size_t offset, ByteOrder order) {
  return loadValue<T>(bytes.data() + offset, order);
}

// The NIfTI-1 fields: 16-bit dims, float32 pixdim and transforms.
NiftiHeader parseNifti1(const std::vector<unsigned char>& b, ByteOrder order) {
  NiftiHeader h;
  h.version = 1;
  h.order = order;
  for (size_t i = 0; i < 8; ++i) {
    h.dim[i] = load<int16_t>(b, v1::kDim + 2 * i, order);
    h.pixdim[i] = load<float>(b, v1::kPixdim + 4 * i, order);
  }
  h.datatype = load<int16_t>(b, v1::kDatatype, order);
  h.voxOffset = load<float>(b, v1::kVoxOffset, order);
  h.sclSlope = load<float>(b, v1::kSclSlope, order);
  h.sclInter = load<float>(b, v1::kSclInter, order);
  h.xyztUnits = b[v1::kXyztUnits];
  h.qformCode = load<int16_t>(b, v1::kQformCode, order);
  h.sformCode = load<int16_t>(b, v1::kSformCode, order);
  for (size_t i = 0; i < 6; ++i) h.quatern[i] = load<float>(b, v1::kQuatern + 4 * i, order);
  for (size_t i = 0; i < 12; ++i) h.srow[i] = load<float>(b, v1::kSrow + 4 * i, order);
  return h;
}

// The NIfTI-2 fields: 64-bit dims and offset, float64 pixdim and transforms.
NiftiHeader parseNifti2(const std::vector<unsigned char>& b, ByteOrder order) {
  NiftiHeader h;
  h.version = 2;
  h.order = order;
  for (size_t i = 0; i < 8; ++i) {
    h.dim[i] = load<int64_t>(b, v2::kDim + 8 * i, order);
    h.pixdim[i] = load<double>(b, v2::kPixdim + 8 * i, order);
  }
  h.datatype = load<int16_t>(b, v2::kDatatype, order);
  const int64_t voxOffset = load<int64_t>(b, v2::kVoxOffset, order);
  // Beyond kMaxVoxOffset (and so exactly representable) or negative: refused alike.
  h.voxOffset =
      voxOffset < 0 || voxOffset > int64_t{1} << 41 ? -1.0 : static_cast<double>(voxOffset);
  h.sclSlope = load<double>(b, v2::kSclSlope, order);
  h.sclInter = load<double>(b, v2::kSclInter, order);
  h.xyztUnits = load<int32_t>(b, v2::kXyztUnits, order);
  h.qformCode = load<int32_t>(b, v2::kQformCode, order);
  h.sformCode = load<int32_t>(b, v2::kSformCode, order);
  for (size_t i = 0; i < 6; ++i) h.quatern[i] = load<double>(b, v2::kQuatern + 8 * i, order);
  for (size_t i = 0; i < 12; ++i) h.srow[i] = load<double>(b, v2::kSrow + 8 * i, order);
  return h;
}

std::string orientationText(const NiftiHeader& h) {
  std::string text;
  if (h.qformCode > 0)
    appendClause(text, "qform_code " + std::to_string(h.qformCode) + " (" + xformName(h.qformCode) +
                           "): quatern " + numbers(h.quatern, 3) + ", qoffset " +
                           numbers(h.quatern + 3, 3) + ", qfac " +
                           number(h.pixdim[0] < 0.0 ? -1.0 : 1.0));
  if (h.sformCode > 0)
    appendClause(text, "sform_code " + std::to_string(h.sformCode) + " (" + xformName(h.sformCode) +
                           "): srow_x " + numbers(h.srow, 4) + ", srow_y " +
                           numbers(h.srow + 4, 4) + ", srow_z " + numbers(h.srow + 8, 4));
  if (text.empty()) text = "no qform or sform (qform_code and sform_code are 0)";
  return text + " (reported, not applied)";
}

// The voxel-to-RAS map nifti1.h defines: the sform when sform_code > 0, else the qform when
// qform_code > 0 (pixdim as loaded, qfac the sign of pixdim[0]), else none. Scaled to mm
// where xyzt_units says metres or micrometres.
std::optional<RasFromVoxel> niftiRasFromVoxel(const NiftiHeader& h, const glm::dvec3& spacing) {
  RasFromVoxel map;
  if (h.sformCode > 0) {
    for (int row = 0; row < 3; ++row) {
      for (int axis = 0; axis < 3; ++axis) map.axes[axis][row] = h.srow[4 * row + axis];
      map.originRas[row] = h.srow[4 * row + 3];
    }
  } else if (h.qformCode > 0) {
    map = niftiQuaternionForm(glm::dvec3(h.quatern[0], h.quatern[1], h.quatern[2]),
                              glm::dvec3(h.quatern[3], h.quatern[4], h.quatern[5]), spacing,
                              h.pixdim[0] < 0.0 ? -1.0 : 1.0);
  } else {
    return std::nullopt;
  }
  const int unit = h.xyztUnits & 7;
  const double mm = unit == 1 ? 1000.0 : (unit == 3 ? 0.001 : 1.0);
  map.axes *= mm;
  map.originRas *= mm;
  for (int axis = 0; axis < 3; ++axis)
    for (int row = 0; row < 3; ++row)
      if (!std::isfinite(map.axes[axis][row])) return std::nullopt;
  return map;
}

// sizeof_hdr decides the version (348 or 540) and the byte order it is stored in.
int headerVersion(const std::vector<unsigned char>& bytes, const std::string& path,
                  ByteOrder& order) {
  if (bytes.size() < 4)
    fail(path, "truncated header: expected " + std::to_string(kNifti1Bytes) +
                   " bytes of NIfTI-1 header, found " + std::to_string(bytes.size()));
  const int32_t little = loadValue<int32_t>(bytes.data(), ByteOrder::kLittle);
  const int32_t big = loadValue<int32_t>(bytes.data(), ByteOrder::kBig);
  for (const ByteOrder candidate : {ByteOrder::kBig, ByteOrder::kLittle}) {
    order = candidate;
    const int32_t size = candidate == ByteOrder::kBig ? big : little;
    if (size == static_cast<int32_t>(kNifti1Bytes)) return 1;
    if (size == static_cast<int32_t>(kNifti2Bytes)) return 2;
  }
  fail(path, "bad magic: not a NIfTI file (sizeof_hdr is " + std::to_string(little) +
                 ", expected 348 for NIfTI-1 or 540 for NIfTI-2)");
}

void checkMagic1(const unsigned char* magic, const std::string& path) {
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

// "n+2\0" then "\r\n\032\n", which shows a file mangled by a text-mode transfer.
void checkMagic2(const unsigned char* magic, const std::string& path) {
  static const unsigned char kSingle[8] = {'n', '+', '2', 0, '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(magic, "ni2\0", 4) == 0)
    fail(path,
         "this is the header of a NIfTI-2 .hdr/.img pair (magic 'ni2'); use the "
         "single-file .nii form");
  if (std::memcmp(magic, kSingle, 8) != 0)
    fail(path, "bad magic '" + printableExcerpt(magic, 8) +
                   "': not a single-file NIfTI-2 image (expected 'n+2\\x00\\r\\n\\x1a\\n')");
}

// Reads and checks the header (348 or 540 bytes) at the start of the (decoded) file.
NiftiHeader readHeader(const std::string& path, bool gzip) {
  const std::vector<unsigned char> bytes = readPrefix(path, gzip, kNifti2Bytes);
  ByteOrder order = ByteOrder::kLittle;
  const int version = headerVersion(bytes, path, order);
  const size_t size = version == 1 ? kNifti1Bytes : kNifti2Bytes;
  if (bytes.size() < size)
    fail(path, "truncated header: expected " + std::to_string(size) + " bytes of NIfTI-" +
                   std::to_string(version) + " header, found " + std::to_string(bytes.size()));
  if (version == 1) {
    checkMagic1(bytes.data() + v1::kMagic, path);
    return parseNifti1(bytes, order);
  }
  checkMagic2(bytes.data() + v2::kMagic, path);
  return parseNifti2(bytes, order);
}

// dim[0] (the rank, 1 to 7) and the sizes of the first three axes into dims, the fourth's
// into timepoints; any further axis must have size 1.
int readDims(const NiftiHeader& h, const std::string& path, int64_t (&dims)[3],
             int64_t& timepoints) {
  const int64_t rank = h.dim[0];
  if (rank < 1 || rank > 7)
    fail(path, "dim[0] is " + std::to_string(rank) + ", expected 1 to 7 (a corrupt header?)");
  timepoints = 1;
  for (int i = 1; i <= rank; ++i) {
    const int64_t size = h.dim[i];
    if (size < 1)
      fail(path,
           "dim[" + std::to_string(i) + "] is " + std::to_string(size) + ", must be at least 1");
    if (i <= 3) {
      dims[i - 1] = size;
    } else if (i == 4) {
      timepoints = size;
    } else if (size != 1) {
      fail(path, "only 3-D volumes and 4-D series are supported: dim[" + std::to_string(i) +
                     "] is " + std::to_string(size) + " (a vector or multi-echo image?)");
    }
  }
  return static_cast<int>(rank);
}

const Datatype& readDatatype(const NiftiHeader& h, const std::string& path) {
  const int code = h.datatype;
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

glm::dvec3 readSpacing(const NiftiHeader& h, const std::string& path, int rank) {
  double spacing[3] = {1.0, 1.0, 1.0};
  for (int i = 1; i <= 3; ++i) {
    const double pixdim = std::fabs(h.pixdim[i]);
    const bool valid = std::isfinite(pixdim) && pixdim > 0.0;
    if (i <= rank && !valid)
      fail(path, "pixdim[" + std::to_string(i) + "] is " + number(pixdim) +
                     "; voxel spacing must be non-zero and finite");
    // A missing axis (dim[0] < 3) keeps a valid slice thickness, else spacing 1.
    if (valid) spacing[i - 1] = pixdim;
  }
  return glm::dvec3(spacing[0], spacing[1], spacing[2]);
}

double readVoxOffset(const NiftiHeader& h, const std::string& path) {
  const int64_t least = h.version == 1 ? kMinVoxOffset1 : kMinVoxOffset2;
  const double voxOffset = h.voxOffset;
  if (!(voxOffset >= static_cast<double>(least)) || voxOffset > kMaxVoxOffset ||
      voxOffset != std::floor(voxOffset))
    fail(path, "vox_offset is " + number(voxOffset) +
                   ", expected a whole number of bytes, at least " + std::to_string(least));
  return voxOffset;
}

// The spatial unit and a scaling that is not the identity, reported, never applied.
std::string unitsAndScalingNote(const NiftiHeader& h) {
  std::string note;
  if (h.version == 2) note = "NIfTI-2";
  if (const char* unit = spaceUnitName(h.xyztUnits))
    appendClause(note, std::string("spacing in ") + unit);
  const double slope = h.sclSlope;
  const double inter = h.sclInter;
  if (slope != 0.0 && (slope != 1.0 || inter != 0.0))
    appendClause(note,
                 "scl_slope " + number(slope) + ", scl_inter " + number(inter) + " (not applied)");
  return note;
}

}  // namespace

VolumeDescription describeNifti(const std::string& path, const LoadOptions& options) {
  const bool gzip = hasGzipMagic(path);
  const NiftiHeader h = readHeader(path, gzip);
  int64_t dims[3] = {1, 1, 1};
  int64_t timepoints = 1;
  const int rank = readDims(h, path, dims, timepoints);
  const Datatype& datatype = readDatatype(h, path);
  const glm::dvec3 spacing = readSpacing(h, path, rank);
  const double voxOffset = readVoxOffset(h, path);

  SampleLayout layout;
  layout.type = datatype.type;
  layout.order = h.order;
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
  const uint64_t volumeBytes = storedSampleBytes(layout, options, path);
  std::string note = unitsAndScalingNote(h);
  const std::string timepoint =
      selectTimepoint(source, volumeBytes, timepoints, options.timepoint, path);
  if (!timepoint.empty()) appendClause(note, timepoint);
  VolumeDescription description =
      describeSamples(path, "nifti", source, layout, options, orientationText(h), note);
  description.timepoints = timepoints;
  description.info.rasFromVoxel = niftiRasFromVoxel(h, spacing);
  return description;
}

Volume readNifti(const std::string& path, const LoadOptions& options) {
  return readVolume(describeNifti(path, options), options);
}

}  // namespace sw::volume
