#pragma once
// ViewApp: sw-view's frame loop (tools/sw-view/README.md). Each frame: window events, the
// panels (which edit the session: TF, settings, stereo, session files), the pointer (which
// moves the camera), then, when the interaction policy asks for one (common/
// interaction_quality.h: coarse while the pointer moves, refined once it stops, nothing while
// nothing changes), a new image per eye from the in-process renderer; the images go into the
// window pixel for pixel (pipes/window_output.h) with the panels over them. A scripted run
// (--frames N) renders every frame refined and writes the last frame's framebuffer. With
// --connect or --launch the images come from compositor ranks (rank_compositing.h) instead.
// Quad-buffer stereo needs a window of its own (its visual is chosen when the window is made):
// choosing it in the panel, or leaving it, opens a new window after the frame, or says in the
// panel why the driver offers none and keeps the mode it had.

#include <chrono>
#include <memory>
#include <optional>
#include <vector>

#include "common/interaction_quality.h"
#include "pipes/window_output.h"
#include "sw-view/gui_context.h"
#include "sw-view/rank_compositing.h"
#include "sw-view/settings_panel.h"
#include "sw-view/stats_overlay.h"
#include "sw-view/tf_panel.h"
#include "sw-view/view_options.h"
#include "sw-view/view_rate.h"
#include "sw-view/view_renderer.h"

namespace sw::tools {

class ViewApp {
 public:
  // Loads the volume, then opens the window (throws sw::Error for either, one line).
  explicit ViewApp(const ViewOptions& options);
  int run();

 private:
  double nowS() const;
  void frame(bool last);
  void drawPanels();
  void applyPanelActions(const PanelActions& actions);
  void loadSession(const std::string& path);
  void saveSession(const std::string& path);
  // Composes the eyes in mStereo's way and sizes the window to show each eye at this size.
  void showStereo(int eyeWidth, int eyeHeight);
  void renderIfDue();
  void eyeSize(int& width, int& height) const;
  void reopenWindow();
  std::vector<const Image*> shownImages() const;
  std::vector<CameraSpec> eyeCameras(int eyeWidth, int eyeHeight) const;

  ViewOptions mOptions;
  Session mSession;
  pipes::StereoMode mStereo;
  std::vector<int64_t> mHistogram;  // before mRenderer, whose loading fills it
  std::unique_ptr<ViewRenderer> mRenderer;
  std::unique_ptr<RankCompositing> mRanks;  // null: compositing on local threads
  std::unique_ptr<pipes::WindowOutput> mWindow;
  std::unique_ptr<GuiContext> mGui;
  TfPanel mTfPanel;
  SettingsPanel mSettingsPanel;
  StatsOverlay mStats;
  InteractionQuality mPolicy;
  ViewRate mRate;            // --target-fps: the moving frames' quality
  std::string mRenderError;  // the last frame the renderer refused, shown in the panel
  int mRenderedWidth = 0, mRenderedHeight = 0;
  // A stereo change to or from quad-buffer, done after the frame: the mode before it and the
  // eye size the new window keeps.
  struct Reopen {
    pipes::StereoMode previous;
    int eyeWidth, eyeHeight;
  };
  std::optional<Reopen> mReopen;
  std::chrono::steady_clock::time_point mStart = std::chrono::steady_clock::now();
};

}  // namespace sw::tools
