#include "sw-display/display_session.h"

#include <glm/gtc/matrix_transform.hpp>

#include "common/session_flags.h"
#include "core/error.h"

namespace sw::tools {

glm::dmat3 viewFromWorldRotation(const CameraSpec& camera) {
  return glm::dmat3(glm::lookAt(camera.eye, camera.center, camera.up));
}

glm::dmat3 applyDisplaySession(const CLI::App& app, const std::string& path, VolumeChoices& volume,
                               RenderChoices& render) {
  refuseFlagsASessionFixes(app);
  const Session session = readSession(path);
  if (session.render.classification == compositor::Classification::kPreIntegrated)
    fail(path + ": render.classification",
         "preintegrated is composited in process only (sw-render, sw-view); the compositors "
         "take post");
  if (session.render.sliceSamples != 0)
    fail(path + ": render.slice_samples",
         "slice samples are composited in process only (sw-render, sw-view); the compositors "
         "take 0 (auto)");
  if (session.render.opacityCorrection == compositor::OpacityCorrection::kPerFrame)
    fail(path + ": render.opacity_correction",
         "frame is for sw-render and sw-bench; the compositors take ray or off");
  takeSessionSettings(session.render, render);
  if (volume.spec.empty()) volume.spec = session.volume;
  return viewFromWorldRotation(session.camera);
}

}  // namespace sw::tools
