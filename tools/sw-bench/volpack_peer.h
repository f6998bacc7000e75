#pragma once
// VolPackPeer: Lacroute's VolPack library (the parallel-projection shear-warp of Lacroute and
// Levoy, "Fast Volume Rendering Using a Shear-Warp Factorization of the Viewing
// Transformation", SIGGRAPH 1994) set up to render docs/rendering-contract.md's picture of a uint8
// volume under a transfer function, so that shearwall's timings and images can be set beside the
// original implementation. Benchmark code only: nothing in src/ may depend on it.
//
// VolPack configuration (and why):
// - Voxel: one 2-byte field holding the uint8 sample (0..255). It is the classification
//   index and the shading index at once. Two bytes rather than one because
//   vpRenderClassifiedVolume rejects a one-byte shading index (VPERROR_BAD_SHADER): its
//   lookup-shader loops read the index as a 16-bit field, the size of an encoded normal.
// - Classification: one lookup table, opacity[x] = TF alpha at v = x/255, classified once by
//   vpClassifyVolume into VolPack's three run-length-encoded copies (one per principal axis).
//   Voxels with opacity <= minVoxelOpacity (VP_MIN_VOXEL_OPACITY, default 0: only fully
//   transparent voxels are dropped; 0 is also VolPack's smallest accepted value) are skipped.
//   VolPack stores opacity as 8 bits by truncation (opacity * 255 cast to int); with
//   roundOpacity the table holds alpha + 0.5/255 where alpha > 0, so that the truncation
//   rounds to nearest and fully transparent voxels stay transparent.
// - Shading: no lighting. vpSetLookupShader with one material and a colour table indexed by
//   the sample: colour[x] = 255 * TF rgb at x/255 (VolPack's colours run 0..255). VolPack
//   multiplies the looked-up colour by the voxel's opacity, which is the contract's
//   associated colour a * c. A grey TF (r == g == b everywhere) may use VolPack's one-channel
//   path (grey = true), the same picture in fewer operations; RGB is the default.
// - Early ray termination: VP_MAX_RAY_OPACITY = maxRayOpacity (default 0.99 to match
//   shearwall's renderers; VolPack's own default is 1.0 and 0.95 its suggestion).
// - Depth cueing, shadows, min-max octree: off / unused.
//
// Frames and conventions. World is docs/rendering-contract.md's: the volume centred at the origin,
// longest physical edge 1 world unit. VolPack's object frame puts voxel (i, j, k) at (i, j, k) / N
// - n / (2N), N = max(nx, ny, nz), a half voxel off the contract's voxel centres and without voxel
// spacing; the model matrix worldFromObject corrects both. The view matrix is the caller's
// eyeFromWorld (eye looks down -z, y up, as glm::lookAt). The projection is a parallel window
// orthoHeight world units high (width from the aspect ratio), shifted by half a pixel because
// VolPack samples output pixel (px, py) at image coordinate (px, py) where the contract samples its
// centre (px + 0.5, py + 0.5). VolPack's output row 0 is the bottom of the picture; the returned
// sw::Image has row 0 at the top. The projection's depth row is z_clip = -z_eye, the negation of
// vpWindow's: with vpWindow's sign vpRenderClassifiedVolume composites the far side first (the view
// down -z showed the volume's z = 0 face; checked against sw-render).
//
// Known departures from the contract (VolPack's algorithm, not this setup): pre-classified
// opacities and colours resampled bilinearly within each slice and composited once per slice
// (no interpolation between slices), opacity corrected for the slice-to-slice ray length
// 1 - (1 - a)^sqrt(1 + shear_i^2 + shear_j^2), which equals the contract's correction only for
// isotropic spacing, 8-bit classified opacity, 8-bit output channels truncated (not rounded)
// after a bilinear warp. VolPack is single-threaded.

#include <cstddef>
#include <cstdint>
#include <glm/mat4x4.hpp>
#include <vector>

#include "core/image.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

struct _vp_context;  // VolPack's vpContext, kept out of this header

namespace sw::bench {

struct VolPackOptions {
  double minVoxelOpacity = 0.0;  // VP_MIN_VOXEL_OPACITY, in [0, 1]
  double maxRayOpacity = 0.99;   // VP_MAX_RAY_OPACITY, in (0, 1]
  double orthoHeight = 1.5;      // world-space height of the parallel view
  bool roundOpacity = true;      // see the header comment
  bool grey = false;             // one colour channel; requires a grey TF
};

struct VolPackFrame {
  Image image;                // row 0 at the top, rgb = C (black background), a = 1 - T
  double renderMs = 0.0;      // the vpRenderClassifiedVolume call alone
  int principalAxis = -1;     // VP_VIEW_AXIS: 0 = x, 1 = y, 2 = z (object axes)
  int intermediateWidth = 0;  // VolPack's sheared intermediate image
  int intermediateHeight = 0;
};

// True when r == g == b at every control point, so that VolPack's one-channel (luminance)
// path draws the same picture as its RGB path.
bool isGreyTransferFunction(const volume::TransferFunction& tf);

class VolPackPeer {
 public:
  // Builds the voxel array and tables and classifies once. Throws sw::Error for a volume
  // that is not uint8, a dimension above VolPack's limit (1024), bad options, a colour TF
  // with grey = true, or a VolPack error.
  VolPackPeer(const volume::Volume& volume, const volume::TransferFunction& tf,
              const VolPackOptions& options = {});
  ~VolPackPeer();
  VolPackPeer(const VolPackPeer&) = delete;
  VolPackPeer& operator=(const VolPackPeer&) = delete;

  // Parallel view with the given eyeFromWorld (a rigid transform; its z translation has no
  // effect on a parallel image and is ignored). Throws sw::Error for a bad size or a VolPack
  // error.
  VolPackFrame render(const glm::dmat4& eyeFromWorld, int width, int height);
  // The benchmark path: viewed from direction R_y(angleDeg) * (0, 0, 1), i.e. angle 0 looks
  // along -z, positive angles turn the eye counter-clockwise seen from +y.
  VolPackFrame renderRotation(double angleDeg, int width, int height);
  static glm::dmat4 eyeFromWorldForRotation(double angleDeg);

  double classifyMs() const { return mClassifyMs; }  // vpClassifyVolume alone
  double setupMs() const { return mSetupMs; }        // whole constructor, classification included
  int64_t classifiedBytes() const { return mClassifiedBytes; }  // all three RLE copies
  int colorChannels() const { return mColorChannels; }
  const VolPackOptions& options() const { return mOptions; }

 private:
  void check(unsigned result, const char* call) const;
  // The constructor's stages, in its order.
  void setVoxels(const volume::Volume& volume);
  void setTables(const volume::TransferFunction& tf);
  void setModel(const volume::Volume& volume);
  // render()'s stages.
  void setImage(int width, int height);
  void setView(const glm::dmat4& eyeFromWorld, int width, int height);
  Image readImage(int width, int height) const;

  _vp_context* mContext = nullptr;
  VolPackOptions mOptions;
  int mColorChannels = 3;
  // VolPack keeps pointers to these and never frees them; they live as long as the context.
  std::vector<uint16_t> mVoxels;
  std::vector<float> mOpacityTable;
  std::vector<float> mColorTable;
  std::vector<unsigned char> mPixels;
  int mImageWidth = 0;
  int mImageHeight = 0;
  double mClassifyMs = 0.0;
  double mSetupMs = 0.0;
  int64_t mClassifiedBytes = 0;
};

}  // namespace sw::bench
