#include "pipes/gl_warp.h"

#include <GLES3/gl3.h>

#include <algorithm>
#include <cmath>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>
#include <glm/vec2.hpp>

#include "compositor/view_spec.h"
#include "core/check.h"
#include "core/error.h"
#include "core/stopwatch.h"

namespace sw::pipes {

namespace {

// A triangle covering the viewport, from gl_VertexID alone (no vertex buffer).
constexpr const char* kVertexShader = R"(#version 300 es
void main() {
  vec2 corner = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1));
  gl_Position = vec4(corner, 0.0, 1.0);
}
)";

// The CPU warp's arithmetic (compositor/screen_warp.h: centre sampling, zero-outside bilinear,
// compositing over the background; view_factorization.cpp partForScreen), per fragment, in float.
constexpr const char* kFragmentShader = R"(#version 300 es
precision highp float;
precision highp int;
precision highp sampler2D;

uniform sampler2D uImage;       // RGBA32F or RG32F, texel (x, y) = intermediate pixel (x, y)
uniform bool uLuminance;        // RG32F: (l, a), expanded to (uTint l, a) after filtering
uniform vec3 uTint;
uniform ivec4 uWindow;          // texels [x0, x1) x [y0, y1) are valid, zero outside
uniform vec2 uImageSize;        // intermediate image width and height in pixels
uniform vec2 uPixelReference;   // screen point the matrices are relative to
uniform mat3 uIntermediateFromOffset;  // (p - reference, 1) -> homogeneous (u, v, w)
uniform vec3 uBackground;
uniform bool uSelect;           // several parts: keep only this part's pyramids
uniform int uPyramidMask;       // bit (axis * 2 + negative) set: that pyramid is this part's
uniform mat3 uRayFromOffset;    // (p - reference, 1) -> ray direction (index space) times w
uniform vec3 uRayWFromOffset;   // (p - reference, 1) -> w of the unprojected point
uniform vec3 uSpacing;          // physical size of a voxel along x, y, z

out vec4 fragColor;

vec4 texel(int x, int y) {
  if (x < uWindow.x || y < uWindow.y || x >= uWindow.z || y >= uWindow.w) return vec4(0.0);
  return texelFetch(uImage, ivec2(x, y), 0);
}

void main() {
  // Framebuffer row r holds screen row r (row 0 at the top), so gl_FragCoord.xy is the
  // screen pixel centre (px + 0.5, py + 0.5) itself.
  vec3 offset = vec3(gl_FragCoord.xy - uPixelReference, 1.0);
  if (uSelect) {
    vec3 ray = uRayFromOffset * offset;
    float w = dot(uRayWFromOffset, offset);
    vec3 physical = abs(ray * uSpacing);
    int axis = 0;
    float largest = physical.x;
    if (physical.y > largest) {
      axis = 1;
      largest = physical.y;
    }
    if (physical.z > largest) axis = 2;
    float component = axis == 0 ? ray.x : (axis == 1 ? ray.y : ray.z);
    // The direction is ray / w: negative where the signs differ.
    bool negative = component != 0.0 && ((component < 0.0) != (w < 0.0));
    int pyramid = axis * 2 + (negative ? 1 : 0);
    if (((uPyramidMask >> pyramid) & 1) == 0) discard;
  }
  vec4 empty = vec4(uBackground, 0.0);
  vec3 h = uIntermediateFromOffset * offset;
  if (!(h.z > 0.0)) {
    fragColor = empty;
    return;
  }
  float inverseW = 1.0 / h.z;
  float gx = h.x * inverseW - 0.5;
  float gy = h.y * inverseW - 0.5;
  if (!(gx > -1.0 && gy > -1.0 && gx < uImageSize.x && gy < uImageSize.y)) {
    fragColor = empty;
    return;
  }
  float fx = floor(gx);
  float fy = floor(gy);
  int x0 = int(fx);
  int y0 = int(fy);
  float tx = gx - fx;
  float ty = gy - fy;
  vec4 c00 = texel(x0, y0);
  vec4 c10 = texel(x0 + 1, y0);
  vec4 c01 = texel(x0, y0 + 1);
  vec4 c11 = texel(x0 + 1, y0 + 1);
  vec4 top = c00 + tx * (c10 - c00);
  vec4 bottom = c01 + tx * (c11 - c01);
  vec4 s = top + ty * (bottom - top);
  if (uLuminance) s = vec4(uTint * s.r, s.g);
  fragColor = s.a > 0.0 ? vec4(s.rgb + (1.0 - s.a) * uBackground, s.a) : empty;
}
)";

// Textures grow in steps of this many texels, so that an intermediate image whose size
// changes a little from frame to frame keeps its texture.
constexpr int kTextureStep = 128;

compositor::PixelWindow intersect(const compositor::PixelWindow& a,
                                  const compositor::PixelWindow& b) {
  compositor::PixelWindow r{std::max(a.x0, b.x0), std::max(a.y0, b.y0), std::min(a.x1, b.x1),
                            std::min(a.y1, b.y1)};
  if (r.empty()) return {};
  return r;
}

int roundUp(int value, int step) { return (value + step - 1) / step * step; }

double maxAbs(const glm::dmat3& m) {
  double largest = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) largest = std::max(largest, std::abs(m[c][r]));
  return largest;
}

// The translation (dx, dy, 1) -> (dx + x, dy + y, 1).
glm::dmat3 translation(const glm::dvec2& p) {
  glm::dmat3 t(1.0);
  t[2][0] = p.x;
  t[2][1] = p.y;
  return t;
}

// Scaled by a positive factor so that its largest entry is about 1: the homogeneous
// results keep their signs and ratios, and no float overflows or underflows.
glm::mat3 normalised(const glm::dmat3& m, double scale) {
  return glm::mat3(std::isfinite(scale) && scale > 0.0 ? m * (1.0 / scale) : m);
}

void setMatrix(int location, const glm::mat3& m) {
  glUniformMatrix3fv(location, 1, GL_FALSE, &m[0][0]);
}

GLuint compileShader(GLenum type, const char* source, std::string* error) {
  const GLuint shader = glCreateShader(type);
  if (shader == 0) {
    *error = "glCreateShader: " + glErrorName(glGetError());
    return 0;
  }
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint compiled = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &compiled);
  if (compiled != GL_TRUE) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    *error = std::string("glCompileShader (") + (type == GL_VERTEX_SHADER ? "vertex" : "fragment") +
             " shader): " + log.c_str();
    glDeleteShader(shader);
    return 0;
  }
  return shader;
}

}  // namespace

GlWarp::GlWarp(EglContext& context, const GlWarpOptions& options)
    : mContext(context), mOptions(options) {
  const ScopedCurrent current(context);
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
  }
  const auto setupFailed = [this](const std::string& why) {
    deleteObjects();
    fail("GL warp (" + mContext.description() + ")", why);
  };
  std::string error;
  const GLuint vertex = compileShader(GL_VERTEX_SHADER, kVertexShader, &error);
  if (vertex == 0) setupFailed(error);
  const GLuint fragment = compileShader(GL_FRAGMENT_SHADER, kFragmentShader, &error);
  if (fragment == 0) {
    glDeleteShader(vertex);
    setupFailed(error);
  }
  mProgram = glCreateProgram();
  glAttachShader(mProgram, vertex);
  glAttachShader(mProgram, fragment);
  glLinkProgram(mProgram);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint linked = GL_FALSE;
  glGetProgramiv(mProgram, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(mProgram, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<size_t>(std::max(length, 1)), '\0');
    glGetProgramInfoLog(mProgram, length, nullptr, log.data());
    setupFailed(std::string("glLinkProgram: ") + log.c_str());
  }
  const auto uniform = [this](const char* name) { return glGetUniformLocation(mProgram, name); };
  mUniforms.image = uniform("uImage");
  mUniforms.window = uniform("uWindow");
  mUniforms.imageSize = uniform("uImageSize");
  mUniforms.pixelReference = uniform("uPixelReference");
  mUniforms.intermediateFromOffset = uniform("uIntermediateFromOffset");
  mUniforms.background = uniform("uBackground");
  mUniforms.select = uniform("uSelect");
  mUniforms.pyramidMask = uniform("uPyramidMask");
  mUniforms.rayFromOffset = uniform("uRayFromOffset");
  mUniforms.rayWFromOffset = uniform("uRayWFromOffset");
  mUniforms.spacing = uniform("uSpacing");
  mUniforms.luminance = uniform("uLuminance");
  mUniforms.tint = uniform("uTint");
  glGenVertexArrays(1, &mVertexArray);
  glGenFramebuffers(1, &mFramebuffer);
  glGenRenderbuffers(1, &mColorBuffer);
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &mMaxRenderbufferSize);
  if (!check("GlWarp setup")) setupFailed(mError);
  // A small target proves the format renderable; RGBA8 is colour-renderable in every GLES 3.
  mFloatTarget = options.floatTarget && context.hasGlExtension("GL_EXT_color_buffer_float");
  if (mFloatTarget && !ensureTarget(16, 16)) {
    mFloatTarget = false;
    mTargetWidth = mTargetHeight = 0;
  }
  if (!ensureTarget(16, 16)) setupFailed(mError);
  mError.clear();
}

GlWarp::~GlWarp() {
  try {
    const ScopedCurrent current(mContext);
    deleteObjects();
  } catch (...) {
    // The context is current in another thread: its objects go when the context does.
  }
}

void GlWarp::deleteObjects() noexcept {
  for (Texture& t : mTextures)
    if (t.name != 0) glDeleteTextures(1, &t.name);
  mTextures.clear();
  if (mColorBuffer != 0) glDeleteRenderbuffers(1, &mColorBuffer);
  if (mFramebuffer != 0) glDeleteFramebuffers(1, &mFramebuffer);
  if (mVertexArray != 0) glDeleteVertexArrays(1, &mVertexArray);
  if (mProgram != 0) glDeleteProgram(mProgram);
  mColorBuffer = mFramebuffer = mVertexArray = mProgram = 0;
}

std::string GlWarp::description() const {
  return std::string("RGBA32F / RG32F textures (texelFetch bilinear), ") +
         (mFloatTarget ? "RGBA32F colour buffer"
                       : "RGBA8 colour buffer (8-bit output: " +
                             std::string(mOptions.floatTarget ? "no GL_EXT_color_buffer_float"
                                                              : "float target switched off") +
                             ")");
}

bool GlWarp::check(const char* call) {
  const GLenum code = glGetError();
  if (code == GL_NO_ERROR) return true;
  mError = std::string(call) + ": " + glErrorName(code);
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
  }
  return false;
}

bool GlWarp::ensureTarget(int width, int height) {
  if (width == mTargetWidth && height == mTargetHeight) return true;
  glBindRenderbuffer(GL_RENDERBUFFER, mColorBuffer);
  glRenderbufferStorage(GL_RENDERBUFFER, mFloatTarget ? GL_RGBA32F : GL_RGBA8, width, height);
  if (!check("glRenderbufferStorage")) return false;
  glBindFramebuffer(GL_FRAMEBUFFER, mFramebuffer);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, mColorBuffer);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    mError = "glCheckFramebufferStatus: " + glErrorName(status) + " (" +
             (mFloatTarget ? "RGBA32F " : "RGBA8 ") + std::to_string(width) + "x" +
             std::to_string(height) + ")";
    return false;
  }
  if (!check("glFramebufferRenderbuffer")) return false;
  mTargetWidth = width;
  mTargetHeight = height;
  return true;
}

bool GlWarp::upload(size_t part, const compositor::IntermediateImage& image,
                    const compositor::PixelWindow& window) {
  if (mTextures.size() <= part) mTextures.resize(part + 1);
  Texture& t = mTextures[part];
  // A luminance-alpha image uploads its two floats per pixel as they are (RG32F): half the
  // bytes of RGBA32F; the shader expands them.
  const bool luminance = image.layout() == compositor::PixelLayout::kLuminanceAlpha;
  const unsigned internalFormat = luminance ? GL_RG32F : GL_RGBA32F;
  if (image.width() > t.width || image.height() > t.height || internalFormat != t.format) {
    const int limit = mContext.maxTextureSize();
    if (image.width() > limit || image.height() > limit) {
      mError = "glTexStorage2D: the intermediate image " + std::to_string(image.width()) + "x" +
               std::to_string(image.height()) + " exceeds GL_MAX_TEXTURE_SIZE " +
               std::to_string(limit) + " (lower --quality)";
      return false;
    }
    const bool sameFormat = internalFormat == t.format;
    const int width =
        std::min(limit, std::max(sameFormat ? t.width : 0, roundUp(image.width(), kTextureStep)));
    const int height =
        std::min(limit, std::max(sameFormat ? t.height : 0, roundUp(image.height(), kTextureStep)));
    if (t.name != 0) glDeleteTextures(1, &t.name);
    glGenTextures(1, &t.name);
    glBindTexture(GL_TEXTURE_2D, t.name);
    glTexStorage2D(GL_TEXTURE_2D, 1, internalFormat, width, height);
    // NEAREST, one level: a float texture with a LINEAR filter is incomplete in GLES 3
    // (texelFetch would then read (0, 0, 0, 1)); the shader filters by itself.
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    if (!check("glTexStorage2D")) {
      t = {};
      return false;
    }
    t.width = width;
    t.height = height;
    t.format = internalFormat;
    ++mTimings.texturesAllocated;
  } else {
    glBindTexture(GL_TEXTURE_2D, t.name);
  }
  if (window.empty()) return true;
  glPixelStorei(GL_UNPACK_ROW_LENGTH, image.width());
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  const int width = window.x1 - window.x0, height = window.y1 - window.y0;
  glTexSubImage2D(GL_TEXTURE_2D, 0, window.x0, window.y0, width, height,
                  luminance ? GL_RG : GL_RGBA, GL_FLOAT,
                  image.rowData(window.y0) + static_cast<size_t>(window.x0) * image.channels());
  mTimings.uploadedBytes +=
      static_cast<int64_t>(width) * height * image.channels() * static_cast<int64_t>(sizeof(float));
  return check("glTexSubImage2D");
}

bool GlWarp::warp(const compositor::ViewPlan& plan,
                  const std::vector<compositor::IntermediateImage>& images,
                  const glm::dvec3& background, Image& out,
                  std::span<const compositor::PixelWindow> valid) {
  SW_CHECK_EQ(images.size(), plan.parts.size());
  SW_CHECK(valid.empty() || valid.size() == plan.parts.size());
  SW_CHECK(!out.empty());
  mError.clear();
  mTimings = {};
  const glm::vec4 empty(glm::vec3(background), 0.0f);
  const auto failed = [&] {
    std::fill(out.pixels().begin(), out.pixels().end(), empty);
    return false;
  };
  if (!mContext.tryMakeCurrent(&mError)) return failed();
  for (int i = 0; i < 16 && glGetError() != GL_NO_ERROR; ++i) {
  }
  const int width = out.width(), height = out.height();
  if (width > mMaxRenderbufferSize || height > mMaxRenderbufferSize) {
    mError = "glRenderbufferStorage: the output " + std::to_string(width) + "x" +
             std::to_string(height) + " exceeds GL_MAX_RENDERBUFFER_SIZE " +
             std::to_string(mMaxRenderbufferSize);
    return failed();
  }

  Stopwatch clock;
  std::vector<compositor::PixelWindow> windows;
  if (!uploadParts(plan, images, valid, width, height, windows)) return failed();
  if (mOptions.finishEachStage) glFinish();
  mTimings.uploadMs = clock.elapsedMs();

  clock.restart();
  if (!ensureTarget(width, height)) return failed();
  const glm::dvec2 reference = beginDraw(width, height, glm::vec3(empty));
  const bool select = !(plan.single || plan.parts.size() == 1);
  glUniform1i(mUniforms.select, select ? 1 : 0);
  if (select) setSelection(plan, width, height, reference);
  drawParts(plan, images, windows, translation(reference));
  if (!check("glDrawArrays")) return failed();
  if (mOptions.finishEachStage) glFinish();
  mTimings.drawMs = clock.elapsedMs();

  clock.restart();
  if (!readBack(out)) return failed();
  mTimings.readbackMs = clock.elapsedMs();
  return true;
}

bool GlWarp::uploadParts(const compositor::ViewPlan& plan,
                         const std::vector<compositor::IntermediateImage>& images,
                         std::span<const compositor::PixelWindow> valid, int width, int height,
                         std::vector<compositor::PixelWindow>& windows) {
  const size_t parts = plan.parts.size();
  const compositor::PixelWindow screen{0, 0, width, height};
  windows.assign(parts, compositor::PixelWindow{});
  for (size_t p = 0; p < parts; ++p) {
    const compositor::IntermediateImage& image = images[p];
    SW_CHECK_EQ(image.width(), plan.parts[p].imageWidth);
    SW_CHECK_EQ(image.height(), plan.parts[p].imageHeight);
    if (image.width() <= 0 || image.height() <= 0) continue;
    const compositor::PixelWindow whole{0, 0, image.width(), image.height()};
    compositor::PixelWindow window = valid.empty() ? whole : intersect(valid[p], whole);
    window = intersect(window, compositor::intermediateRegionFor(plan.parts[p], screen));
    windows[p] = window;
    if (window.empty()) continue;
    if (!upload(p, image, window)) return false;
  }
  return true;
}

glm::dvec2 GlWarp::beginDraw(int width, int height, const glm::vec3& background) {
  glBindFramebuffer(GL_FRAMEBUFFER, mFramebuffer);
  glViewport(0, 0, width, height);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glClearColor(background.r, background.g, background.b, 0.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glUseProgram(mProgram);
  glBindVertexArray(mVertexArray);
  glActiveTexture(GL_TEXTURE0);
  glUniform1i(mUniforms.image, 0);
  glUniform3f(mUniforms.background, background.r, background.g, background.b);
  const glm::dvec2 reference(width / 2.0, height / 2.0);
  glUniform2f(mUniforms.pixelReference, static_cast<float>(reference.x),
              static_cast<float>(reference.y));
  return reference;
}

void GlWarp::setSelection(const compositor::ViewPlan& plan, int width, int height,
                          const glm::dvec2& reference) {
  // Screen point -> the clip point partForScreen unprojects (NDC depth 0.5) -> index space,
  // homogeneous X; the ray direction is X.xyz / X.w - eye = (X.xyz - eye X.w) / X.w.
  glm::dmat4 clipFromScreen(0.0);
  clipFromScreen[0][0] = 2.0 / width;
  clipFromScreen[1][1] = -2.0 / height;
  clipFromScreen[3] = glm::dvec4(-1.0, 1.0, 0.5, 1.0);
  glm::dmat4 offsetToScreen(1.0);
  offsetToScreen[3] = glm::dvec4(reference, 0.0, 1.0);
  const glm::dmat4 x = plan.indexFromClip * clipFromScreen * offsetToScreen;
  const glm::dvec3 eye(plan.eyeIndex);
  glm::dmat3 ray;
  glm::dvec3 rayW;
  const int columns[3] = {0, 1, 3};  // (dx, dy, 1)
  for (int c = 0; c < 3; ++c) {
    const glm::dvec4& column = x[columns[c]];
    ray[c] = glm::dvec3(column) - eye * column.w;
    rayW[c] = column.w;
  }
  const double rayWScale = std::max({std::abs(rayW.x), std::abs(rayW.y), std::abs(rayW.z)});
  setMatrix(mUniforms.rayFromOffset, normalised(ray, maxAbs(ray)));
  const glm::vec3 w(rayWScale > 0.0 ? rayW / rayWScale : rayW);
  glUniform3f(mUniforms.rayWFromOffset, w.x, w.y, w.z);
  const glm::vec3 spacing(plan.spacing);
  glUniform3f(mUniforms.spacing, spacing.x, spacing.y, spacing.z);
}

void GlWarp::drawParts(const compositor::ViewPlan& plan,
                       const std::vector<compositor::IntermediateImage>& images,
                       const std::vector<compositor::PixelWindow>& windows,
                       const glm::dmat3& fromOffset) {
  for (size_t p = 0; p < plan.parts.size(); ++p) {
    const compositor::PixelWindow& window = windows[p];
    if (window.empty()) continue;  // all zero: its pixels stay background
    const compositor::Factorization& f = plan.parts[p];
    int mask = 0;
    for (size_t pyramid = 0; pyramid < plan.partOfPyramid.size(); ++pyramid)
      if (plan.partOfPyramid[pyramid] == static_cast<int>(p)) mask |= 1 << pyramid;
    glUniform1i(mUniforms.pyramidMask, mask);
    glUniform4i(mUniforms.window, window.x0, window.y0, window.x1, window.y1);
    glUniform2f(mUniforms.imageSize, static_cast<float>(f.imageWidth),
                static_cast<float>(f.imageHeight));
    const glm::dmat3 m = glm::inverse(f.screenFromIntermediate) * fromOffset;
    // h.z = 1 at the reference pixel where it is in front of the eye.
    setMatrix(mUniforms.intermediateFromOffset, normalised(m, m[2].z > 0.0 ? m[2].z : maxAbs(m)));
    const bool luminance = images[p].layout() == compositor::PixelLayout::kLuminanceAlpha;
    glUniform1i(mUniforms.luminance, luminance ? 1 : 0);
    const glm::vec3 tint = luminance ? images[p].tint() : glm::vec3(1.0f);
    glUniform3f(mUniforms.tint, tint.r, tint.g, tint.b);
    glBindTexture(GL_TEXTURE_2D, mTextures[p].name);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }
}

bool GlWarp::readBack(Image& out) {
  const int width = out.width(), height = out.height();
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  if (mFloatTarget) {
    glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, out.pixels().data());
    return check("glReadPixels");
  }
  mReadback8.resize(static_cast<size_t>(width) * static_cast<size_t>(height) * 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, mReadback8.data());
  if (!check("glReadPixels")) return false;
  std::vector<glm::vec4>& pixels = out.pixels();
  for (size_t i = 0; i < pixels.size(); ++i) {
    const uint8_t* q = mReadback8.data() + 4 * i;
    pixels[i] = glm::vec4(q[0], q[1], q[2], q[3]) / 255.0f;
  }
  return true;
}

}  // namespace sw::pipes
