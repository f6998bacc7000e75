// Fuzz target: transfer functions, both forms. An input whose first byte is '@' is the text
// of a --tf-file (one point a line, '#' comments), read from a file as sw-render reads it;
// any other input is an inline --tf value. An accepted function is evaluated and sampled,
// as classification uses it.
#include "core/error.h"
#include "fuzz_support.h"
#include "volume/transfer_function.h"

namespace {

sw::volume::TransferFunction parse(const uint8_t* data, size_t size) {
  if (size > 0 && data[0] == '@')
    return sw::volume::TransferFunction::fromFile(
        sw::fuzz::writeInputFile("input.tf", data + 1, size - 1));
  return sw::volume::TransferFunction::parse(sw::fuzz::asText(data, size));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const sw::volume::TransferFunction tf = parse(data, size);
    (void)tf.evaluate(0.5);
    (void)tf.sampleTable(256);
    (void)tf.fullyTransparent();
    (void)tf.text();
  } catch (const sw::Error&) {
  }
  return 0;
}
