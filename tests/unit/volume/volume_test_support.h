#pragma once
// Helpers for the volume tests: quiet load options and an independent gzip encoder (zlib's
// own gzip wrapper, not the code under test) for building compressed test inputs.

#include <zlib.h>

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "volume/load_options.h"

namespace sw::volume {

inline LoadOptions quiet() {
  LoadOptions options;
  options.progress = false;
  return options;
}

inline std::vector<uint8_t> gzipBytes(const std::vector<uint8_t>& data) {
  z_stream zip{};
  if (deflateInit2(&zip, Z_DEFAULT_COMPRESSION, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
    throw std::runtime_error("deflateInit2 failed");
  std::vector<uint8_t> out(deflateBound(&zip, static_cast<uLong>(data.size())) + 64);
  zip.next_in = const_cast<Bytef*>(data.data());
  zip.avail_in = static_cast<uInt>(data.size());
  zip.next_out = out.data();
  zip.avail_out = static_cast<uInt>(out.size());
  const int status = deflate(&zip, Z_FINISH);
  out.resize(zip.total_out);
  deflateEnd(&zip);
  if (status != Z_STREAM_END) throw std::runtime_error("deflate did not finish");
  return out;
}

}  // namespace sw::volume
