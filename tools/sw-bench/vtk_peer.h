#pragma once
// VtkPeer: VTK's fixed-point CPU ray caster (vtkFixedPointVolumeRayCastMapper, Debian's
// python3-vtk9) as an optional timing and image peer in sw-bench's run. The renderer lives
// in tools/sw-bench/vtk_peer.py, which places the volume, maps the transfer function and
// sets the cameras as docs/rendering-contract.md says (its comments give each choice); this class
// hands it the volume through a private temporary folder, gives it a private Xvfb display, and
// drives it one frame at a time over its stdin/stdout, so that VTK's frames interleave with the
// other renderers' in the same loop.
//
// Every wait is bounded (start-up, each frame, shutdown). Nothing here throws once start()
// has returned a peer: a peer that dies or hangs mid-run reports why (failure()) and
// renders nothing more, and the benchmark carries on without it. The destructor ends the
// script and the X server and removes the temporary folder.

#include <memory>
#include <optional>
#include <string>

#include "core/image.h"
#include "process/child_process.h"
#include "process/xvfb_server.h"
#include "sw-bench/temp_directory.h"
#include "volume/transfer_function.h"
#include "volume/volume.h"

namespace sw::bench {

struct VtkPeerOptions {
  std::string python;  // interpreter; empty: /usr/bin/python3 (where Debian's VTK is), else
                       // python3 on PATH
  std::string script;  // empty: vtk_peer.py beside the executable, else in the source tree
  int threads = 1;     // the mapper's threads, >= 1
  // Ray step in voxels of the smallest spacing. 1 by default: shear-warp takes one sample
  // per slice, so a one-voxel step asks VTK for about the same samples per ray.
  double sampleDistanceVoxels = 1.0;
  int width = 512, height = 512;
  double fovyDeg = 30.0;
  double distance = 2.8;  // eye distance, world units (the rotation path of bench_support.h)
  double stepDeg = 2.0;
  double startTimeoutS = 120.0;  // python start, VTK import, volume read, warm-up frame
  double frameTimeoutS = 60.0;
};

struct VtkPeerInfo {
  std::string vtkVersion;
  int threads = 0;  // what the mapper reports it uses
  double warmupMs = 0.0;
  double sampleDistanceWorld = 0.0;
  double opacityUnitDistanceWorld = 0.0;
  std::string python;
};

class VtkPeer {
 public:
  // Starts the peer and waits until it has rendered its warm-up frame. Returns nullptr and
  // sets whyNot (one line: python, vtk or Xvfb missing, a timeout, the script's own error)
  // when it cannot.
  static std::unique_ptr<VtkPeer> start(const volume::Volume& volume,
                                        const volume::TransferFunction& tf,
                                        const VtkPeerOptions& options, std::string& whyNot);
  ~VtkPeer();
  VtkPeer(const VtkPeer&) = delete;
  VtkPeer& operator=(const VtkPeer&) = delete;

  // Milliseconds of the Render() call for frame `frame` of the path; nullopt once the peer
  // has failed.
  std::optional<double> renderFrame(int frame);
  // Frame `frame` as the 8-bit RGB image VTK drew (alpha 1: VTK's window has none); nullopt
  // once the peer has failed.
  std::optional<Image> capture(int frame);

  const VtkPeerInfo& info() const { return mInfo; }
  const std::string& failure() const { return mFailure; }  // empty while healthy

 private:
  VtkPeer() = default;
  // The next JSON reply; nullopt (and mFailure set) on a timeout, an exit or an error reply.
  std::optional<std::string> reply(double timeoutS, const char* waitingFor);
  void markFailed(const std::string& why);

  VtkPeerOptions mOptions;
  VtkPeerInfo mInfo;
  std::unique_ptr<TempDirectory> mFolder;
  std::unique_ptr<process::XvfbServer> mX;
  std::unique_ptr<process::ChildProcess> mScript;
  std::string mFailure;
};

}  // namespace sw::bench
