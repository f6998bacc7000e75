#include "extremes_support.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "test_support.h"
#include "volume/synthetic.h"

namespace sw::test {

volume::Volume marschnerLobb() {
  volume::LoadOptions quiet;
  quiet.progress = false;
  return volume::makeSynthetic("marschner-lobb", quiet);
}

volume::TransferFunction marschnerLobbTf() {
  return volume::TransferFunction::parse(
      "0:0:0:0:0,0.3:0.2:0.4:0.9:0.02,0.6:1:0.8:0.3:0.12,1:1:1:1:0.3");
}

double faceHalfDepth(const volume::Volume& volume) {
  return 0.5 * static_cast<double>(volume.dims().z - 1) * volume.spacing().z * volume.worldScale();
}

int64_t pixelsDiffering(const Image& image, const glm::vec4& want) {
  int64_t n = 0;
  for (const glm::vec4& p : image.pixels()) n += std::memcmp(&p, &want, sizeof p) != 0;
  return n;
}

int64_t nonFinitePixels(const Image& image) {
  int64_t count = 0;
  for (const glm::vec4& p : image.pixels())
    count +=
        !(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a));
  return count;
}

ExtremeComparison compareWithReference(const std::string& what, const volume::Volume& volume,
                                       const volume::TransferFunction& tf, const CameraSpec& camera,
                                       int width, int height, const ShearWarpSettings& settings) {
  const ShearWarpResult shearWarp = renderShearWarp(volume, tf, camera, width, height, settings);
  reference::RayCastOptions options;
  options.background = settings.background;
  const Image reference = renderReference(volume, tf, camera, width, height, options);
  ExtremeComparison c;
  c.metrics = reference::compareImages(shearWarp.image, reference);
  c.nonFiniteShearWarp = nonFinitePixels(shearWarp.image);
  c.nonFiniteReference = nonFinitePixels(reference);
  c.parts = shearWarp.plan.parts.size();
  std::printf("%s: %zu part(s), PSNR %.2f dB, masked %.2f dB, SSIM %.4f\n", what.c_str(), c.parts,
              c.metrics.psnr, c.metrics.psnrMasked, c.metrics.ssim);
  return c;
}

ExtremeComparison expectNearReference(const std::string& what, const volume::Volume& volume,
                                      const volume::TransferFunction& tf, const CameraSpec& camera,
                                      int width, int height, double minPsnr,
                                      const ShearWarpSettings& settings) {
  const ExtremeComparison c =
      compareWithReference(what, volume, tf, camera, width, height, settings);
  EXPECT_EQ(c.nonFiniteShearWarp, 0) << what;
  EXPECT_EQ(c.nonFiniteReference, 0) << what;
  EXPECT_GE(c.metrics.psnr, minPsnr) << what;
  return c;
}

double rmseRgb(const Image& a, const Image& b) {
  SW_CHECK_EQ(a.width(), b.width());
  SW_CHECK_EQ(a.height(), b.height());
  double sum = 0.0;
  for (size_t n = 0; n < a.pixels().size(); ++n)
    for (int c = 0; c < 3; ++c) {
      const double d =
          static_cast<double>(a.pixels()[n][c]) - static_cast<double>(b.pixels()[n][c]);
      sum += d * d;
    }
  return std::sqrt(sum / (3.0 * static_cast<double>(a.pixels().size())));
}

std::string errorInChild(const std::function<void()>& f, unsigned alarmSeconds) {
  const ChildResult child = runInChild(
      [&]() -> std::string {
        try {
          f();
        } catch (const Error& e) {
          return e.what();
        }
        return "no error";
      },
      alarmSeconds);
  if (child.endedByAlarm()) return "hung (no answer in " + std::to_string(alarmSeconds) + " s)";
  if (WIFSIGNALED(child.waitStatus))
    return "crashed with signal " + std::to_string(WTERMSIG(child.waitStatus));
  return child.output;
}

}  // namespace sw::test
