// MetaImage reader (ITK's MetaIO format, itk.org/Wiki/ITK/MetaIO/Documentation): a text header
// of "Key = Value" lines ending with ElementDataFile, which is LOCAL (the samples follow that
// line in the same file, .mha) or the name of the file that holds them (.mhd). Samples are
// raw or one zlib stream (CompressedData = True), in the byte order ElementByteOrderMSB (or
// its synonym BinaryDataByteOrderMSB) says. NDims 4 is a series of volumes along the last
// axis. TransformMatrix, Offset, CenterOfRotation and AnatomicalOrientation are reported in
// Volume::info.orientation, never applied (docs/rendering-contract.md). Limits as for NRRD:
// the header is at most 1 MiB, a detached file lies in the header's folder.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/parse.h"
#include "volume/detached_data_file.h"
#include "volume/formats.h"
#include "volume/header_text.h"
#include "volume/sample_reader.h"
#include "volume/volume_loader.h"

namespace sw::volume {

namespace {

constexpr size_t kMaxHeaderBytes = size_t{1} << 20;

struct Field {
  std::string value;
  int line = 0;
};

// The header's fields by lowercased key, and the byte after the ElementDataFile line.
struct MetaHeader {
  std::string path;
  std::map<std::string, Field> fields;
  uint64_t dataStart = 0;

  const Field* find(const std::string& key) const {
    const auto found = fields.find(lowercase(key));
    return found == fields.end() ? nullptr : &found->second;
  }
  const Field& required(const std::string& key) const {
    if (const Field* field = find(key)) return *field;
    fail(path, "missing required field '" + key + "'");
  }
  std::string at(const Field& field, const std::string& key) const {
    return path + ":" + std::to_string(field.line) + ": " + key;
  }
};

// One "Key = Value" line into the header; false once ElementDataFile, the last line, is read.
bool addLine(MetaHeader& header, std::string_view line, int lineNumber) {
  const std::string where = header.path + ":" + std::to_string(lineNumber);
  if (trim(line).empty()) return true;
  const size_t equals = line.find('=');
  if (equals == std::string_view::npos || trim(line.substr(0, equals)).empty())
    fail(where, "malformed header line '" + printableExcerpt(line.data(), line.size()) +
                    "' (expected 'Key = Value'; is this a MetaImage file?)");
  const std::string key = lowercase(trim(line.substr(0, equals)));
  Field field{std::string(trim(line.substr(equals + 1))), lineNumber};
  if (header.fields.count(key))
    fail(where, "field '" + std::string(trim(line.substr(0, equals))) +
                    "' given twice (first on line " + std::to_string(header.fields[key].line) +
                    ")");
  header.fields.emplace(key, std::move(field));
  return key != "elementdatafile";
}

MetaHeader scanHeader(const std::string& path) {
  const std::vector<unsigned char> bytes = readPrefix(path, false, kMaxHeaderBytes + 1);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  if (bytes.empty()) fail(path, "empty file, not a MetaImage file");
  MetaHeader header;
  header.path = path;
  size_t pos = 0;
  for (int lineNumber = 1; pos < text.size(); ++lineNumber) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos || end > kMaxHeaderBytes) {
      if (bytes.size() > kMaxHeaderBytes)
        fail(path, "header longer than 1 MiB without the ElementDataFile line that ends it");
      end = text.size();  // a detached header's last line may lack its newline
    }
    std::string_view line = text.substr(pos, end - pos);
    pos = std::min(text.size(), end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (!addLine(header, line, lineNumber)) {
      header.dataStart = pos;
      return header;
    }
  }
  fail(path,
       "missing required field 'ElementDataFile' (it ends the header and says where "
       "the samples are)");
}

bool readBool(const MetaHeader& header, const std::string& key, bool fallback) {
  const Field* field = header.find(key);
  if (!field) return fallback;
  const std::string value = lowercase(field->value);
  if (value == "true" || value == "1") return true;
  if (value == "false" || value == "0") return false;
  fail(header.at(*field, key), "expected True or False, got '" + field->value + "'");
}

int64_t readInt(const MetaHeader& header, const Field& field, const std::string& key, int64_t min) {
  const int64_t value = parseInt(field.value, header.at(field, key));
  if (value < min)
    fail(header.at(field, key),
         "must be at least " + std::to_string(min) + ", got " + std::to_string(value));
  return value;
}

StoredType readElementType(const MetaHeader& header) {
  static const std::map<std::string, StoredType> kTypes = {
      {"MET_UCHAR", StoredType::kUint8},   {"MET_CHAR", StoredType::kInt8},
      {"MET_USHORT", StoredType::kUint16}, {"MET_SHORT", StoredType::kInt16},
      {"MET_UINT", StoredType::kUint32},   {"MET_INT", StoredType::kInt32},
      {"MET_FLOAT", StoredType::kFloat32}, {"MET_DOUBLE", StoredType::kFloat64},
  };
  const Field& field = header.required("ElementType");
  const auto found = kTypes.find(field.value);
  if (found == kTypes.end())
    fail(header.at(field, "ElementType"),
         "unsupported element type '" + field.value +
             "' (supported: MET_UCHAR, MET_USHORT, MET_FLOAT; MET_CHAR, MET_SHORT, MET_UINT, "
             "MET_INT and MET_DOUBLE convert to float32)");
  return found->second;
}

// NDims, DimSize and ElementSpacing: the first three axes into the layout, the fourth's length
// into timepoints.
void readGeometry(const MetaHeader& header, SampleLayout& layout, int64_t& timepoints) {
  const Field& ndimsField = header.required("NDims");
  const int64_t ndims = parseInt(ndimsField.value, header.at(ndimsField, "NDims"));
  if (ndims < 2 || ndims > 4)
    fail(header.at(ndimsField, "NDims"), "NDims " + std::to_string(ndims) +
                                             " is not supported (2, 3, or 4: a series of "
                                             "volumes along the last axis)");
  const Field& sizeField = header.required("DimSize");
  const auto sizes = words(sizeField.value);
  if (static_cast<int64_t>(sizes.size()) != ndims)
    fail(header.at(sizeField, "DimSize"),
         "expected " + std::to_string(ndims) + " sizes (NDims), got '" + sizeField.value + "'");
  int64_t dims[4] = {1, 1, 1, 1};
  double spacing[4] = {1.0, 1.0, 1.0, 1.0};
  const Field* spacingField = header.find("ElementSpacing");
  const auto spacings = spacingField ? words(spacingField->value) : decltype(sizes){};
  if (spacingField && spacings.size() != sizes.size())
    fail(header.at(*spacingField, "ElementSpacing"), "expected " + std::to_string(ndims) +
                                                         " spacings (NDims), got '" +
                                                         spacingField->value + "'");
  for (size_t axis = 0; axis < sizes.size(); ++axis) {
    dims[axis] = parseInt(sizes[axis], header.at(sizeField, "DimSize"));
    if (dims[axis] < 1)
      fail(header.at(sizeField, "DimSize"),
           "each size must be at least 1, got '" + std::string(sizes[axis]) + "'");
    if (!spacingField) continue;
    spacing[axis] = parseDouble(spacings[axis], header.at(*spacingField, "ElementSpacing"));
    if (!(spacing[axis] > 0.0) || !std::isfinite(spacing[axis]))
      fail(header.at(*spacingField, "ElementSpacing"),
           "spacing '" + std::string(spacings[axis]) + "' must be positive and finite");
  }
  layout.dims = Dims{dims[0], dims[1], dims[2]};
  layout.spacing = glm::dvec3(spacing[0], spacing[1], spacing[2]);
  timepoints = dims[3];
}

ByteOrder readByteOrder(const MetaHeader& header) {
  const bool element = readBool(header, "ElementByteOrderMSB", false);
  const bool binary = readBool(header, "BinaryDataByteOrderMSB", element);
  if (header.find("ElementByteOrderMSB") && element != binary)
    fail(header.at(*header.find("BinaryDataByteOrderMSB"), "BinaryDataByteOrderMSB"),
         "disagrees with ElementByteOrderMSB (they are synonyms)");
  return binary ? ByteOrder::kBig : ByteOrder::kLittle;
}

// What the header says about placing the volume, as text.
std::string orientationText(const MetaHeader& header) {
  std::string text;
  for (const char* key : {"TransformMatrix", "Rotation", "Orientation", "Offset", "Position",
                          "Origin", "CenterOfRotation", "AnatomicalOrientation"})
    if (const Field* field = header.find(key))
      appendClause(text, std::string(key) + " " + field->value);
  return text.empty() ? text : text + " (reported, not applied)";
}

// `count` numbers from the first of `keys` the header has (synonyms), or none.
std::optional<std::vector<double>> readNumbers(const MetaHeader& header,
                                               std::initializer_list<const char*> keys,
                                               size_t count) {
  for (const char* key : keys) {
    const Field* field = header.find(key);
    if (!field) continue;
    const auto parts = words(field->value);
    if (parts.size() != count)
      fail(header.at(*field, key),
           "expected " + std::to_string(count) + " numbers, got '" + field->value + "'");
    std::vector<double> numbers;
    for (const auto part : parts) numbers.push_back(parseDouble(part, header.at(*field, key)));
    return numbers;
  }
  return std::nullopt;
}

// ITK's convention (docs/orientation.md): TransformMatrix lists the direction of each axis in
// turn (axis 0's NDims cosines first), Offset is voxel 0's centre, both in LPS mm; ITK writes
// AnatomicalOrientation from the same matrix, so it is reported, not used. Neither field:
// no orientation.
std::optional<RasFromVoxel> metaRasFromVoxel(const MetaHeader& header, const glm::dvec3& spacing) {
  const size_t n = static_cast<size_t>(
      parseInt(header.required("NDims").value, header.at(header.required("NDims"), "NDims")));
  const auto matrix = readNumbers(header, {"TransformMatrix", "Rotation", "Orientation"}, n * n);
  const auto offset = readNumbers(header, {"Offset", "Position", "Origin"}, n);
  if (!matrix && !offset) return std::nullopt;
  glm::dmat3 axesLps(1.0);
  glm::dvec3 originLps(0.0);
  const int spatial = static_cast<int>(std::min<size_t>(n, 3));
  for (int axis = 0; axis < spatial; ++axis) {
    if (matrix) {
      axesLps[axis] = glm::dvec3(0.0);
      for (int c = 0; c < spatial; ++c)
        axesLps[axis][c] = (*matrix)[static_cast<size_t>(axis) * n + static_cast<size_t>(c)];
    }
    if (offset) originLps[axis] = (*offset)[static_cast<size_t>(axis)];
  }
  for (int axis = 0; axis < 3; ++axis) axesLps[axis] *= spacing[axis];
  return rasFromLps(axesLps, originLps);
}

// The checks on fields that must have one value here.
void checkSupported(const MetaHeader& header) {
  if (const Field* field = header.find("ObjectType"); field && lowercase(field->value) != "image")
    fail(header.at(*field, "ObjectType"),
         "'" + field->value + "' is not an image (expected Image)");
  if (const Field* field = header.find("ElementNumberOfChannels"))
    if (readInt(header, *field, "ElementNumberOfChannels", 1) != 1)
      fail(header.at(*field, "ElementNumberOfChannels"),
           field->value + " channels per voxel: only scalar images (1 channel) are supported");
  if (!readBool(header, "BinaryData", true))
    fail(header.at(*header.find("BinaryData"), "BinaryData"),
         "ASCII sample data is not supported (write the image with BinaryData = True)");
}

// The file holding the samples and where their (maybe compressed) stream starts in it.
std::string dataLocation(const MetaHeader& header, uint64_t& start) {
  const Field& field = header.required("ElementDataFile");
  const std::string where = header.at(field, "ElementDataFile");
  start = header.dataStart;
  if (field.value == "LOCAL") return header.path;
  const auto parts = words(field.value);
  if (parts.empty()) fail(where, "empty file name");
  if (parts[0] == "LIST" || (parts.size() > 1 && parts[0].find('%') != std::string_view::npos))
    fail(where, "'" + field.value +
                    "' splits the samples over several files, which is not supported; join the "
                    "data into one file");
  start = 0;
  return confinedDataFile(header.path, field.value, where, "on line " + std::to_string(field.line));
}

// HeaderSize (bytes before the samples; -1: they end at the end of the file) and
// CompressedData into where the samples are.
SampleSource sampleSource(const MetaHeader& header, const std::string& dataPath, uint64_t start,
                          uint64_t seriesBytes) {
  SampleSource source;
  source.path = dataPath;
  source.gzip = readBool(header, "CompressedData", false);
  const Field* skipField = header.find("HeaderSize");
  const int64_t skip = skipField ? readInt(header, *skipField, "HeaderSize", -1) : 0;
  if (skip == -1 && source.gzip)
    fail(header.at(*skipField, "HeaderSize"),
         "-1 (samples end at the end of the file) is allowed only for uncompressed data");
  const uint64_t fileSize = regularFileSize(dataPath);
  if (skip == -1) {
    if (fileSize < start + seriesBytes)
      fail(dataPath, "truncated data: expected " + std::to_string(seriesBytes) +
                         " bytes of samples, found " +
                         std::to_string(fileSize > start ? fileSize - start : 0));
    source.offset = fileSize - seriesBytes;
    return source;
  }
  source.offset = start + static_cast<uint64_t>(skip);
  source.exactSize = !source.gzip;
  if (const Field* sizeField = header.find("CompressedDataSize"); sizeField && source.gzip) {
    const auto compressed =
        static_cast<uint64_t>(readInt(header, *sizeField, "CompressedDataSize", 1));
    const uint64_t available = fileSize > source.offset ? fileSize - source.offset : 0;
    if (compressed > available)
      fail(dataPath, "truncated data: CompressedDataSize is " + std::to_string(compressed) +
                         " bytes, but the file holds " + std::to_string(available) +
                         " after the header");
  }
  return source;
}

}  // namespace

VolumeDescription describeMetaImage(const std::string& path, const LoadOptions& options) {
  const MetaHeader header = scanHeader(path);
  checkSupported(header);
  SampleLayout layout;
  layout.type = readElementType(header);
  int64_t timepoints = 1;
  readGeometry(header, layout, timepoints);
  layout.order = readByteOrder(header);
  uint64_t start = 0;
  const std::string dataPath = dataLocation(header, start);

  const uint64_t volumeBytes = storedSampleBytes(layout, options, path);
  uint64_t seriesBytes = 0;
  if (__builtin_mul_overflow(volumeBytes, static_cast<uint64_t>(timepoints), &seriesBytes))
    fail(path, std::to_string(timepoints) + " volumes of " + std::to_string(volumeBytes) +
                   " bytes are beyond any file size");
  SampleSource source = sampleSource(header, dataPath, start, seriesBytes);
  std::string note;
  const std::string timepoint =
      selectTimepoint(source, volumeBytes, timepoints, options.timepoint, path);
  if (!timepoint.empty()) appendClause(note, timepoint);
  VolumeDescription description =
      describeSamples(path, "metaimage", source, layout, options, orientationText(header), note);
  description.timepoints = timepoints;
  description.info.rasFromVoxel = metaRasFromVoxel(header, layout.spacing);
  return description;
}

Volume readMetaImage(const std::string& path, const LoadOptions& options) {
  return readVolume(describeMetaImage(path, options), options);
}

}  // namespace sw::volume
