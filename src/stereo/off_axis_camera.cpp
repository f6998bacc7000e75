#include "stereo/off_axis_camera.h"

namespace sw::stereo {

CameraSpec offAxisCamera(const Screen& screen, const glm::dvec3& eyeRoom,
                         const VolumePlacement& volume) {
  CameraSpec camera;
  camera.projection = Projection::kOffAxis;
  camera.eye = worldFromRoom(volume, eyeRoom);
  camera.screenLL = worldFromRoom(volume, screen.lowerLeftRoom);
  camera.screenLR = worldFromRoom(volume, screen.lowerRightRoom);
  camera.screenUL = worldFromRoom(volume, screen.upperLeftRoom);
  return camera;
}

}  // namespace sw::stereo
