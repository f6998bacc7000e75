#pragma once
// InteractionQuality: the quality policy that keeps a viewer responsive (docs/sessions.md,
// "Responsiveness"). While the user drags or turns the wheel, frames are drawn at a coarse
// quality (fewer intermediate pixels per voxel: the cost of a shear-warp frame falls with the
// square of the quality); once no interaction has come for settleS seconds, one frame at the
// chosen quality follows and then nothing more is drawn until something changes. A change
// that is not a motion (a TF point, a setting) is drawn refined at once: one slow frame, not
// a stream of them.
//
// Time is passed in (seconds on any steady clock), so the policy is tested without sleeping.

#include <optional>

namespace sw::tools {

struct InteractionSettings {
  double coarseFactor = 0.5;  // coarse quality = refined * coarseFactor ...
  double coarseFloor = 0.25;  // ... but not below this (nor above refined)
  double settleS = 0.2;       // no interaction for this long: refine
};

class InteractionQuality {
 public:
  explicit InteractionQuality(const InteractionSettings& settings = {});

  // The user moved the view at time nowS (a drag, the wheel): frames go coarse.
  void moved(double nowS);
  // Something else changed what the image shows: the next frame is drawn refined.
  void changed();

  // The quality of the frame to draw at nowS for the user's chosen quality `refined`, or
  // nullopt when the image on screen is already the refined one of the current state.
  std::optional<double> frameQuality(double nowS, double refined) const;
  // The frame of frameQuality(nowS, refined) was drawn.
  void drawn(double nowS, double refined);

  bool moving(double nowS) const;
  double coarseQuality(double refined) const;

 private:
  InteractionSettings mSettings;
  std::optional<double> mLastMoveS;
  bool mStale = true;         // the state changed since the last frame
  bool mShownCoarse = false;  // the image on screen was drawn coarse
};

}  // namespace sw::tools
