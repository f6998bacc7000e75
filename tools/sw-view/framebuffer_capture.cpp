#include "sw-view/framebuffer_capture.h"

#include <GL/gl.h>

#include <cstdint>
#include <vector>

namespace sw::tools {

Image readBackBuffer(int width, int height) {
  std::vector<uint8_t> bytes(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
  Image image(width, height);
  for (int y = 0; y < height; ++y) {
    const uint8_t* row = bytes.data() + static_cast<size_t>(height - 1 - y) *
                                            static_cast<size_t>(width) * 4;  // GL: bottom first
    for (int x = 0; x < width; ++x)
      image.at(x, y) = {row[4 * x] / 255.0f, row[4 * x + 1] / 255.0f, row[4 * x + 2] / 255.0f,
                        1.0f};
  }
  return image;
}

}  // namespace sw::tools
