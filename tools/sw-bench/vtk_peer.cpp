// VtkPeer: see vtk_peer.h; the protocol is written at the top of vtk_peer.py.

#include "sw-bench/vtk_peer.h"

#include <unistd.h>

#include <bit>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/error.h"
#include "core/image_io.h"

#ifndef SW_BENCH_VTK_SCRIPT_SOURCE
#define SW_BENCH_VTK_SCRIPT_SOURCE ""
#endif

namespace sw::bench {
namespace {

// The build copies vtk_peer.py beside the sw-bench executable; a binary moved elsewhere
// still finds the source tree's copy.
std::string findScript(const std::string& given) {
  if (!given.empty()) return given;
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path beside = self.parent_path() / "vtk_peer.py";
    if (std::filesystem::exists(beside, error)) return beside.string();
  }
  return SW_BENCH_VTK_SCRIPT_SOURCE;
}

std::optional<std::string> findPython(const std::string& given) {
  if (!given.empty()) return process::findExecutable(given);
  if (auto debian = process::findExecutable("/usr/bin/python3")) return debian;
  return process::findExecutable("python3");
}

std::string triple(double x, double y, double z) {
  std::ostringstream s;
  s.precision(17);
  s << x << "," << y << "," << z;
  return s.str();
}

// The stored values that normalise to 0 and 1 (docs/rendering-contract.md, "Scalars").
std::string scalarRange(const volume::Volume& volume) {
  std::ostringstream s;
  s.precision(9);
  switch (volume.type()) {
    case volume::SampleType::kUint8:
      return "0,255";
    case volume::SampleType::kUint16:
      return "0,65535";
    case volume::SampleType::kFloat32:
      s << volume.rangeMin() << "," << volume.rangeMax();
      return s.str();
  }
  return "0,1";
}

void writeRaw(const volume::Volume& volume, const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) fail(path, "cannot write the volume for the VTK peer");
  const size_t written = std::fwrite(volume.data(), 1, volume.byteSize(), f);
  const bool closed = std::fclose(f) == 0;
  if (written != volume.byteSize() || !closed)
    fail(path, "could not write the whole volume (disk full?)");
}

// The script's command line: the volume file written for it, its geometry, the TF and the
// benchmark path.
std::vector<std::string> scriptArguments(const std::string& python, const std::string& script,
                                         const std::string& raw, const volume::Volume& volume,
                                         const volume::TransferFunction& tf,
                                         const VtkPeerOptions& options) {
  const glm::dvec3 s = volume.spacing();
  const volume::Dims& d = volume.dims();
  return {python,
          script,
          "--serve",
          "--volume",
          raw,
          "--dims",
          std::to_string(d.x) + "," + std::to_string(d.y) + "," + std::to_string(d.z),
          "--spacing",
          triple(s.x, s.y, s.z),
          "--type",
          volume::sampleTypeName(volume.type()),
          "--scalar-range",
          scalarRange(volume),
          "--tf",
          tf.text(),
          "--size",
          std::to_string(options.width) + "x" + std::to_string(options.height),
          "--fovy",
          std::to_string(options.fovyDeg),
          "--distance",
          std::to_string(options.distance),
          "--step-deg",
          std::to_string(options.stepDeg),
          "--threads",
          std::to_string(options.threads),
          "--sample-distance-voxels",
          std::to_string(options.sampleDistanceVoxels)};
}

}  // namespace

std::unique_ptr<VtkPeer> VtkPeer::start(const volume::Volume& volume,
                                        const volume::TransferFunction& tf,
                                        const VtkPeerOptions& options, std::string& whyNot) {
  const std::optional<std::string> python = findPython(options.python);
  if (!python) {
    whyNot = options.python.empty() ? "python3 not found (Debian: apt-get install python3)"
                                    : options.python + " not found or not executable";
    return nullptr;
  }
  const std::string script = findScript(options.script);
  if (script.empty() || !std::filesystem::exists(script)) {
    whyNot = "vtk_peer.py not found (looked beside the executable and in the source tree)";
    return nullptr;
  }
  // The script reads little-endian samples (VTK's reader is told so).
  if constexpr (std::endian::native != std::endian::little) {
    whyNot = "the VTK peer expects a little-endian host";
    return nullptr;
  }
  if (!process::findExecutable("Xvfb")) {
    whyNot = "Xvfb not found (Debian: apt-get install xvfb)";
    return nullptr;
  }

  std::unique_ptr<VtkPeer> peer(new VtkPeer());
  peer->mOptions = options;
  peer->mInfo.python = *python;
  try {
    peer->mFolder = std::make_unique<TempDirectory>("sw-bench-vtk");
    const std::string raw = peer->mFolder->file("volume.raw");
    writeRaw(volume, raw);
    peer->mX = std::make_unique<process::XvfbServer>(options.width, options.height,
                                                     peer->mFolder->file("xvfb.log"), 15.0);
    process::ChildOptions child;
    child.argv = scriptArguments(*python, script, raw, volume, tf, options);
    child.env = {"DISPLAY=" + peer->mX->display()};
    child.pipeStdin = true;
    child.pipeStdout = true;
    child.stderrPath = peer->mFolder->file("python.log");
    peer->mScript = std::make_unique<process::ChildProcess>(child);
  } catch (const Error& e) {
    whyNot = e.what();
    return nullptr;
  }

  const std::optional<std::string> ready = peer->reply(options.startTimeoutS, "start-up");
  if (!ready) {
    whyNot = peer->mFailure;
    return nullptr;
  }
  const nlohmann::json j = nlohmann::json::parse(*ready, nullptr, false);
  if (!j.is_object() || !j.contains("ready")) {
    whyNot = "the script's first reply is not its ready line: " + ready->substr(0, 200);
    return nullptr;
  }
  peer->mInfo.vtkVersion = j.value("vtk_version", "");
  peer->mInfo.threads = j.value("threads", 0);
  peer->mInfo.warmupMs = j.value("warmup_ms", 0.0);
  peer->mInfo.sampleDistanceWorld = j.value("sample_distance_world", 0.0);
  peer->mInfo.opacityUnitDistanceWorld = j.value("opacity_unit_distance_world", 0.0);
  return peer;
}

VtkPeer::~VtkPeer() {
  if (mScript && mFailure.empty()) mScript->write("quit\n", 1.0);
  if (mScript) mScript->stop(5.0);
}

void VtkPeer::markFailed(const std::string& why) {
  if (!mFailure.empty()) return;
  mFailure = why;
  if (mScript) mScript->stop(0.5);
  if (!mFolder) return;
  const std::string log = process::lastLogLine(mFolder->file("python.log"));
  if (!log.empty()) mFailure += " (python: " + log + ")";
}

std::optional<std::string> VtkPeer::reply(double timeoutS, const char* waitingFor) {
  if (!mFailure.empty()) return std::nullopt;
  // Lines that are not JSON objects are VTK's own prints, not replies.
  for (;;) {
    bool closed = false;
    std::optional<std::string> line = mScript->readLine(timeoutS, &closed);
    if (!line) {
      markFailed(closed
                     ? std::string("the script exited during ") + waitingFor
                     : std::string("no reply within ") +
                           std::to_string(static_cast<int>(timeoutS)) + " s during " + waitingFor);
      return std::nullopt;
    }
    if (line->empty() || (*line)[0] != '{') continue;
    const nlohmann::json j = nlohmann::json::parse(*line, nullptr, false);
    if (j.is_object() && j.contains("error")) {
      // The script's own one-line reason (python3-vtk9 missing, a bad argument); the log
      // has nothing more useful.
      const std::string error =
          j["error"].is_string() ? j["error"].get<std::string>() : j["error"].dump();
      mFailure = error;
      mScript->stop(0.5);
      return std::nullopt;
    }
    return line;
  }
}

std::optional<double> VtkPeer::renderFrame(int frame) {
  if (!mFailure.empty()) return std::nullopt;
  if (!mScript->write("frame " + std::to_string(frame) + "\n", mOptions.frameTimeoutS)) {
    markFailed("the script stopped reading commands at frame " + std::to_string(frame));
    return std::nullopt;
  }
  const std::optional<std::string> line = reply(mOptions.frameTimeoutS, "a frame");
  if (!line) return std::nullopt;
  const nlohmann::json j = nlohmann::json::parse(*line, nullptr, false);
  if (!j.is_object() || j.value("frame", -1) != frame || !j.contains("ms") ||
      !j["ms"].is_number()) {
    markFailed("unexpected reply to frame " + std::to_string(frame) + ": " + line->substr(0, 200));
    return std::nullopt;
  }
  return j["ms"].get<double>();
}

std::optional<Image> VtkPeer::capture(int frame) {
  if (!mFailure.empty()) return std::nullopt;
  const std::string path = mFolder->file("frame" + std::to_string(frame) + ".png");
  if (!mScript->write("capture " + std::to_string(frame) + " " + path + "\n",
                      mOptions.frameTimeoutS)) {
    markFailed("the script stopped reading commands at the capture");
    return std::nullopt;
  }
  if (!reply(mOptions.frameTimeoutS, "the capture")) return std::nullopt;
  try {
    return readPng(path);
  } catch (const Error& e) {
    markFailed(std::string("cannot read the captured frame: ") + e.what());
    return std::nullopt;
  }
}

}  // namespace sw::bench
