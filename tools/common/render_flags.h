#pragma once
// The rendering flags every tool spells the same way, added to a CLI11 app and turned into the
// structs the libraries take (compositor::FrameSettings, net::RenderParameters). A tool adds
// the groups it takes; after app.parse(), resolve() checks every value by the grammar of
// flag_grammar.h and throws sw::Error naming the flag and the value. The flags and their
// ranges (docs/rendering-contract.md gives their meaning):
//   --tf ramp | v:r:g:b:a,...     --tf-file PATH (not both); sw-render also --tf window
//   --quality Q                   intermediate pixels per voxel in (0, 16]
//   --interp nearest | bilinear   --early-termination A in (0, 1]
//   --opacity-correction off | frame | ray   (on: ray)
//   --luminance auto | off        auto: luminance + opacity when the TF has one hue
//   --threads N in [0, 1024]      0: all cores
//   --background R,G,B in [0, 1]
//   --codec raw | rle-image | rle-window | lz4-window | zstd-window
//   --format float32 | float16    --partition equal | cost

#include <CLI/CLI.hpp>
#include <glm/vec3.hpp>
#include <string>

#include "common/flag_grammar.h"
#include "compositor/frame_renderer.h"
#include "compositor/row_partition.h"
#include "compositor/shear_warp_renderer.h"
#include "net/codec.h"
#include "net/protocol.h"
#include "volume/transfer_function.h"

namespace sw::tools {

// The ranges of --quality and --early-termination, shared with the session file reader.
inline constexpr Interval kQualityRange{0.0, 16.0, true, false};
inline constexpr Interval kOpacityRange{0.0, 1.0, true, false};

// What the flags gave, checked.
struct RenderChoices {
  volume::TransferFunction transferFunction = volume::TransferFunction::ramp();
  // --tf window: the ramp over the header's display window (header_window.h), known only once
  // the volume is loaded; transferFunction is then the ramp until the tool replaces it.
  bool headerWindow = false;
  double quality = 1.0;
  compositor::Interpolation interpolation = compositor::Interpolation::kBilinear;
  double earlyTermination = 0.99;
  compositor::OpacityCorrection opacityCorrection = compositor::OpacityCorrection::kPerRay;
  compositor::Classification classification = compositor::Classification::kPost;
  int sliceSamples = 0;  // 0: automatic (CompositeOptions::sliceSamples)
  bool luminance = true;
  int threads = 0;  // 0: all cores
  glm::dvec3 background{0.0};
  net::Codec codec = net::Codec::kRleWindow;
  net::PixelFormat pixelFormat = net::PixelFormat::kFloat32;
  compositor::PartitionMode partition = compositor::PartitionMode::kCost;

  compositor::CompositeOptions compositeOptions() const;
  compositor::FrameSettings frameSettings(int width, int height) const;
  // For the compositors: everything above but the threads (one per rank) and the background
  // (the pipe's warp composites over it). Never throws: every choice travels (protocol 4).
  net::RenderParameters renderParameters() const;
};

// Where a tool's defaults differ from the library's (a benchmark's quality 4, one thread).
struct RenderDefaults {
  double quality = 1.0;
  int threads = 0;
  compositor::PartitionMode partition = compositor::PartitionMode::kCost;
};

// Words of the shared choices, for flags that take lists of them (sw-compositor-bench
// --partition equal,cost).
compositor::PartitionMode parsePartition(const std::string& text, const std::string& flag);
const char* interpolationName(compositor::Interpolation interpolation);
// "off", "frame", "ray": the words --opacity-correction takes (on is a synonym of ray).
const char* opacityCorrectionName(compositor::OpacityCorrection correction);
compositor::OpacityCorrection parseOpacityCorrection(const std::string& text,
                                                     const std::string& flag);

class RenderFlags {
 public:
  explicit RenderFlags(const RenderDefaults& defaults = {});

  // --tf, --tf-file; with headerWindow, --tf window too (the tool must honour
  // RenderChoices::headerWindow; the others refuse the word).
  void addTransferFunction(CLI::App& app, bool headerWindow = false);
  void addQuality(CLI::App& app);  // --quality
  // --interp, --early-termination, --opacity-correction
  void addShading(CLI::App& app);
  void addLuminance(CLI::App& app);  // --luminance
  // --classification post | preintegrated and --slice-samples K.
  void addClassification(CLI::App& app);
  void addThreads(CLI::App& app);     // --threads
  void addBackground(CLI::App& app);  // --background
  void addCodec(CLI::App& app);       // --codec, and --format below
  // --format float32 | float16: the intermediate images' pixels on the wire (sw-render applies
  // it in process, net/wire_round_trip.h).
  void addFormat(CLI::App& app);
  void addPartition(CLI::App& app);  // --partition

  // After app.parse(): every flag checked (the TF file read); throws sw::Error. Flags a tool
  // did not add keep their defaults.
  RenderChoices resolve() const;

 private:
  std::string mTf = "ramp", mTfFile, mQuality, mInterp = "bilinear", mEarlyTermination = "0.99",
              mOpacityCorrection = "on", mClassification = "post", mSliceSamples = "auto",
              mLuminance = "auto", mThreads, mBackground = "0,0,0", mCodec = "rle-window",
              mFormat = "float32", mPartition;
  const CLI::Option* mTfOption = nullptr;
  const CLI::Option* mTfFileOption = nullptr;
  bool mHeaderWindow = false;  // --tf window accepted
};

}  // namespace sw::tools
