// VolPackPeer: see volpack_peer.h for the configuration and the frames. VolPack's API is read
// from its man pages (vpSetVoxelField(3), vpSetLookupShader(3), vpCurrentMatrix(3), ...).

#include "sw-bench/volpack_peer.h"

#include <volpack.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <glm/ext/matrix_transform.hpp>
#include <glm/vec3.hpp>
#include <string>

#include "core/error.h"
#include "core/stopwatch.h"

namespace sw::bench {
namespace {

// Field values 0..255: the uint8 sample, stored in a 16-bit field (see the header).
constexpr int kFieldMax = 255;
constexpr int kTableEntries = kFieldMax + 1;

// glm is column-major (m[column][row]); vpMatrix4 is row-major (m[row][column]), both acting
// on column vectors.
void toVolPack(const glm::dmat4& m, vpMatrix4 out) {
  for (int row = 0; row < 4; ++row) {
    for (int column = 0; column < 4; ++column) out[row][column] = m[column][row];
  }
}

}  // namespace

bool isGreyTransferFunction(const volume::TransferFunction& tf) {
  for (const volume::TfPoint& p : tf.points()) {
    if (p.r != p.g || p.g != p.b) return false;
  }
  return true;
}

namespace {

int64_t rawVoxelBytes(const volume::Dims& dims) {
  return dims.count() * static_cast<int64_t>(sizeof(uint16_t));
}

// What VolPack cannot take, refused before a context exists.
void checkPeerInputs(const volume::Volume& volume, const volume::TransferFunction& tf,
                     const VolPackOptions& options) {
  if (volume.type() != volume::SampleType::kUint8) {
    fail("VolPackPeer",
         std::string("VolPack's lookup tables are indexed by 8-bit samples; got a ") +
             volume::sampleTypeName(volume.type()) + " volume (convert it to uint8 first)");
  }
  const volume::Dims& dims = volume.dims();
  for (int axis = 0; axis < 3; ++axis) {
    if (dims[axis] < 1 || dims[axis] > VP_MAX_VOLUME_DIM) {
      fail("VolPackPeer", "volume " + volume::dimsText(dims) + " has an axis outside [1, " +
                              std::to_string(VP_MAX_VOLUME_DIM) + "], VolPack's compiled-in limit");
    }
  }
  const int64_t rawBytes = rawVoxelBytes(dims);
  if (rawBytes > INT_MAX) {
    fail("VolPackPeer", "volume " + volume::dimsText(dims) +
                            " needs more voxel bytes than VolPack's int sizes can hold");
  }
  if (!(options.minVoxelOpacity >= 0.0 && options.minVoxelOpacity <= 1.0)) {
    fail("VolPackPeer", "min voxel opacity must be in [0, 1]");
  }
  if (!(options.maxRayOpacity > 0.0 && options.maxRayOpacity <= 1.0)) {
    fail("VolPackPeer", "max ray opacity must be in (0, 1]");
  }
  if (!(options.orthoHeight > 0.0 && std::isfinite(options.orthoHeight))) {
    fail("VolPackPeer", "ortho height must be a positive number of world units");
  }
  if (options.grey && !isGreyTransferFunction(tf)) {
    fail("VolPackPeer",
         "the grey (one-channel) path needs a grey TF (r == g == b at every "
         "point); drop the grey option for " +
             tf.text());
  }
}

}  // namespace

VolPackPeer::VolPackPeer(const volume::Volume& volume, const volume::TransferFunction& tf,
                         const VolPackOptions& options)
    : mOptions(options) {
  const sw::Stopwatch setupClock;
  checkPeerInputs(volume, tf, options);
  mColorChannels = options.grey ? 1 : 3;

  mContext = vpCreateContext();
  if (mContext == nullptr) fail("VolPackPeer", "vpCreateContext failed (out of memory?)");
  setVoxels(volume);
  setTables(tf);
  setModel(volume);
  const sw::Stopwatch classifyClock;
  check(vpClassifyVolume(mContext), "vpClassifyVolume");
  mClassifyMs = classifyClock.elapsedMs();

  int sizeX = 0, sizeY = 0, sizeZ = 0;
  check(vpGeti(mContext, VP_VIEW_X_SIZE, &sizeX), "vpGeti(VP_VIEW_X_SIZE)");
  check(vpGeti(mContext, VP_VIEW_Y_SIZE, &sizeY), "vpGeti(VP_VIEW_Y_SIZE)");
  check(vpGeti(mContext, VP_VIEW_Z_SIZE, &sizeZ), "vpGeti(VP_VIEW_Z_SIZE)");
  mClassifiedBytes = static_cast<int64_t>(sizeX) + sizeY + sizeZ;
  mSetupMs = setupClock.elapsedMs();
}

// One 16-bit field per voxel holding the uint8 sample.
void VolPackPeer::setVoxels(const volume::Volume& volume) {
  const volume::Dims& dims = volume.dims();
  const int nx = static_cast<int>(dims.x), ny = static_cast<int>(dims.y),
            nz = static_cast<int>(dims.z);
  const uint8_t* samples = volume.samples<uint8_t>();
  mVoxels.assign(samples, samples + dims.count());
  constexpr int kVoxelBytes = static_cast<int>(sizeof(uint16_t));
  check(vpSetVolumeSize(mContext, nx, ny, nz), "vpSetVolumeSize");
  // One field, used both for shading (the first num_shade_fields fields survive into the
  // classified volume) and as the single classification parameter.
  check(vpSetVoxelSize(mContext, kVoxelBytes, 1, 1, 1), "vpSetVoxelSize");
  check(vpSetVoxelField(mContext, 0, kVoxelBytes, 0, kFieldMax), "vpSetVoxelField");
  check(vpSetRawVoxels(mContext, mVoxels.data(), static_cast<int>(rawVoxelBytes(dims)), kVoxelBytes,
                       kVoxelBytes * nx, kVoxelBytes * nx * ny),
        "vpSetRawVoxels");
}

// The TF as VolPack's opacity table and lookup shader, and the opacity thresholds.
void VolPackPeer::setTables(const volume::TransferFunction& tf) {
  const VolPackOptions& options = mOptions;
  mOpacityTable.resize(kTableEntries);
  mColorTable.resize(static_cast<size_t>(kTableEntries * mColorChannels));
  for (int x = 0; x < kTableEntries; ++x) {
    const glm::dvec4 rgba = tf.evaluate(static_cast<double>(x) / kFieldMax);
    double alpha = rgba.a;
    if (options.roundOpacity && alpha > 0.0) alpha = std::fmin(1.0, alpha + 0.5 / 255.0);
    mOpacityTable[static_cast<size_t>(x)] = static_cast<float>(alpha);
    for (int c = 0; c < mColorChannels; ++c) {
      mColorTable[static_cast<size_t>(x * mColorChannels + c)] =
          static_cast<float>(255.0 * rgba[c]);
    }
  }
  check(vpSetClassifierTable(mContext, 0, 0, mOpacityTable.data(),
                             static_cast<int>(mOpacityTable.size() * sizeof(float))),
        "vpSetClassifierTable");
  check(vpSetLookupShader(mContext, mColorChannels, 1, 0, mColorTable.data(),
                          static_cast<int>(mColorTable.size() * sizeof(float)), 0, nullptr, 0),
        "vpSetLookupShader");
  check(vpSetd(mContext, VP_MIN_VOXEL_OPACITY, options.minVoxelOpacity),
        "vpSetd(VP_MIN_VOXEL_OPACITY)");
  check(vpSetd(mContext, VP_MAX_RAY_OPACITY, options.maxRayOpacity), "vpSetd(VP_MAX_RAY_OPACITY)");
  check(vpEnable(mContext, VP_DEPTH_CUE, 0), "vpEnable(VP_DEPTH_CUE)");
}

void VolPackPeer::setModel(const volume::Volume& volume) {
  const volume::Dims& dims = volume.dims();
  // worldFromObject: VolPack's object frame has voxel index i at (i - n/2) / N; the contract
  // has its centre at (i + 0.5 - n/2) * s / m.
  const double maxCount = static_cast<double>(std::max({dims.x, dims.y, dims.z}));
  const glm::dvec3 spacing = volume.spacing();
  const double worldScale = volume.worldScale();  // 1 / m
  const glm::dmat4 worldFromObject = glm::translate(glm::dmat4(1.0), 0.5 * spacing * worldScale) *
                                     glm::scale(glm::dmat4(1.0), maxCount * spacing * worldScale);
  vpMatrix4 model;
  toVolPack(worldFromObject, model);
  check(vpCurrentMatrix(mContext, VP_MODEL), "vpCurrentMatrix(VP_MODEL)");
  check(vpSetMatrix(mContext, model), "vpSetMatrix(VP_MODEL)");
}

VolPackPeer::~VolPackPeer() {
  if (mContext != nullptr) vpDestroyContext(mContext);
}

void VolPackPeer::check(unsigned result, const char* call) const {
  if (result == VP_OK) return;
  const char* text = vpGetErrorString(result);
  fail("VolPack", std::string(call) + " failed: " + (text != nullptr ? text : "unknown error") +
                      " (code " + std::to_string(result) + ")");
}

glm::dmat4 VolPackPeer::eyeFromWorldForRotation(double angleDeg) {
  const double angle = glm::radians(angleDeg);
  const glm::dvec3 eye{std::sin(angle), 0.0, std::cos(angle)};
  return glm::lookAt(eye, glm::dvec3(0.0), glm::dvec3(0.0, 1.0, 0.0));
}

VolPackFrame VolPackPeer::renderRotation(double angleDeg, int width, int height) {
  return render(eyeFromWorldForRotation(angleDeg), width, height);
}

VolPackFrame VolPackPeer::render(const glm::dmat4& eyeFromWorld, int width, int height) {
  constexpr int kMaxImageEdge = 1 << 15;
  if (width < 1 || height < 1 || width > kMaxImageEdge || height > kMaxImageEdge) {
    fail("VolPackPeer", "image size " + std::to_string(width) + "x" + std::to_string(height) +
                            " outside [1, " + std::to_string(kMaxImageEdge) + "] per edge");
  }
  setImage(width, height);
  setView(eyeFromWorld, width, height);
  VolPackFrame frame;
  const sw::Stopwatch renderClock;
  const unsigned result = vpRenderClassifiedVolume(mContext);
  frame.renderMs = renderClock.elapsedMs();
  check(result, "vpRenderClassifiedVolume");

  check(vpGeti(mContext, VP_VIEW_AXIS, &frame.principalAxis), "vpGeti(VP_VIEW_AXIS)");
  check(vpGeti(mContext, VP_INTERMEDIATE_WIDTH, &frame.intermediateWidth),
        "vpGeti(VP_INTERMEDIATE_WIDTH)");
  check(vpGeti(mContext, VP_INTERMEDIATE_HEIGHT, &frame.intermediateHeight),
        "vpGeti(VP_INTERMEDIATE_HEIGHT)");

  frame.image = readImage(width, height);
  return frame;
}

// VolPack's output buffer, kept while the size stays.
void VolPackPeer::setImage(int width, int height) {
  const int bytesPerPixel = mColorChannels == 1 ? 2 : 4;
  if (width != mImageWidth || height != mImageHeight) {
    mPixels.assign(static_cast<size_t>(width) * static_cast<size_t>(height) *
                       static_cast<size_t>(bytesPerPixel),
                   0);
    mImageWidth = width;
    mImageHeight = height;
  }
  check(vpSetImage(mContext, mPixels.data(), width, height, width * bytesPerPixel,
                   mColorChannels == 1 ? VP_LUMINANCEA : VP_RGBA),
        "vpSetImage");
}

void VolPackPeer::setView(const glm::dmat4& eyeFromWorld, int width, int height) {
  // The view: the caller's rigid eyeFromWorld without its depth translation (which cannot
  // change a parallel image), so that the volume stays within sqrt(3)/2 of eye z = 0.
  glm::dmat4 view = eyeFromWorld;
  view[3][2] = 0.0;
  vpMatrix4 viewMatrix;
  toVolPack(view, viewMatrix);
  check(vpCurrentMatrix(mContext, VP_VIEW), "vpCurrentMatrix(VP_VIEW)");
  check(vpSetMatrix(mContext, viewMatrix), "vpSetMatrix(VP_VIEW)");

  // clipFromEye, a parallel window shifted by half a pixel on both axes: VolPack pixel column
  // px sees eye x = left + px * pixel, which must be the contract's centre
  // -halfWidth + (px + 0.5) * pixel; VolPack row r (from the bottom) becomes our row H - 1 - r,
  // whose centre is at eye y = -halfHeight + (r + 0.5) * pixel. Pixels are square:
  // pixel = orthoHeight / H. Depth: z_clip = -z_eye. vpWindow's z row (+2 / (far - near))
  // makes vpRenderClassifiedVolume composite the far side first (checked against sw-render:
  // the view down -z showed the volume's z = 0 face), so the row is negated and the slice
  // nearest the eye is composited first. Nothing is clipped in depth.
  const double pixel = mOptions.orthoHeight / height;
  const double halfHeight = 0.5 * mOptions.orthoHeight;
  const double halfWidth = 0.5 * pixel * width;
  const double left = -halfWidth + 0.5 * pixel, right = halfWidth + 0.5 * pixel;
  const double bottom = -halfHeight + 0.5 * pixel, top = halfHeight + 0.5 * pixel;
  glm::dmat4 clipFromEye(0.0);
  clipFromEye[0][0] = 2.0 / (right - left);
  clipFromEye[3][0] = -(left + right) / (right - left);
  clipFromEye[1][1] = 2.0 / (top - bottom);
  clipFromEye[3][1] = -(bottom + top) / (top - bottom);
  clipFromEye[2][2] = -1.0;
  clipFromEye[3][3] = 1.0;
  vpMatrix4 projection;
  toVolPack(clipFromEye, projection);
  check(vpCurrentMatrix(mContext, VP_PROJECT), "vpCurrentMatrix(VP_PROJECT)");
  check(vpSetMatrix(mContext, projection), "vpSetMatrix(VP_PROJECT)");
  check(vpCurrentMatrix(mContext, VP_MODEL), "vpCurrentMatrix(VP_MODEL)");
}

// VolPack's image (rows from the bottom, 8-bit) as ours (row 0 at the top, 0..1).
Image VolPackPeer::readImage(int width, int height) const {
  const int bytesPerPixel = mColorChannels == 1 ? 2 : 4;
  Image image(width, height);
  const size_t scanBytes = static_cast<size_t>(width) * static_cast<size_t>(bytesPerPixel);
  for (int row = 0; row < height; ++row) {
    const unsigned char* source = mPixels.data() + static_cast<size_t>(row) * scanBytes;
    const int y = height - 1 - row;
    for (int x = 0; x < width; ++x) {
      const unsigned char* p = source + static_cast<size_t>(x) * static_cast<size_t>(bytesPerPixel);
      glm::vec4& out = image.at(x, y);
      if (mColorChannels == 1) {
        const float grey = static_cast<float>(p[0]) / 255.0f;
        out = glm::vec4(grey, grey, grey, static_cast<float>(p[1]) / 255.0f);
      } else {
        out = glm::vec4(static_cast<float>(p[0]), static_cast<float>(p[1]),
                        static_cast<float>(p[2]), static_cast<float>(p[3])) /
              255.0f;
      }
    }
  }
  return image;
}

}  // namespace sw::bench
