#include "volume/volume_stream.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <vector>

#include "core/check.h"
#include "volume/dicom_slice_reader.h"

namespace sw::volume {

namespace {

// The chunking of streamSamples over `reader` (a SampleReader or a DicomSliceReader).
template <class Reader>
SampleReport sendChunks(Reader& reader, uint64_t total, size_t chunkBytes, const SampleSink& sink) {
  const size_t width = reader.sampleBytes();
  // A sample that straddles two chunks is read whole into `split`; its first bytes end one
  // chunk and the rest start the next. The reader only ever reads whole samples.
  std::array<unsigned char, sizeof(double)> split{};
  size_t splitLeft = 0;  // bytes of `split` not yet sent, at its end
  std::vector<unsigned char> chunk(static_cast<size_t>(std::min<uint64_t>(chunkBytes, total)));
  uint64_t sent = 0;
  while (sent < total) {
    const size_t size = static_cast<size_t>(std::min<uint64_t>(chunk.size(), total - sent));
    size_t filled = std::min(splitLeft, size);
    std::memcpy(chunk.data(), split.data() + width - splitLeft, filled);
    splitLeft -= filled;
    // Here either the chunk is full or `split` is used up: sent + filled bytes have been read
    // from the reader, a whole number of samples.
    const size_t whole = (size - filled) / width * width;
    reader.read(chunk.data() + filled, whole);
    filled += whole;
    if (filled < size) {
      reader.read(split.data(), width);
      splitLeft = width - (size - filled);
      std::memcpy(chunk.data() + filled, split.data(), size - filled);
      filled = size;
    }
    sink(chunk.data(), size);
    sent += size;
  }
  return reader.finish();
}

}  // namespace

SampleReport streamSamples(const VolumeDescription& description, const LoadOptions& options,
                           size_t chunkBytes, const SampleSink& sink) {
  SW_CHECK(!description.synthetic);
  SW_CHECK_GE(chunkBytes, size_t{1});
  const std::string label = "uploading " + baseName(description.spec);
  if (description.dicom) {
    DicomSliceReader reader(*description.dicom, options, label);
    SW_CHECK_EQ(reader.loadedBytes(), description.byteSize());
    return sendChunks(reader, reader.loadedBytes(), chunkBytes, sink);
  }
  SW_CHECK(loadedType(description.layout.type) == description.type);
  SW_CHECK(description.layout.dims == description.dims);
  SampleReader reader(description.source, description.layout, options, description.spec, label);
  SW_CHECK_EQ(reader.loadedBytes(), description.byteSize());
  return sendChunks(reader, reader.loadedBytes(), chunkBytes, sink);
}

}  // namespace sw::volume
