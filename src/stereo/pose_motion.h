#pragma once
// Whether the view moved between two frames: the head (position, orientation) or the volume's
// placement in the room (centre, size, rotation) changed by more than a threshold. The motion
// rule of adaptive quality (tools/common/quality_controller.h) refines a view only once this
// has said "still" for some frames; the thresholds sit above a tracker's jitter at rest and far
// below any motion a viewer sees (the rotation path turns the volume 2 degrees a frame).
// Units: metres and degrees, per frame. Never throws.

#include "stereo/observer.h"
#include "stereo/volume_placement.h"

namespace sw::stereo {

struct MotionThresholds {
  double positionM = 0.001;    // head or volume centre moved farther than this
  double angleDeg = 0.1;       // head or volume turned by more than this
  double relativeSize = 1e-3;  // volume size changed by more than this fraction
};

struct PoseSample {
  HeadPose head;
  VolumePlacement volume;
};

// The angle of the rotation that takes roomFromHead `a` to `b`, in degrees, in [0, 180].
double turnDeg(const glm::dquat& a, const glm::dquat& b);
// The same for two rotation matrices (orthonormal, determinant +1).
double turnDeg(const glm::dmat3& a, const glm::dmat3& b);

bool poseMoved(const PoseSample& before, const PoseSample& after,
               const MotionThresholds& thresholds = {});

}  // namespace sw::stereo
