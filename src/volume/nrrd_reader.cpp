// NRRD reader, after the NRRD file format definition (teem.sourceforge.net/nrrd/format.html):
// a text header "NRRD000X", then "field: value" lines, "key:=value" pairs and "#" comments,
// ended by a blank line (attached data follows it) or by the end of a detached .nhdr.
// Line skip counts lines of the stored file; byte skip counts bytes after decoding, as
// teem does for gzip. Fields the renderer has no use for (kinds, labels, units, ...) are
// accepted and ignored.

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "core/parse.h"
#include "volume/byte_order.h"
#include "volume/detached_data_file.h"
#include "volume/formats.h"
#include "volume/header_text.h"
#include "volume/sample_reader.h"
#include "volume/volume_loader.h"

namespace sw::volume {

namespace {

constexpr size_t kMaxLineBytes = size_t{64} << 10;
constexpr size_t kMaxHeaderBytes = size_t{1} << 20;
// Bytes of a data file that "line skip" may step over.
constexpr size_t kMaxLineSkipBytes = size_t{1} << 20;

struct Field {
  std::string value;
  int line = 0;
};

// The header as fields by lowercased name, and where the attached data starts.
struct RawHeader {
  std::map<std::string, Field> fields;
  bool endedByBlankLine = false;
  uint64_t dataStart = 0;
};

RawHeader scanHeader(const std::string& path) {
  const std::vector<unsigned char> bytes = readPrefix(path, false, kMaxHeaderBytes + 1);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const bool wholeFile = bytes.size() <= kMaxHeaderBytes;
  if (bytes.empty()) fail(path, "bad magic: empty file, not a NRRD file");
  RawHeader header;
  size_t pos = 0;
  for (int lineNumber = 1; pos < text.size(); ++lineNumber) {
    const std::string where = path + ":" + std::to_string(lineNumber);
    const size_t searchEnd = std::min(text.size(), pos + kMaxLineBytes + 1);
    size_t end = text.substr(0, searchEnd).find('\n', pos);
    if (end == std::string_view::npos) {
      if (searchEnd - pos > kMaxLineBytes)
        fail(where, "header line longer than " + std::to_string(kMaxLineBytes >> 10) +
                        " KiB (is this a NRRD file?)");
      if (!wholeFile)
        fail(path, "header longer than " + std::to_string(kMaxHeaderBytes >> 20) +
                       " MiB without the blank line that ends it");
      end = text.size();  // the last line of a detached header may lack its newline
    }
    std::string_view line = text.substr(pos, end - pos);
    pos = std::min(text.size(), end + 1);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);

    if (lineNumber == 1) {
      const bool magic =
          line.size() == 8 && line.substr(0, 7) == "NRRD000" && line[7] >= '1' && line[7] <= '5';
      if (!magic)
        fail(path,
             "bad magic: not a NRRD file (the first line must be NRRD0001 to NRRD0005, "
             "found '" +
                 printableExcerpt(line.data(), line.size()) + "')");
      continue;
    }
    if (line.empty()) {
      header.endedByBlankLine = true;
      header.dataStart = pos;
      return header;
    }
    if (line[0] == '#') continue;
    const size_t colon = line.find(':');
    if (colon == std::string_view::npos || colon == 0)
      fail(where, "malformed header line '" + printableExcerpt(line.data(), line.size()) +
                      "' (expected 'field: value')");
    if (colon + 1 < line.size() && line[colon + 1] == '=') continue;  // key:=value
    const std::string name = lowercase(trim(line.substr(0, colon)));
    Field field{std::string(trim(line.substr(colon + 1))), lineNumber};
    const std::string canonical = name == "datafile" ? "data file" : name;
    if (header.fields.count(canonical))
      fail(where, "field '" + name + "' given twice (first on line " +
                      std::to_string(header.fields[canonical].line) + ")");
    const bool list = canonical == "data file" && field.value.rfind("LIST", 0) == 0;
    header.fields.emplace(canonical, std::move(field));
    // "data file: LIST" makes every remaining line a file name; readNrrd rejects the form.
    if (list) return header;
  }
  // The loop ran out of text: the whole file when it is short enough, else the limit was
  // reached at a line end, with the header still going on.
  if (!wholeFile)
    fail(path, "header longer than " + std::to_string(kMaxHeaderBytes >> 20) +
                   " MiB without the blank line that ends it");
  header.dataStart = text.size();
  return header;
}

StoredType parseType(const std::string& value, const std::string& where) {
  static const std::map<std::string, StoredType> kTypes = {
      {"uchar", StoredType::kUint8},
      {"unsigned char", StoredType::kUint8},
      {"uint8", StoredType::kUint8},
      {"uint8_t", StoredType::kUint8},
      {"ushort", StoredType::kUint16},
      {"unsigned short", StoredType::kUint16},
      {"unsigned short int", StoredType::kUint16},
      {"uint16", StoredType::kUint16},
      {"uint16_t", StoredType::kUint16},
      {"float", StoredType::kFloat32},
      {"char", StoredType::kInt8},
      {"signed char", StoredType::kInt8},
      {"int8", StoredType::kInt8},
      {"int8_t", StoredType::kInt8},
      {"short", StoredType::kInt16},
      {"short int", StoredType::kInt16},
      {"signed short", StoredType::kInt16},
      {"signed short int", StoredType::kInt16},
      {"int16", StoredType::kInt16},
      {"int16_t", StoredType::kInt16},
      {"int", StoredType::kInt32},
      {"signed int", StoredType::kInt32},
      {"int32", StoredType::kInt32},
      {"int32_t", StoredType::kInt32},
      {"uint", StoredType::kUint32},
      {"unsigned int", StoredType::kUint32},
      {"uint32", StoredType::kUint32},
      {"uint32_t", StoredType::kUint32},
      {"double", StoredType::kFloat64},
  };
  // Words rejoined by single spaces, so "unsigned  char" matches too.
  const std::string lower = lowercase(value);
  std::string key;
  for (const auto word : words(lower)) key += (key.empty() ? "" : " ") + std::string(word);
  const auto found = kTypes.find(key);
  if (found == kTypes.end())
    fail(where, "type: unsupported type '" + value +
                    "' (supported: uchar, ushort, float; char, short, int, uint and double "
                    "convert to float32)");
  return found->second;
}

std::vector<int64_t> parseSizes(const Field& field, const std::string& path, int dimension) {
  const std::string where = path + ":" + std::to_string(field.line) + ": sizes";
  const auto parts = words(field.value);
  if (static_cast<int>(parts.size()) != dimension)
    fail(where, "expected " + std::to_string(dimension) + " sizes (the dimension), got '" +
                    field.value + "'");
  std::vector<int64_t> sizes;
  for (const auto part : parts) {
    const int64_t size = parseInt(part, where);
    if (size < 1) fail(where, "each size must be at least 1, got '" + std::string(part) + "'");
    sizes.push_back(size);
  }
  return sizes;
}

// Per-axis spacing; nullopt where the header leaves it unknown ("nan", "none").
using AxisSpacings = std::vector<std::optional<double>>;

AxisSpacings parseSpacings(const Field& field, const std::string& path, int dimension) {
  const std::string where = path + ":" + std::to_string(field.line) + ": spacings";
  const auto parts = words(field.value);
  if (static_cast<int>(parts.size()) != dimension)
    fail(where, "expected " + std::to_string(dimension) + " spacings, got '" + field.value + "'");
  AxisSpacings spacings;
  for (const auto part : parts) {
    if (lowercase(part) == "nan") {
      spacings.emplace_back();
      continue;
    }
    const double spacing = parseDouble(part, where);
    if (!(spacing > 0.0))
      fail(where, "spacing '" + std::string(part) + "' must be positive and finite");
    spacings.emplace_back(spacing);
  }
  return spacings;
}

// "(1,0,0) (0,1.5,0) none": spacing is the length of each direction vector.
AxisSpacings parseSpaceDirections(const Field& field, const std::string& path, int dimension) {
  const std::string where = path + ":" + std::to_string(field.line) + ": space directions";
  const std::string_view text = field.value;
  AxisSpacings spacings;
  size_t pos = 0;
  size_t vectorSize = 0;
  while (true) {
    while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
    if (pos >= text.size()) break;
    if (lowercase(text.substr(pos, 4)) == "none") {
      spacings.emplace_back();
      pos += 4;
      continue;
    }
    const size_t close = text.find(')', pos);
    if (text[pos] != '(' || close == std::string_view::npos)
      fail(where, "expected '(x,y,z)' or 'none' for each axis, got '" + field.value + "'");
    const auto components = split(text.substr(pos + 1, close - pos - 1), ',');
    if (vectorSize == 0) vectorSize = components.size();
    if (components.size() != vectorSize)
      fail(where, "direction vectors of different lengths in '" + field.value + "'");
    double lengthSquared = 0.0;
    for (const auto component : components) {
      const double c = parseDouble(component, where);
      lengthSquared += c * c;
    }
    const double length = std::sqrt(lengthSquared);
    if (!(length > 0.0) || !std::isfinite(length))
      fail(where, "axis " + std::to_string(spacings.size()) + " direction '" +
                      std::string(text.substr(pos, close - pos + 1)) +
                      "' must have a positive, finite length (its spacing)");
    spacings.emplace_back(length);
    pos = close + 1;
  }
  if (static_cast<int>(spacings.size()) != dimension)
    fail(where, "expected " + std::to_string(dimension) + " directions (the dimension), got '" +
                    field.value + "'");
  return spacings;
}

int64_t parseSkip(const Field& field, const std::string& path, const char* name, int64_t min) {
  const std::string where = path + ":" + std::to_string(field.line) + ": " + name;
  const int64_t skip = parseInt(field.value, where);
  if (skip < min)
    fail(where, "must be at least " + std::to_string(min) + ", got " + std::to_string(skip));
  return skip;
}

// Bytes taken by the first `lines` lines of the file from `start` on.
uint64_t lineSkipBytes(const std::string& path, uint64_t start, int64_t lines,
                       uint64_t totalSamples) {
  if (lines == 0) return 0;
  const auto bytes = readPrefix(path, false, static_cast<size_t>(start) + kMaxLineSkipBytes);
  uint64_t pos = start;
  for (int64_t seen = 0; seen < lines; ++seen) {
    while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
    if (pos >= bytes.size()) {
      if (bytes.size() < start + kMaxLineSkipBytes)
        fail(path, "truncated data: expected " + std::to_string(totalSamples) +
                       " bytes of samples, found 0 (the file ends within the " +
                       std::to_string(lines) + " skipped lines)");
      fail(path, "line skip: the " + std::to_string(lines) + " skipped lines take more than " +
                     std::to_string(kMaxLineSkipBytes >> 20) + " MiB");
    }
    ++pos;
  }
  return pos - start;
}

const Field& required(const RawHeader& header, const std::string& name, const std::string& path) {
  const auto found = header.fields.find(name);
  if (found == header.fields.end()) fail(path, "missing required field '" + name + "'");
  return found->second;
}

const Field* optionalField(const RawHeader& header, const std::string& name) {
  const auto found = header.fields.find(name);
  return found == header.fields.end() ? nullptr : &found->second;
}

std::string at(const std::string& path, const Field& field, const char* name) {
  return path + ":" + std::to_string(field.line) + ": " + name;
}

ByteOrder readByteOrder(const RawHeader& header, const std::string& path, StoredType type) {
  const Field* endian = optionalField(header, "endian");
  if (!endian) {
    if (storedBytes(type) > 1)
      fail(path, std::string("missing 'endian' field (required for ") + storedTypeName(type) +
                     " samples: little or big)");
    return hostByteOrder();
  }
  const std::string value = lowercase(endian->value);
  if (value == "little") return ByteOrder::kLittle;
  if (value == "big") return ByteOrder::kBig;
  fail(at(path, *endian, "endian"), "expected 'little' or 'big', got '" + endian->value + "'");
}

// The header's axes that become x, y, z. A 4-D header drops a size-1 first or last axis
// (which `note` reports), or else is a series of volumes along its last axis, whose length
// `timepoints` gets; a first axis longer than 1 that "kinds" calls non-spatial interleaves
// its values voxel by voxel and is refused.
std::vector<int> keptAxes(const RawHeader& header, const std::string& path,
                          const std::vector<int64_t>& sizes, std::string& note,
                          int64_t& timepoints) {
  std::vector<int> kept;
  for (int axis = 0; axis < static_cast<int>(sizes.size()); ++axis) kept.push_back(axis);
  timepoints = 1;
  if (sizes.size() != 4) return kept;
  if (sizes[3] == 1 || sizes[0] == 1) {
    kept.erase(kept.begin() + (sizes[3] == 1 ? 3 : 0));
    appendClause(
        note, "4-D header: axis " + std::to_string(sizes[3] == 1 ? 3 : 0) + " of size 1 dropped");
    return kept;
  }
  if (const Field* kinds = optionalField(header, "kinds")) {
    const auto parts = words(kinds->value);
    const std::string first = parts.empty() ? "" : lowercase(parts[0]);
    if (first != "domain" && first != "space" && first != "time")
      fail(at(path, *kinds, "kinds"),
           "axis 0 (size " + std::to_string(sizes[0]) + ", kind '" + first +
               "') interleaves its values voxel by voxel; only a 4-D series along the last "
               "axis is supported (permute the axes, e.g. unu permute -p 1 2 3 0)");
  }
  kept.pop_back();
  timepoints = sizes[3];
  return kept;
}

// Dims and spacing of the kept axes, from "spacings" or "space directions" (not both); an
// axis either leaves unknown gets 1, which `note` reports.
void readGeometry(const RawHeader& header, const std::string& path,
                  const std::vector<int64_t>& sizes, const std::vector<int>& kept,
                  SampleLayout& layout, std::string& note) {
  const int axes = static_cast<int>(sizes.size());
  const Field* spacingsField = optionalField(header, "spacings");
  const Field* directionsField = optionalField(header, "space directions");
  if (spacingsField && directionsField)
    fail(at(path, *directionsField, "space directions"),
         "both 'spacings' and 'space directions' are given; a header may use only one");
  AxisSpacings axisSpacings(static_cast<size_t>(axes));
  if (spacingsField) axisSpacings = parseSpacings(*spacingsField, path, axes);
  if (directionsField) axisSpacings = parseSpaceDirections(*directionsField, path, axes);
  int64_t dims[3] = {1, 1, 1};
  double spacing[3] = {1.0, 1.0, 1.0};
  for (size_t i = 0; i < kept.size(); ++i) {
    const auto axis = static_cast<size_t>(kept[i]);
    dims[i] = sizes[axis];
    if (axisSpacings[axis]) {
      spacing[i] = *axisSpacings[axis];
    } else if (spacingsField || directionsField) {
      appendClause(note, "axis " + std::to_string(axis) + " has no spacing; 1 assumed");
    }
  }
  layout.dims = Dims{dims[0], dims[1], dims[2]};
  layout.spacing = glm::dvec3(spacing[0], spacing[1], spacing[2]);
}

// "(x,y,z)" or "none" for each header axis, in order (the syntax parseSpaceDirections has
// already checked); a vector of another length is refused for an anatomical space.
std::vector<std::optional<glm::dvec3>> directionVectors(const Field& field,
                                                        const std::string& where) {
  std::vector<std::optional<glm::dvec3>> vectors;
  std::string_view text = field.value;
  while (true) {
    const size_t open = text.find_first_of("(nN");
    if (open == std::string_view::npos) break;
    if (text[open] != '(') {
      vectors.emplace_back();
      text.remove_prefix(open + 4);
      continue;
    }
    const size_t close = text.find(')', open);
    const auto parts = split(text.substr(open + 1, close - open - 1), ',');
    if (parts.size() != 3)
      fail(where,
           "expected 3 components per vector in an anatomical space, got '" + field.value + "'");
    vectors.emplace_back(glm::dvec3(parseDouble(parts[0], where), parseDouble(parts[1], where),
                                    parseDouble(parts[2], where)));
    text.remove_prefix(close + 1);
  }
  return vectors;
}

// The kept axes' "space directions" and the "space origin" as a RAS map, for a "space" that
// names an anatomical frame (RAS, LAS or LPS, converted by sign); none for any other space
// (scanner-xyz, 3D-right-handed, the time-varying ones) or without space directions.
std::optional<RasFromVoxel> nrrdRasFromVoxel(const RawHeader& header, const std::string& path,
                                             const std::vector<int>& kept) {
  const Field* space = optionalField(header, "space");
  const Field* directions = optionalField(header, "space directions");
  if (!space || !directions) return std::nullopt;
  const std::string name = lowercase(space->value);
  glm::dvec3 sign(1.0);
  if (name == "left-anterior-superior" || name == "las") {
    sign = glm::dvec3(-1.0, 1.0, 1.0);
  } else if (name == "left-posterior-superior" || name == "lps") {
    sign = glm::dvec3(-1.0, -1.0, 1.0);
  } else if (name != "right-anterior-superior" && name != "ras") {
    return std::nullopt;
  }
  const auto vectors = directionVectors(*directions, at(path, *directions, "space directions"));
  RasFromVoxel map;
  for (size_t i = 0; i < kept.size() && i < 3; ++i) {
    const auto& vector = vectors[static_cast<size_t>(kept[i])];
    if (!vector) return std::nullopt;  // a spatial axis without a direction
    map.axes[static_cast<int>(i)] = sign * *vector;
  }
  if (const Field* origin = optionalField(header, "space origin")) {
    const std::string where = at(path, *origin, "space origin");
    const auto originVector = directionVectors(*origin, where);
    if (originVector.size() != 1 || !originVector[0])
      fail(where, "expected one vector (x,y,z), got '" + origin->value + "'");
    map.originRas = sign * *originVector[0];
  }
  return map;
}

// Where the samples are: the attached data after the header's blank line, or a detached
// "data file" (relative to the header's folder); the LIST and format-string forms are refused.
// Returns the data file's path and sets `start` to the byte the data starts at.
std::string dataLocation(const RawHeader& header, const std::string& path, uint64_t& start) {
  start = header.dataStart;
  const Field* field = optionalField(header, "data file");
  if (!field) {
    if (!header.endedByBlankLine)
      fail(path,
           "no blank line ends the header and there is no 'data file' field: where are "
           "the samples?");
    return path;
  }
  const std::string where = at(path, *field, "data file");
  const auto parts = words(field->value);
  if (parts.empty()) fail(where, "empty file name");
  if (parts[0] == "LIST")
    fail(where,
         "the LIST form (samples split over several files) is not supported; "
         "join the data into one file");
  if (parts.size() > 1 && parts[0].find('%') != std::string_view::npos)
    fail(where, "the format-string form ('" + field->value +
                    "', samples split over several files) is not supported; "
                    "join the data into one file");
  const std::string dataPath =
      confinedDataFile(path, field->value, where, "on line " + std::to_string(field->line));
  start = 0;
  return dataPath;
}

// How the samples are stored: "encoding" raw, gzip (gz) or ascii (text, txt).
enum class Encoding { kRaw, kGzip, kText };

Encoding readEncoding(const RawHeader& header, const std::string& path) {
  const Field& field = required(header, "encoding", path);
  const std::string encoding = lowercase(field.value);
  if (encoding == "raw") return Encoding::kRaw;
  if (encoding == "gzip" || encoding == "gz") return Encoding::kGzip;
  if (encoding == "ascii" || encoding == "text" || encoding == "txt") return Encoding::kText;
  fail(at(path, field, "encoding"),
       "unsupported encoding '" + field.value + "' (supported: raw, gzip, ascii)");
}

// "byte skip" (-1: the samples end at the end of the file, raw encoding only).
int64_t readByteSkip(const RawHeader& header, const std::string& path, Encoding encoding) {
  const Field* field = optionalField(header, "byte skip");
  if (!field) return 0;
  const int64_t byteSkip = parseSkip(*field, path, "byte skip", -1);
  if (byteSkip == -1 && encoding != Encoding::kRaw)
    fail(at(path, *field, "byte skip"),
         "-1 (samples end at the end of the file) is allowed "
         "only with raw encoding");
  return byteSkip;
}

// The samples' place in the data file: after `start` (the header or the skipped lines) and
// the byte skip, or the file's last sampleBytes bytes for byte skip -1.
SampleSource sampleSource(const std::string& dataPath, Encoding encoding, uint64_t start,
                          int64_t byteSkip, uint64_t sampleBytes) {
  SampleSource source;
  source.path = dataPath;
  source.gzip = encoding == Encoding::kGzip;
  source.text = encoding == Encoding::kText;
  if (byteSkip == -1) {
    const uint64_t fileSize = regularFileSize(dataPath);
    if (fileSize < start + sampleBytes)
      fail(dataPath, "truncated data: expected " + std::to_string(sampleBytes) +
                         " bytes of samples, found " +
                         std::to_string(fileSize > start ? fileSize - start : 0));
    source.offset = fileSize - sampleBytes;
  } else if (source.gzip) {
    source.offset = start;
    source.skip = static_cast<uint64_t>(byteSkip);
  } else {
    source.offset = start + static_cast<uint64_t>(byteSkip);
    source.exactSize = !source.text;
  }
  return source;
}

}  // namespace

VolumeDescription describeNrrd(const std::string& path, const LoadOptions& options) {
  const RawHeader header = scanHeader(path);

  const Field& typeField = required(header, "type", path);
  const StoredType type = parseType(typeField.value, path + ":" + std::to_string(typeField.line));
  const Field& dimensionField = required(header, "dimension", path);
  const int64_t dimension = parseInt(dimensionField.value, at(path, dimensionField, "dimension"));
  if (dimension < 1 || dimension > 4)
    fail(at(path, dimensionField, "dimension"),
         "dimension " + std::to_string(dimension) +
             " is not supported (1 to 3, or 4: a series of volumes along the last axis)");
  const int axes = static_cast<int>(dimension);
  const std::vector<int64_t> sizes = parseSizes(required(header, "sizes", path), path, axes);
  const Encoding encoding = readEncoding(header, path);

  SampleLayout layout;
  layout.type = type;
  // Text samples are numbers; once read they are in host order.
  layout.order = encoding == Encoding::kText ? hostByteOrder() : readByteOrder(header, path, type);
  std::string note;
  int64_t timepoints = 1;
  const std::vector<int> kept = keptAxes(header, path, sizes, note, timepoints);
  readGeometry(header, path, sizes, kept, layout, note);
  std::string orientation;
  for (const char* name : {"space", "space dimension", "space directions", "space origin"})
    if (const Field* field = optionalField(header, name))
      appendClause(orientation, std::string(name) + ": " + field->value);
  const int64_t byteSkip = readByteSkip(header, path, encoding);
  int64_t lineSkip = 0;
  if (const Field* field = optionalField(header, "line skip"))
    lineSkip = parseSkip(*field, path, "line skip", 0);
  uint64_t start = 0;
  const std::string dataPath = dataLocation(header, path, start);

  const uint64_t volumeBytes = storedSampleBytes(layout, options, path);
  uint64_t seriesBytes = 0;
  if (__builtin_mul_overflow(volumeBytes, static_cast<uint64_t>(timepoints), &seriesBytes))
    fail(path, std::to_string(timepoints) + " volumes of " + std::to_string(volumeBytes) +
                   " bytes are beyond any file size");
  start += lineSkipBytes(dataPath, start, lineSkip, seriesBytes);
  SampleSource source = sampleSource(dataPath, encoding, start, byteSkip, seriesBytes);
  const std::string timepoint =
      selectTimepoint(source, volumeBytes, timepoints, options.timepoint, path);
  if (!timepoint.empty()) appendClause(note, timepoint);
  VolumeDescription description =
      describeSamples(path, "nrrd", source, layout, options, orientation, note);
  description.timepoints = timepoints;
  description.info.rasFromVoxel = nrrdRasFromVoxel(header, path, kept);
  return description;
}

Volume readNrrd(const std::string& path, const LoadOptions& options) {
  return readVolume(describeNrrd(path, options), options);
}

}  // namespace sw::volume
