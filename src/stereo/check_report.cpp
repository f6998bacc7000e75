#include "stereo/check_report.h"

#include "core/parse.h"
#include "stereo/off_axis_camera.h"
#include "stereo/volume_visibility.h"

namespace sw::stereo {

std::vector<PipeCheck> checkReport(const DisplayConfig& config, int64_t frame) {
  const FrameState state = config.path.frame(frame);
  Observer observer = config.observer;
  observer.head = state.head;
  std::vector<PipeCheck> report;
  for (const Pipe& pipe : config.pipes) {
    const Screen& screen = config.screens[pipe.screenIndex];
    PipeCheck check;
    check.pipe = pipe.name;
    check.screen = pipe.screen;
    check.eye = pipe.eye;
    check.width = pipe.width;
    check.height = pipe.height;
    check.group = pipe.group;
    check.outputFile = pipe.outputFile;
    check.eyeRoom = eyeRoom(observer, pipe.eye);
    const OffAxisProjection projection = offAxisProjection(screen, check.eyeRoom, 1.0);
    check.frustum = projection.frustum;
    check.anglesDeg = frustumAnglesDeg(projection.frustum);
    check.eyeDistance = projection.eyeDistance;
    check.camera = offAxisCamera(screen, check.eyeRoom, state.volume);
    check.seesVolume = screenSeesVolume(screen, check.eyeRoom, state.volume);
    report.push_back(std::move(check));
  }
  return report;
}

namespace {
std::string vec3Text(const glm::dvec3& v) {
  return shortestText(v.x) + "," + shortestText(v.y) + "," + shortestText(v.z);
}
}  // namespace

std::string swRenderViewArguments(const PipeCheck& check) {
  const CameraSpec& c = check.camera;
  return "--eye " + vec3Text(c.eye) + " --screen " + vec3Text(c.screenLL) + ":" +
         vec3Text(c.screenLR) + ":" + vec3Text(c.screenUL) + " --size " +
         std::to_string(check.width) + "x" + std::to_string(check.height);
}

}  // namespace sw::stereo
