#include "sw-display/display_session.h"

#include <glm/gtc/matrix_transform.hpp>

#include "common/session_flags.h"

namespace sw::tools {

glm::dmat3 viewFromWorldRotation(const CameraSpec& camera) {
  return glm::dmat3(glm::lookAt(camera.eye, camera.center, camera.up));
}

glm::dmat3 applyDisplaySession(const CLI::App& app, const std::string& path, VolumeChoices& volume,
                               RenderChoices& render) {
  refuseFlagsASessionFixes(app);
  const Session session = readSession(path);
  takeSessionSettings(session.render, render);
  if (volume.spec.empty()) volume.spec = session.volume;
  return viewFromWorldRotation(session.camera);
}

}  // namespace sw::tools
