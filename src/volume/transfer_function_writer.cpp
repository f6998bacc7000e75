#include "volume/transfer_function_writer.h"

#include <cstdio>

#include "core/atomic_file.h"
#include "core/parse.h"

namespace sw::volume {

std::string transferFunctionFileText(const TransferFunction& tf) {
  std::string text = "# transfer function: one control point v:r:g:b:a per line\n";
  for (const TfPoint& p : tf.points()) {
    const double values[5] = {p.v, p.r, p.g, p.b, p.a};
    for (int c = 0; c < 5; ++c) text += (c ? ":" : "") + shortestText(values[c]);
    text += '\n';
  }
  return text;
}

void writeTransferFunctionFile(const TransferFunction& tf, const std::string& path) {
  const std::string text = transferFunctionFileText(tf);
  writeFileAtomically(path,
                      [&](std::FILE* file) { std::fwrite(text.data(), 1, text.size(), file); });
}

}  // namespace sw::volume
