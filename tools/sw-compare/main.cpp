// sw-compare A.png B.png: the image metrics of reference/image_metrics.h as one JSON object
// on stdout. --min-psnr / --min-psnr-masked / --min-ssim turn it into a check: exit status 3
// when a score falls below its bound (1 is reserved for errors such as unreadable files).

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli_support.h"
#include "core/error.h"
#include "core/image_io.h"
#include "reference/image_metrics.h"

namespace {

nlohmann::json finiteOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace

int main(int argc, char** argv) {
  std::string pathA, pathB;
  double minPsnr = -1.0, minPsnrMasked = -1.0, minSsim = -2.0;
  CLI::App app{
      "sw-compare: RMSE, PSNR (whole and alpha-masked) and SSIM of two PNG images.\n"
      "PSNR is null (infinite) for identical colour channels."};
  app.add_option("A", pathA, "first PNG")->required();
  app.add_option("B", pathB, "second PNG")->required();
  app.add_option("--min-psnr", minPsnr, "fail (exit 3) if whole-image PSNR is below this, dB");
  app.add_option("--min-psnr-masked", minPsnrMasked, "fail (exit 3) if masked PSNR is below this");
  app.add_option("--min-ssim", minSsim, "fail (exit 3) if SSIM is below this");
  if (const auto status = sw::tools::parseOrExit(app, argc, argv, "sw-compare")) return *status;
  try {
    const sw::Image a = sw::readPng(pathA);
    const sw::Image b = sw::readPng(pathB);
    const sw::reference::ImageComparison c = sw::reference::compareImages(a, b);
    const nlohmann::json result = {{"a", pathA},
                                   {"b", pathB},
                                   {"width", a.width()},
                                   {"height", a.height()},
                                   {"rmse", c.rmse},
                                   {"psnr", finiteOrNull(c.psnr)},
                                   {"rmse_masked", c.rmseMasked},
                                   {"psnr_masked", finiteOrNull(c.psnrMasked)},
                                   {"masked_pixels", c.maskedPixels},
                                   {"ssim", c.ssim},
                                   {"max_channel_difference_8bit", c.maxChannelDifference8},
                                   {"pixels_differing_8bit", c.pixelsDiffering8}};
    std::cout << result.dump(2) << "\n";
    const bool below = c.psnr < minPsnr || c.psnrMasked < minPsnrMasked || c.ssim < minSsim;
    return below ? 3 : 0;
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-compare: %s\n", e.what());
    return 1;
  }
}
