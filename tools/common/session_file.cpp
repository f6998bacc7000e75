#include "common/session_file.h"

#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>

#include "core/atomic_file.h"
#include "core/check.h"
#include "core/error.h"
#include "core/text_file.h"

namespace sw::tools {

namespace {

using Json = nlohmann::json;

constexpr uint64_t kMaxSessionBytes = uint64_t{1} << 20;
constexpr int64_t kMaxImageEdge = 16384;  // as sw-render's --size
constexpr Interval kFovyRange{0.0, 180.0, true, true};
constexpr Interval kPositive{0.0, 1e300, true, false};
constexpr Interval kUnit{0.0, 1.0, false, false};

// One JSON object of a session file with the keys it may hold; every error names the file and
// the field ("s.json: camera.eye: expected ..., got ...").
class Section {
 public:
  Section(const Json& json, std::string path, std::string prefix,
          std::initializer_list<const char*> keys)
      : mJson(json), mPath(std::move(path)), mPrefix(std::move(prefix)) {
    if (!mJson.is_object())
      fail(mPath, (mPrefix.empty() ? "the file" : mPrefix) + ": expected a JSON object");
    const std::set<std::string> known(keys.begin(), keys.end());
    for (const auto& item : mJson.items())
      if (!known.count(item.key()))
        fail(mPath, field(item.key().c_str()) + ": unknown key (a typo?)");
  }

  std::string field(const char* key) const { return mPrefix.empty() ? key : mPrefix + "." + key; }
  const Json* find(const char* key) const {
    const auto it = mJson.find(key);
    return it == mJson.end() ? nullptr : &*it;
  }
  [[noreturn]] void bad(const char* key, const std::string& expected) const {
    fail(mPath, field(key) + ": expected " + expected + ", got " +
                    printableExcerpt(find(key)->dump(), 40));
  }

  double number(const char* key, double fallback, const Interval& range,
                const std::string& what) const {
    const Json* value = find(key);
    if (!value) return fallback;
    if (!value->is_number() || !range.contains(value->get<double>()))
      bad(key, what + " in " + range.text());
    return value->get<double>();
  }
  int64_t integer(const char* key, int64_t fallback, int64_t low, int64_t high) const {
    const Json* value = find(key);
    if (!value) return fallback;
    if (!value->is_number_integer() || value->get<int64_t>() < low || value->get<int64_t>() > high)
      bad(key, "a whole number in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
    return value->get<int64_t>();
  }
  std::string text(const char* key, const std::string& fallback) const {
    const Json* value = find(key);
    if (!value) return fallback;
    if (!value->is_string()) bad(key, "a string");
    return value->get<std::string>();
  }
  bool boolean(const char* key, bool fallback) const {
    const Json* value = find(key);
    if (!value) return fallback;
    if (!value->is_boolean()) bad(key, "true or false");
    return value->get<bool>();
  }
  glm::dvec3 vec3(const char* key, const glm::dvec3& fallback, const Interval& range) const {
    const Json* value = find(key);
    if (!value) return fallback;
    const std::string expected = "three numbers [x, y, z], each in " + range.text();
    if (!value->is_array() || value->size() != 3) bad(key, expected);
    glm::dvec3 out;
    for (int i = 0; i < 3; ++i) {
      const Json& c = (*value)[static_cast<size_t>(i)];
      if (!c.is_number() || !range.contains(c.get<double>())) bad(key, expected);
      out[i] = c.get<double>();
    }
    return out;
  }
  // The nested object `key`, or an empty one when absent.
  Section child(const char* key, std::initializer_list<const char*> keys) const {
    static const Json kEmpty = Json::object();
    const Json* value = find(key);
    return Section(value ? *value : kEmpty, mPath, field(key), keys);
  }
  const std::string& path() const { return mPath; }

 private:
  const Json& mJson;
  std::string mPath, mPrefix;
};

constexpr Interval kAnyFinite{-1e300, 1e300, false, false};

CameraSpec readCamera(const Section& s) {
  CameraSpec camera;
  const std::string projection = s.text("projection", "perspective");
  if (projection != "perspective" && projection != "parallel")
    s.bad("projection", "\"perspective\" or \"parallel\"");
  camera.projection = projection == "parallel" ? Projection::kParallel : Projection::kPerspective;
  camera.eye = s.vec3("eye", camera.eye, kAnyFinite);
  camera.center = s.vec3("center", camera.center, kAnyFinite);
  camera.up = s.vec3("up", camera.up, kAnyFinite);
  camera.fovyDeg = s.number("fovy_deg", camera.fovyDeg, kFovyRange, "degrees");
  camera.orthoHeight = s.number("ortho_height", camera.orthoHeight, kPositive, "world units");
  try {
    validateCamera(camera);
  } catch (const Error& e) {
    fail(s.path(), std::string("camera: ") + e.what());
  }
  return camera;
}

void readRender(const Section& s, RenderChoices& render) {
  render.quality =
      s.number("quality", render.quality, kQualityRange, "intermediate pixels per voxel");
  const std::string interp = s.text("interpolation", "bilinear");
  if (interp != "nearest" && interp != "bilinear")
    s.bad("interpolation", "\"nearest\" or \"bilinear\"");
  render.interpolation = interp == "nearest" ? compositor::Interpolation::kNearest
                                             : compositor::Interpolation::kBilinear;
  render.earlyTermination =
      s.number("early_termination", render.earlyTermination, kOpacityRange, "an opacity");
  const std::string correction =
      s.text("opacity_correction", opacityCorrectionName(render.opacityCorrection));
  if (correction != "off" && correction != "frame" && correction != "ray")
    s.bad("opacity_correction", "\"off\", \"frame\" or \"ray\"");
  render.opacityCorrection = parseOpacityCorrection(correction, "opacity_correction");
  const std::string classification = s.text("classification", "post");
  if (classification != "post" && classification != "preintegrated")
    s.bad("classification", "\"post\" or \"preintegrated\"");
  render.classification = classification == "post" ? compositor::Classification::kPost
                                                   : compositor::Classification::kPreIntegrated;
  render.sliceSamples = static_cast<int>(
      s.integer("slice_samples", render.sliceSamples, 0, compositor::kMaxSliceSamples));
  render.background = s.vec3("background", render.background, kUnit);
}

// A relative file path is relative to the session file's folder; synthetic volumes are names.
std::string volumeRelativeTo(const std::string& spec, const std::string& sessionPath) {
  if (spec.empty() || spec.rfind("synthetic:", 0) == 0 || std::filesystem::path(spec).is_absolute())
    return spec;
  return (std::filesystem::path(sessionPath).parent_path() / spec).lexically_normal().string();
}

Json vec3Json(const glm::dvec3& v) { return Json::array({v.x, v.y, v.z}); }

}  // namespace

Session parseSession(const std::string& text, const std::string& path) {
  Json json;
  try {
    json = Json::parse(text);
  } catch (const Json::parse_error& e) {
    fail(path, std::string("not a JSON session file: ") + e.what());
  }
  const Section top(
      json, path, "",
      {"shearwall_session", "volume", "image", "camera", "transfer_function", "render", "stereo"});
  if (!top.find("shearwall_session"))
    fail(path, "shearwall_session: missing (the format version; a session file starts with it)");
  top.integer("shearwall_session", kSessionVersion, kSessionVersion, kSessionVersion);
  Session session;
  session.volume = volumeRelativeTo(top.text("volume", ""), path);
  const Section image = top.child("image", {"width", "height"});
  session.width = static_cast<int>(image.integer("width", session.width, 1, kMaxImageEdge));
  session.height = static_cast<int>(image.integer("height", session.height, 1, kMaxImageEdge));
  session.camera = readCamera(
      top.child("camera", {"projection", "eye", "center", "up", "fovy_deg", "ortho_height"}));
  session.render.transferFunction = volume::TransferFunction::parse(
      top.text("transfer_function", "ramp"), path + ": transfer_function");
  readRender(
      top.child("render", {"quality", "interpolation", "early_termination", "opacity_correction",
                           "classification", "slice_samples", "background"}),
      session.render);
  const Section stereo = top.child("stereo", {"mode", "eye_separation"});
  session.stereo = stereo.text("mode", session.stereo);
  session.eyeSeparation = stereo.number("eye_separation", session.eyeSeparation,
                                        {0.0, 1.0, false, false}, "world units");
  return session;
}

Session readSession(const std::string& path) {
  return parseSession(readTextFile(path, kMaxSessionBytes, "the session file"), path);
}

std::string sessionText(const Session& session) {
  const CameraSpec& c = session.camera;
  const RenderChoices& r = session.render;
  Json json = {{"shearwall_session", kSessionVersion},
               {"volume", session.volume},
               {"image", {{"width", session.width}, {"height", session.height}}},
               {"camera",
                {{"projection", c.projection == Projection::kParallel ? "parallel" : "perspective"},
                 {"eye", vec3Json(c.eye)},
                 {"center", vec3Json(c.center)},
                 {"up", vec3Json(c.up)},
                 {"fovy_deg", c.fovyDeg},
                 {"ortho_height", c.orthoHeight}}},
               {"transfer_function", r.transferFunction.text()},
               {"render",
                {{"quality", r.quality},
                 {"interpolation", interpolationName(r.interpolation)},
                 {"early_termination", r.earlyTermination},
                 {"opacity_correction", opacityCorrectionName(r.opacityCorrection)},
                 {"classification",
                  r.classification == compositor::Classification::kPost ? "post" : "preintegrated"},
                 {"slice_samples", r.sliceSamples},
                 {"background", vec3Json(r.background)}}},
               {"stereo", {{"mode", session.stereo}, {"eye_separation", session.eyeSeparation}}}};
  return json.dump(2) + "\n";
}

void writeSession(const Session& session, const std::string& path) {
  SW_CHECK(session.camera.projection != Projection::kOffAxis);
  const std::string text = sessionText(session);
  writeFileAtomically(path,
                      [&](std::FILE* file) { std::fwrite(text.data(), 1, text.size(), file); });
}

}  // namespace sw::tools
