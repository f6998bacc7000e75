#pragma once
// Shared by the extremes suite (tests/extremes, ctest label "extremes", docs/shear-warp.md
// "The extremes"): every case renders one extreme view with both the perspective shear-warp
// renderer and the reference ray caster, and holds the pair to finite output and a stated
// error bound; the error cases must end in one clear sw::Error, never a crash or a hang.
// Volumes and screens are small so that the whole suite runs in well under two minutes.

#include <cstdint>
#include <functional>
#include <string>

#include "core/camera_spec.h"
#include "core/image.h"
#include "reference/image_metrics.h"
#include "shear_warp_test_support.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::test {

// The suite's usual volume and TF: Marschner-Lobb 41^3 (material up to every face, a signal
// near the voxel Nyquist limit) and the semi-transparent TF of shear_warp_accuracy_test.cpp,
// so that every slice's error reaches the pixel.
volume::Volume marschnerLobb();
volume::TransferFunction marschnerLobbTf();
// Half the domain's depth along z in world units: where the +z face (the last slice) lies.
double faceHalfDepth(const volume::Volume& volume);

// Pixels with a NaN or infinite channel.
int64_t nonFinitePixels(const Image& image);

struct ExtremeComparison {
  reference::ImageComparison metrics;  // shear-warp against the reference
  int64_t nonFiniteShearWarp = 0;
  int64_t nonFiniteReference = 0;
  size_t parts = 0;  // factorizations in shear-warp's view plan
};

// Renders `camera` with both renderers at width x height (at least 11x11, the SSIM window)
// and prints one line, labelled `what`, with the measured numbers that the bounds quote.
ExtremeComparison compareWithReference(const std::string& what, const volume::Volume& volume,
                                       const volume::TransferFunction& tf, const CameraSpec& camera,
                                       int width, int height,
                                       const ShearWarpSettings& settings = {});

// compareWithReference, then expects both images finite and shear-warp's PSNR against the
// reference to be at least minPsnr dB.
ExtremeComparison expectNearReference(const std::string& what, const volume::Volume& volume,
                                      const volume::TransferFunction& tf, const CameraSpec& camera,
                                      int width, int height, double minPsnr,
                                      const ShearWarpSettings& settings = {});

// Pixels whose four channels are not bit for bit `want`.
int64_t pixelsDiffering(const Image& image, const glm::vec4& want);

// Root mean square difference of the colour channels over every pixel (images of one size):
// for images too small for compareImages' SSIM window, and for convergence sequences.
double rmseRgb(const Image& a, const Image& b);

// Runs f in a forked child with an alarm of alarmSeconds, so that a crash (SW_CHECK aborts)
// or a hang fails only the test: returns the sw::Error message f threw, or a description of
// what happened instead ("no error", "crashed with signal 6", "hung"), which no expected
// message contains.
std::string errorInChild(const std::function<void()>& f, unsigned alarmSeconds = 20);

}  // namespace sw::test
