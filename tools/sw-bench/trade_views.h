#pragma once
// The views sw-bench trade measures every setting from (docs/speed-vs-accuracy.md, "views"),
// each a short rotation about the vertical axis through the volume's centre (the paper's path
// of tools/bench_support.h, rotationCamera, in steps of stepDeg), so that VTK's peer, which
// renders exactly that path, sees the same cameras). The eye is `distance` world units from
// the centre (the volume's longest edge is 1, docs/rendering-contract.md), starting at the
// path's frame nearest startDeg from +z (frame firstFrame):
//   far       2.8 away, fovy 30, from 20 degrees (the paper's benchmark view, turned off the
//             axis: at 0 degrees the central ray is perpendicular to the slices, a special
//             case for opacity correction)
//   near      0.05 in front of the +z face, fovy 60, from 0 degrees (the pyramid split's face
//             case)
//   inside    halfway between the centre and the +z face, fovy 90, from 0 (six pyramids)
//   wide      1.2 away, fovy 100, from 20 degrees (strong perspective: rays far from the
//             centre are long)
//   parallel  the far view's directions in parallel projection, 1.5 high (the view VolPack,
//             parallel only, can draw; measured only with the peers)

#include <string>
#include <vector>

#include "core/camera_spec.h"
#include "volume/volume.h"

namespace sw::bench {

struct TradeView {
  std::string name;
  double distance = 2.8;  // world units, eye to the volume's centre
  double fovyDeg = 30.0;
  bool parallel = false;
  double orthoHeight = 1.5;
  double startDeg = 0.0;
  // The rotation path's frame index of the view's frame 0, and the camera of its frame f.
  int firstFrame(double stepDeg) const;
  CameraSpec camera(int frame, double stepDeg) const;
};

// The perspective views above for `volume`, in that order (near and inside depend on the
// volume's extent along z).
std::vector<TradeView> tradeViews(const volume::Volume& volume);
TradeView parallelTradeView();
// The named views of tradeViews; throws sw::Error naming an unknown one.
std::vector<TradeView> tradeViewsNamed(const volume::Volume& volume,
                                       const std::vector<std::string>& names);

}  // namespace sw::bench
