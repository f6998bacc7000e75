// NRRD writer (NRRD0004, teem.sourceforge.net/nrrd/format.html): a 3-D scalar volume with
// "spacings", or, when the volume has a voxel-to-RAS map (VolumeInfo::rasFromVoxel), with
// "space: right-anterior-superior", "space directions" (whose lengths are the spacing) and
// "space origin" (docs/orientation.md), raw or gzip (zlib's gzip wrapper, readable by gunzip and
// teem), either byte order, attached (.nrrd) or detached (.nhdr plus "<stem>.raw[.gz]" beside it).
// Spacings are written in the shortest form that reads back to the same double.

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/parse.h"
#include "volume/byte_order.h"
#include "volume/formats.h"

namespace sw::volume {

namespace {

constexpr size_t kChunkBytes = size_t{4} << 20;
constexpr size_t kOutputBytes = size_t{256} << 10;
// deflate's windowBits: 15 (the largest window) + 16 (a gzip wrapper, not zlib's).
constexpr int kGzipWindowBits = 15 + 16;
constexpr int kMemoryLevel = 8;  // zlib's default

const char* nrrdTypeName(SampleType type) {
  switch (type) {
    case SampleType::kUint8:
      return "uint8";
    case SampleType::kUint16:
      return "uint16";
    case SampleType::kFloat32:
      return "float";
  }
  return "uint8";
}

void writeAll(std::FILE* file, const void* data, size_t size, const std::string& path) {
  if (size > 0 && std::fwrite(data, 1, size, file) != size)
    fail(path, std::string("write failed: ") + std::strerror(errno));
}

class Deflater {
 public:
  Deflater(std::FILE* file, const std::string& path) : mFile(file), mPath(path) {
    if (deflateInit2(&mZip, Z_DEFAULT_COMPRESSION, Z_DEFLATED, kGzipWindowBits, kMemoryLevel,
                     Z_DEFAULT_STRATEGY) != Z_OK)
      fail(path, "cannot start gzip compression (out of memory?)");
    mOutput.resize(kOutputBytes);
  }
  ~Deflater() { deflateEnd(&mZip); }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;

  void write(const unsigned char* data, size_t size) { run(data, size, Z_NO_FLUSH); }
  void finish() { run(nullptr, 0, Z_FINISH); }

 private:
  void run(const unsigned char* data, size_t size, int flush) {
    SW_CHECK_LE(size, size_t{UINT_MAX});
    mZip.next_in = const_cast<unsigned char*>(data);  // zlib's API is not const-correct
    mZip.avail_in = static_cast<uInt>(size);
    int status = Z_OK;
    do {
      mZip.next_out = mOutput.data();
      mZip.avail_out = static_cast<uInt>(mOutput.size());
      status = deflate(&mZip, flush);
      SW_CHECK(status != Z_STREAM_ERROR);
      writeAll(mFile, mOutput.data(), mOutput.size() - mZip.avail_out, mPath);
    } while (mZip.avail_out == 0 || (flush == Z_FINISH && status != Z_STREAM_END));
  }

  std::FILE* mFile;
  std::string mPath;
  z_stream mZip{};
  std::vector<unsigned char> mOutput;
};

// The samples in the requested byte order, chunk by chunk, raw or compressed.
void writeSamples(std::FILE* file, const Volume& volume, const NrrdWriteOptions& options,
                  const std::string& path) {
  const auto* samples = static_cast<const unsigned char*>(volume.data());
  const size_t total = volume.byteSize();
  const size_t width = bytesPerSample(volume.type());
  std::vector<unsigned char> chunk(std::min(total, kChunkBytes));
  std::optional<Deflater> deflater;
  if (options.encoding == NrrdEncoding::kGzip) deflater.emplace(file, path);
  for (size_t done = 0; done < total;) {
    const size_t size = std::min(total - done, chunk.size());
    const unsigned char* bytes = samples + done;
    if (options.byteOrder != hostByteOrder() && width > 1) {
      std::memcpy(chunk.data(), bytes, size);
      swapGroups(chunk.data(), size / width, width);
      bytes = chunk.data();
    }
    if (deflater) {
      deflater->write(bytes, size);
    } else {
      writeAll(file, bytes, size, path);
    }
    done += size;
  }
  if (deflater) deflater->finish();
}

std::string vectorText(const glm::dvec3& v) {
  return "(" + shortestText(v.x) + "," + shortestText(v.y) + "," + shortestText(v.z) + ")";
}

std::string spaceFields(const RasFromVoxel& map) {
  return "space: right-anterior-superior\nspace directions: " + vectorText(map.axes[0]) + " " +
         vectorText(map.axes[1]) + " " + vectorText(map.axes[2]) +
         "\nkinds: domain domain domain\nspace origin: " + vectorText(map.originRas) + "\n";
}

}  // namespace

void writeNrrd(const Volume& volume, const std::string& path, const NrrdWriteOptions& options) {
  SW_CHECK(!volume.empty());
  const Dims& dims = volume.dims();
  const glm::dvec3& spacing = volume.spacing();
  std::string header =
      "NRRD0004\n# Complete NRRD file format specification at:\n"
      "# http://teem.sourceforge.net/nrrd/format.html\n";
  header += std::string("type: ") + nrrdTypeName(volume.type()) + "\n";
  header += "dimension: 3\n";
  header += "sizes: " + std::to_string(dims.x) + " " + std::to_string(dims.y) + " " +
            std::to_string(dims.z) + "\n";
  if (volume.info.rasFromVoxel) {
    header += spaceFields(*volume.info.rasFromVoxel);
  } else {
    header += "spacings: " + shortestText(spacing.x) + " " + shortestText(spacing.y) + " " +
              shortestText(spacing.z) + "\n";
  }
  if (bytesPerSample(volume.type()) > 1)
    header += std::string("endian: ") + byteOrderName(options.byteOrder) + "\n";
  header += options.encoding == NrrdEncoding::kGzip ? "encoding: gzip\n" : "encoding: raw\n";

  if (!options.detached) {
    header += "\n";
    writeFileAtomically(path, [&](std::FILE* file) {
      writeAll(file, header.data(), header.size(), path);
      writeSamples(file, volume, options, path);
    });
    return;
  }

  const std::filesystem::path headerPath(path);
  const std::string dataName =
      headerPath.stem().string() + (options.encoding == NrrdEncoding::kGzip ? ".raw.gz" : ".raw");
  const std::string dataPath = (headerPath.parent_path() / dataName).string();
  if (headerPath.filename() == dataName)
    fail(path, "the detached data file would have the header's own name; name the header .nhdr");
  header += "data file: " + dataName + "\n";
  // The data first: a header never names a data file that is not complete.
  writeFileAtomically(dataPath,
                      [&](std::FILE* file) { writeSamples(file, volume, options, dataPath); });
  writeFileAtomically(path,
                      [&](std::FILE* file) { writeAll(file, header.data(), header.size(), path); });
}

}  // namespace sw::volume
