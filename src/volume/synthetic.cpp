// Synthetic volumes by name. Marschner-Lobb: S. R. Marschner and R. J. Lobb, "An Evaluation of
// Reconstruction Filters for Volume Rendering", IEEE Visualization '94 (the formula as in
// docs/shear-warp.md). The engine and Shepp-Logan phantoms cite their sources in their files.
#include "volume/synthetic.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/parse.h"
#include "volume/engine_phantom.h"
#include "volume/memory_budget.h"
#include "volume/shepp_logan.h"

namespace sw::volume {
namespace {

constexpr int64_t kMaxSize = 65536;

// Voxel centre i of n on [-1, 1], voxel 0 at -1 and voxel n-1 at +1 (a single voxel sits at
// 0): the rendered domain of docs/rendering-contract.md, first to last voxel centre, is then [-1,
// 1]^3.
double cubeCoordinate(int64_t i, int64_t n) {
  if (n == 1) return 0.0;
  return -1.0 + 2.0 * static_cast<double>(i) / static_cast<double>(n - 1);
}

void fillMarschnerLobb(Volume& volume) {
  constexpr double kFm = 6.0;
  constexpr double kAlpha = 0.25;
  constexpr double kPi = std::numbers::pi;
  const Dims& n = volume.dims();
  uint16_t* out = volume.samples<uint16_t>();
  for (int64_t k = 0; k < n.z; ++k) {
    const double z = cubeCoordinate(k, n.z);
    for (int64_t j = 0; j < n.y; ++j) {
      const double y = cubeCoordinate(j, n.y);
      uint16_t* row = out + volume.index(0, j, k);
      for (int64_t i = 0; i < n.x; ++i) {
        const double x = cubeCoordinate(i, n.x);
        const double r = std::sqrt(x * x + y * y);
        const double rhoR = std::cos(2.0 * kPi * kFm * std::cos(kPi * r / 2.0));
        const double rho =
            (1.0 - std::sin(kPi * z / 2.0) + kAlpha * (1.0 + rhoR)) / (2.0 * (1.0 + kAlpha));
        row[i] = static_cast<uint16_t>(std::lround(65535.0 * std::clamp(rho, 0.0, 1.0)));
      }
    }
  }
}

void fillSphere(Volume& volume) {
  const Dims& n = volume.dims();
  const SphereGeometry ball = sphereGeometry(n);
  uint8_t* out = volume.samples<uint8_t>();
  for (int64_t k = 0; k < n.z; ++k) {
    const double dz = static_cast<double>(k) - ball.centerZ;
    for (int64_t j = 0; j < n.y; ++j) {
      const double dy = static_cast<double>(j) - ball.centerY;
      uint8_t* row = out + volume.index(0, j, k);
      for (int64_t i = 0; i < n.x; ++i) {
        const double dx = static_cast<double>(i) - ball.centerX;
        // Signed distance in voxels, positive outside; the ramp puts the 50% level exactly
        // on the sphere.
        const double distance = std::sqrt(dx * dx + dy * dy + dz * dz) - ball.radius;
        row[i] = static_cast<uint8_t>(std::lround(255.0 * std::clamp(0.5 - distance, 0.0, 1.0)));
      }
    }
  }
}

void fillFog(Volume& volume) {
  std::fill_n(volume.samples<uint8_t>(), volume.voxelCount(), uint8_t{64});
}

struct Generator {
  const char* name;
  Dims defaultDims;
  SampleType type;
  void (*fill)(Volume&);
  const char* note;
};

const Generator kGenerators[] = {
    {"engine",
     {256, 256, 110},
     SampleType::kUint8,
     [](Volume& v) { fillEngine(v); },
     "CT-like cast machine part standing in for the GE engine block: air 0, cast metal "
     "~155-177, steel shafts ~236-248, partial-volume edges"},
    {"marschner-lobb",
     {41, 41, 41},
     SampleType::kUint16,
     fillMarschnerLobb,
     "Marschner-Lobb fM=6 alpha=0.25 on [-1,1]^3 (voxels 0 and n-1 at -1 and +1), "
     "round(rho*65535)"},
    {"sphere",
     {64, 64, 64},
     SampleType::kUint8,
     fillSphere,
     "ball of radius 0.4*min(n) voxels at the volume centre, 255 inside, one-voxel "
     "partial-volume edge"},
    {"fog", {64, 64, 64}, SampleType::kUint8, fillFog, "constant density box, every sample 64"},
    {"shepp-logan",
     {128, 128, 128},
     SampleType::kUint8,
     fillSheppLogan,
     "3D modified Shepp-Logan head phantom on [-1,1]^3, density clamped to [0,1] times 255"},
};

std::string knownNames() {
  std::string text;
  for (const Generator& g : kGenerators) text += (text.empty() ? "" : ", ") + std::string(g.name);
  return text;
}

const Generator& generatorOf(std::string_view spec) {
  const std::string where = std::string(kSyntheticPrefix) + std::string(spec);
  const std::string name(spec.substr(0, spec.find(':')));
  const auto found = std::find_if(std::begin(kGenerators), std::end(kGenerators),
                                  [&](const Generator& g) { return name == g.name; });
  if (found == std::end(kGenerators))
    fail(where, "unknown synthetic volume '" + name + "' (known: " + knownNames() + ")");
  return *found;
}

}  // namespace

std::vector<std::string> syntheticNames() {
  std::vector<std::string> names;
  for (const Generator& g : kGenerators) names.emplace_back(g.name);
  return names;
}

SphereGeometry sphereGeometry(const Dims& dims) {
  const auto centre = [](int64_t count) { return static_cast<double>(count - 1) / 2.0; };
  return {centre(dims.x), centre(dims.y), centre(dims.z),
          0.4 * static_cast<double>(std::min({dims.x, dims.y, dims.z}))};
}

VolumeDescription describeSynthetic(std::string_view spec, const LoadOptions& options) {
  const std::string where = std::string(kSyntheticPrefix) + std::string(spec);
  const size_t colon = spec.find(':');
  const Generator& generator = generatorOf(spec);
  const std::string qualified = std::string(kSyntheticPrefix) + generator.name;

  Dims dims = generator.defaultDims;
  if (colon != std::string_view::npos)
    parseSize3(spec.substr(colon + 1), where, kMaxSize, dims.x, dims.y, dims.z);
  checkMemoryBudget(dims, generator.type, options.memoryBudgetBytes, qualified);

  VolumeDescription description;
  description.spec = where;
  description.synthetic = true;
  description.type = generator.type;
  description.dims = dims;
  description.spacing = glm::dvec3(1.0, 1.0, 1.0);
  description.info.source = qualified + ":" + dimsText(dims);
  description.info.format = "synthetic";
  description.info.note = generator.note;
  return description;
}

Volume makeSynthetic(std::string_view spec, const LoadOptions& options) {
  const VolumeDescription description = describeSynthetic(spec, options);
  Volume volume(description.type, description.dims, description.spacing);
  generatorOf(spec).fill(volume);
  volume.info = description.info;
  volume.finalize();
  return volume;
}

}  // namespace sw::volume
