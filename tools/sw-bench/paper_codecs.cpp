// sw-bench paper's Fig. 10: the intermediate image's codecs, measured by sw-codec-bench (every
// codec and pixel format on the same rendered intermediate images of the rotation, encode and
// decode timed on one thread, float32 checked bit for bit). The paper timed encoding on the
// SUN, the transfer over its 100 Mbit/s link and decoding on the Onyx2; here encode and decode
// are measured and the transfer is computed from the bytes for a 100 Mbit/s and a 1 Gbit/s
// link (loopback would make it nearly free).

#include <string>

#include "sw-bench/paper_figures.h"
#include "sw-bench/paper_report.h"
#include "sw-bench/paper_tools.h"

namespace sw::bench {
namespace {

constexpr int kCodecFrames = 30;

// Milliseconds to send `bytes` over a link of `bitsPerSecond`, payload only.
double linkMs(double bytes, double bitsPerSecond) { return 8.0 * bytes / bitsPerSecond * 1e3; }

std::string paperCell(const std::string& codec, const std::string& format) {
  if (format != "float32") return "-";
  if (codec == "rle-window")
    return "the paper's choice: encode 9.9 / 29.2 / 3.0 ms, transfer 11.1 / 1.7 / 31.4 ms "
           "(SUN / Onyx2 / PC, Figs. 6-8), decode ~29 ms";
  if (codec == "raw" || codec == "rle-image")
    return "chart only: whole-image RLE takes about as long as sending raw (4.5.4)";
  return "- (not in the paper)";
}

}  // namespace

nlohmann::json codecFigure(PaperContext& c) {
  nlohmann::json figure = newPaperFigure(
      "10", "RLE intermediate image encoding",
      "Median bytes per frame and milliseconds to encode and decode the intermediate images of "
      "the rotation (large engine, 1024^2 screen at q = 4: the paper's 1024^2 intermediate "
      "image), one thread; transfer is computed from the bytes at 100 Mbit/s (the paper's "
      "SUN-to-Onyx2 link) and 1 Gbit/s; total = encode + transfer at 100 Mbit/s + decode.");
  figure["columns"] = {paperColumn("codec", "codec", 0),
                       paperColumn("format", "pixels", 0),
                       paperColumn("megabytes", "MB", 2),
                       paperColumn("ratio", "of raw", 3),
                       paperColumn("encode_ms", "encode ms", 1),
                       paperColumn("decode_ms", "decode ms", 1),
                       paperColumn("transfer_100m_ms", "transfer 100 Mbit/s ms", 0),
                       paperColumn("transfer_1g_ms", "transfer 1 Gbit/s ms", 1),
                       paperColumn("total_100m_ms", "total ms (100 Mbit/s)", 0),
                       paperColumn("max_abs_error", "max error", 6),
                       paperColumn("paper", "paper", 0)};
  const int frames = c.frames(kCodecFrames);
  char step[32];
  std::snprintf(step, sizeof step, "%.3f", 180.0 / frames);
  const ToolResult& run = c.run("codec",
                                {siblingTool("sw-codec-bench"), "--volume", c.largeVolume(),
                                 "--frames", std::to_string(frames), "--step-deg", step},
                                "--json");
  addToolRun(figure, "sw-codec-bench", run);
  for (const nlohmann::json& r : run.json.at("results")) {
    const double bytes = r.at("median_bytes").get<double>();
    const double encodeMs = r.at("median_encode_ms").get<double>();
    const double decodeMs = r.at("median_decode_ms").get<double>();
    const std::string codec = r.at("codec").get<std::string>();
    const std::string format = r.at("format").get<std::string>();
    figure["rows"].push_back({{"codec", codec},
                              {"format", format},
                              {"megabytes", bytes / 1e6},
                              {"ratio", r.at("median_ratio_to_raw_float32_image")},
                              {"encode_ms", encodeMs},
                              {"decode_ms", decodeMs},
                              {"transfer_100m_ms", linkMs(bytes, 1e8)},
                              {"transfer_1g_ms", linkMs(bytes, 1e9)},
                              {"total_100m_ms", encodeMs + linkMs(bytes, 1e8) + decodeMs},
                              {"max_abs_error", r.at("max_abs_error")},
                              {"paper", paperCell(codec, format)}});
  }
  figure["notes"].push_back(
      "The paper's pixels were 24-bit RGB; ours are float32 (or float16) in the renderer's "
      "layout (" +
      run.json.at("pixel_layouts").dump() +
      "; luminance-alpha for a grey TF), so raw bytes differ from the paper's. Its Fig. 10 is a "
      "chart: window RLE is far ahead of the other two, and whole-image RLE costs about what "
      "sending the raw image does.");
  return figure;
}

}  // namespace sw::bench
