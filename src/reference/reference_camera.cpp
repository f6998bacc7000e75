#include "reference/reference_camera.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace sw::reference {

ReferenceCamera::ReferenceCamera(const CameraSpec& camera, int width, int height)
    : mCamera(camera), mWidth(width), mHeight(height) {
  validateCamera(camera);
  if (camera.projection == Projection::kOffAxis) {
    mRight = glm::normalize(camera.screenLR - camera.screenLL);
    mUp = glm::normalize(camera.screenUL - camera.screenLL);
    mForward = -glm::normalize(glm::cross(mRight, mUp));  // the screen normal faces the eye
    return;
  }
  // glm::lookAt's frame: f towards the centre, s = f x up, u = s x f.
  mForward = glm::normalize(camera.center - camera.eye);
  mRight = glm::normalize(glm::cross(mForward, camera.up));
  mUp = glm::cross(mRight, mForward);
  mHalfHeight = camera.projection == Projection::kPerspective
                    ? std::tan(camera.fovyDeg * std::numbers::pi / 360.0)
                    : camera.orthoHeight / 2.0;
}

Ray ReferenceCamera::ray(int px, int py) const {
  const double near = mCamera.near.value_or(0.0);
  const double sx = (px + 0.5) / mWidth;   // 0 at the left edge, 1 at the right
  const double sy = (py + 0.5) / mHeight;  // 0 at the top edge, 1 at the bottom
  if (mCamera.projection == Projection::kOffAxis) {
    const glm::dvec3 target = mCamera.screenLL + sx * (mCamera.screenLR - mCamera.screenLL) +
                              (1.0 - sy) * (mCamera.screenUL - mCamera.screenLL);
    const glm::dvec3 direction = glm::normalize(target - mCamera.eye);
    return {mCamera.eye, direction, near / glm::dot(direction, mForward)};
  }
  const double ndcX = 2.0 * sx - 1.0;
  const double ndcY = 1.0 - 2.0 * sy;
  const double aspect = mWidth / mHeight;
  if (mCamera.projection == Projection::kPerspective) {
    const glm::dvec3 direction =
        glm::normalize(mForward + ndcX * mHalfHeight * aspect * mRight + ndcY * mHalfHeight * mUp);
    return {mCamera.eye, direction, near / glm::dot(direction, mForward)};
  }
  const glm::dvec3 origin =
      mCamera.eye + ndcX * mHalfHeight * aspect * mRight + ndcY * mHalfHeight * mUp;
  return {origin, mForward, near};
}

}  // namespace sw::reference
