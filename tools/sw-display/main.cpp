// sw-display: a whole installation (desktop, stereo desktop, powerwall, CAVE) from its
// configuration file. Each pipe (one screen seen by one eye) holds a socket to its own
// compositor group; per frame one head sample is latched, every pipe requests its
// off-axis view, warps the reply into its own offscreen EGL surface, and the frame-sync
// layer waits for all of them (a software swap barrier). Pipes whose screen does not see
// the volume are culled; each pipe's compositors composite only the rows its screen shows.
//
//   sw-display --config F --check [--json]           validate and print the expanded pipes
//   sw-display --config F --volume V --launch local  start the compositors here (mpirun)
//   sw-display --config F --volume V                 wait for `mpirun ... sw-compositor`
//
// Compositor groups: every config `group` is one MPI job with one communicator per pipe of
// that group, so a failure (Open MPI ends a whole job when one process dies) is contained to
// the pipes of one group; the shipped configs give every pipe its own group.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "bench_support.h"
#include "cli_support.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/parse.h"
#include "core/stopwatch.h"
#include "net/compositor_client.h"
#include "net/local_launch.h"
#include "net/session_token.h"
#include "pipes/display_pipe.h"
#include "pipes/frame_sync.h"
#include "pipes/montage.h"
#include "stereo/check_report.h"
#include "stereo/display_config.h"
#include "stereo/head_path.h"
#include "stereo/off_axis_camera.h"
#include "stereo/tracker_recording.h"
#include "stereo/volume_visibility.h"
#include "volume/transfer_function.h"
#include "volume/volume_description.h"

namespace {

namespace fs = std::filesystem;
namespace swn = sw::net;
namespace swp = sw::pipes;
namespace sws = sw::stereo;

constexpr const char* kProgram = "sw-display";

struct Options {
  std::string config;
  bool check = false;
  bool json = false;
  std::string volume;
  int frames = 0;  // 0: the path's own length
  std::string path;
  int ranksPerPipe = 1;
  std::string pipeSize;
  std::string out;
  std::string launch;
  std::string tf = "ramp";
  std::string tfFile;
  double quality = 1.0;
  std::string interp = "bilinear";
  double earlyTermination = 0.99;
  bool opacityCorrection = true;
  std::string background = "0,0,0";
  std::string codec = "rle-window";
  std::string format = "float32";
  std::string partition = "cost";
  std::string warp = "auto";
  std::string listenAddress = "127.0.0.1";
  int port = 0;
  int syncTimeoutMs = 2000;
  int connectTimeoutMs = 60000;
  std::string stats;
};

std::string frameFolder(int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "f%04d", frame);
  return name;
}

// The box of voxel centres in the world frame of docs/rendering-contract.md (half extents): what
// culling tests against. Without a volume, the unit cube (the largest any volume can be).
glm::dvec3 halfDomainOf(const std::string& spec) {
  if (spec.empty()) return glm::dvec3(0.5);
  const sw::volume::VolumeDescription volume = sw::volume::describeVolume(spec, {});
  const glm::dvec3 extent =
      glm::dvec3(volume.dims.x, volume.dims.y, volume.dims.z) * volume.spacing;
  const double longest = std::max({extent.x, extent.y, extent.z});
  return (glm::dvec3(volume.dims.x - 1, volume.dims.y - 1, volume.dims.z - 1) * volume.spacing) /
         (2.0 * longest);
}

int runCheck(const sws::DisplayConfig& config, const Options& o) {
  std::vector<sws::PipeCheck> checks = sws::checkReport(config, 0);
  // With --volume, whether each pipe sees that volume's own box, as the display culls.
  const glm::dvec3 halfDomain = halfDomainOf(o.volume);
  const sws::FrameState state = config.path.frame(0);
  for (size_t p = 0; p < checks.size(); ++p)
    checks[p].seesVolume = sws::screenSeesVolume(config.screens[config.pipes[p].screenIndex],
                                                 checks[p].eyeRoom, state.volume, halfDomain);
  if (o.json) {
    nlohmann::json pipes = nlohmann::json::array();
    for (const sws::PipeCheck& c : checks)
      pipes.push_back(
          {{"pipe", c.pipe},
           {"screen", c.screen},
           {"eye_name", sws::eyeName(c.eye)},
           {"eye", {c.camera.eye.x, c.camera.eye.y, c.camera.eye.z}},
           {"screen_ll", {c.camera.screenLL.x, c.camera.screenLL.y, c.camera.screenLL.z}},
           {"screen_lr", {c.camera.screenLR.x, c.camera.screenLR.y, c.camera.screenLR.z}},
           {"screen_ul", {c.camera.screenUL.x, c.camera.screenUL.y, c.camera.screenUL.z}},
           {"size", {c.width, c.height}},
           {"group", c.group},
           {"sees_volume", c.seesVolume},
           {"file", frameFolder(0) + "/" + c.outputFile},
           {"sw_render_view", sws::swRenderViewArguments(c)}});
    const nlohmann::json out = {{"config", config.sourcePath},
                                {"frame", 0},
                                {"groups", config.groupCount},
                                {"pipes", pipes}};
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("%s: %zu screens, %zu pipes, %d compositor groups, path %s (%lld frames)\n",
              config.sourcePath.c_str(), config.screens.size(), config.pipes.size(),
              config.groupCount, sws::pathKindName(config.path.kind()),
              static_cast<long long>(config.path.frameCount()));
  for (const sws::PipeCheck& c : checks)
    std::printf(
        "  %-22s screen %-14s eye %-5s %5dx%-5d group %-2d eye %.3f m from screen, frustum "
        "l %.1f r %.1f b %.1f t %.1f deg%s\n",
        c.pipe.c_str(), c.screen.c_str(), sws::eyeName(c.eye), c.width, c.height, c.group,
        c.eyeDistance, c.anglesDeg.left, c.anglesDeg.right, c.anglesDeg.bottom, c.anglesDeg.top,
        c.seesVolume ? "" : ", does not see the volume");
  return 0;
}

sws::HeadPath pathFor(const sws::DisplayConfig& config, const Options& o) {
  if (o.path.empty()) return config.path;
  const sws::HeadPose head = config.observer.head;
  const int64_t frames = o.frames > 0 ? o.frames : 90;
  if (o.path == "fixed") return sws::HeadPath::fixed(head, config.volume, frames);
  if (o.path == "rotation") return sws::HeadPath::rotation(head, config.volume, frames);
  if (o.path == "orbit") return sws::HeadPath::orbit(head, config.volume, frames);
  if (o.path == "walk")
    return sws::HeadPath::walk(head, config.volume, std::max<int64_t>(2, frames));
  return sws::HeadPath::tracked(sws::loadTrackerCsv(o.path, config.metresPerUnit), config.volume,
                                60.0,
                                o.frames > 0 ? std::optional<int64_t>(o.frames) : std::nullopt);
}

using sw::tools::median;

int runDisplay(sws::DisplayConfig config, const Options& o) {
  // Everything that can be wrong with the flags is checked before any process starts.
  swn::RenderParameters parameters;
  parameters.transferFunction =
      (o.tfFile.empty() ? sw::volume::TransferFunction::parse(o.tf)
                        : sw::volume::TransferFunction::fromFile(o.tfFile))
          .text();
  if (!(o.quality > 0.0 && o.quality <= 16.0)) sw::fail("--quality", "must be in (0, 16]");
  parameters.quality = o.quality;
  if (o.interp != "bilinear" && o.interp != "nearest") sw::fail("--interp", "bilinear or nearest");
  parameters.interpolation = o.interp == "nearest" ? sw::compositor::Interpolation::kNearest
                                                   : sw::compositor::Interpolation::kBilinear;
  if (!(o.earlyTermination > 0.0 && o.earlyTermination <= 1.0))
    sw::fail("--early-termination", "must be in (0, 1]");
  parameters.earlyTermination = o.earlyTermination;
  parameters.opacityCorrection = o.opacityCorrection;
  const auto codec = swn::parseCodec(o.codec);
  if (!codec) sw::fail("--codec", "unknown codec '" + o.codec + "'");
  parameters.codec = *codec;
  const auto format = swn::parsePixelFormat(o.format);
  if (!format) sw::fail("--format", "unknown pixel format '" + o.format + "'");
  parameters.pixelFormat = *format;
  if (o.partition != "equal" && o.partition != "cost") sw::fail("--partition", "equal or cost");
  parameters.partition = o.partition == "cost" ? sw::compositor::PartitionMode::kCost
                                               : sw::compositor::PartitionMode::kEqual;
  glm::dvec3 background = sw::parseVec3(o.background, "--background");
  for (int c = 0; c < 3; ++c)
    if (!(background[c] >= 0.0 && background[c] <= 1.0))
      sw::fail("--background", "each channel in [0, 1]");
  const swp::WarpBackend backend = o.warp == "gl"    ? swp::WarpBackend::kGl
                                   : o.warp == "cpu" ? swp::WarpBackend::kCpu
                                                     : swp::WarpBackend::kAuto;
  if (o.warp != "gl" && o.warp != "cpu" && o.warp != "auto") sw::fail("--warp", "auto, gl or cpu");
  if (!o.launch.empty() && o.launch != "local") sw::fail("--launch", "only 'local' is known");
  if (o.ranksPerPipe < 1 || o.ranksPerPipe > 256) sw::fail("--ranks-per-pipe", "must be 1..256");
  if (!o.pipeSize.empty()) {
    int64_t w = 0, h = 0;
    sw::parseSize2(o.pipeSize, "--pipe-size", sws::kMaxOutputSize, w, h);
    for (sws::Pipe& p : config.pipes) {
      p.width = static_cast<int>(w);
      p.height = static_cast<int>(h);
    }
  }
  const sws::HeadPath path = pathFor(config, o);
  const int frames =
      o.frames > 0 ? o.frames : static_cast<int>(std::max<int64_t>(1, path.frameCount()));
  const sw::volume::VolumeDescription volume = sw::volume::describeVolume(o.volume, {});
  const glm::dvec3 halfDomain = halfDomainOf(o.volume);
  // Only once every input has been checked, so a bad flag or volume leaves no folder behind.
  if (!o.out.empty()) fs::create_directories(o.out);

  // One listener per pipe; one MPI job per group, with one endpoint per pipe of the group.
  const swn::SessionToken token = swn::SessionToken::generate();
  std::vector<std::unique_ptr<swn::TcpListener>> listeners;
  for (size_t p = 0; p < config.pipes.size(); ++p)
    listeners.push_back(std::make_unique<swn::TcpListener>(
        o.port > 0 ? o.port + static_cast<int>(p) : 0, o.listenAddress));
  std::vector<std::unique_ptr<swn::MpiJob>> jobs;
  std::string tokenFile;
  for (int g = 0; g < config.groupCount; ++g) {
    std::string endpoints;
    int pipes = 0;
    for (size_t p = 0; p < config.pipes.size(); ++p) {
      if (config.pipes[p].group != g) continue;
      const std::string host = o.listenAddress == "0.0.0.0" ? "HOST" : o.listenAddress;
      endpoints +=
          (endpoints.empty() ? "" : ",") + host + ":" + std::to_string(listeners[p]->port());
      ++pipes;
    }
    const int ranks = pipes * o.ranksPerPipe;
    if (o.launch == "local") {
      const std::string log = (o.out.empty() ? std::string("/tmp") : o.out) + "/compositors-group" +
                              std::to_string(g) + ".log";
      jobs.push_back(std::make_unique<swn::MpiJob>(
          std::vector<std::string>{"-np", std::to_string(ranks)}, swn::compositorProgram(),
          std::vector<std::string>{"--connect", endpoints}, token.text(), log));
    } else {
      if (tokenFile.empty()) {
        tokenFile = "/tmp/sw-session-token-" + std::to_string(::getpid());
        token.writeFile(tokenFile);
        std::printf("%s: waiting for the compositors; start each group (the token is in %s):\n",
                    kProgram, tokenFile.c_str());
      }
      std::printf(
          "  SW_SESSION_TOKEN_FILE=%s mpirun -np %d -x SW_SESSION_TOKEN_FILE sw-compositor "
          "--connect %s\n",
          tokenFile.c_str(), ranks, endpoints.c_str());
    }
  }
  std::fflush(stdout);
  swn::ConnectionOptions connection;
  connection.handshakeTimeoutMs = o.launch == "local" ? o.connectTimeoutMs : 3600000;
  std::vector<std::unique_ptr<swp::DisplayPipe>> pipes;
  for (size_t p = 0; p < config.pipes.size(); ++p) {
    const sws::Pipe& spec = config.pipes[p];
    pipes.push_back(std::make_unique<swp::DisplayPipe>(
        spec.name, spec.width, spec.height,
        swn::CompositorConnection::accept(*listeners[p], token, connection), backend, background));
  }
  if (!tokenFile.empty()) fs::remove(tokenFile);
  // Uploads in parallel: each group loads the file from this machine's disk, streamed.
  const sw::Stopwatch uploadClock;
  std::vector<std::string> uploadErrors(pipes.size());
  {
    std::vector<std::thread> uploads;
    for (size_t p = 0; p < pipes.size(); ++p)
      uploads.emplace_back([&, p] {
        try {
          pipes[p]->link().uploadVolume(o.volume, {});
          pipes[p]->link().setParameters(parameters);
        } catch (const sw::Error& e) {
          uploadErrors[p] = e.what();
        }
      });
    for (std::thread& t : uploads) t.join();
  }
  for (size_t p = 0; p < pipes.size(); ++p)
    if (!uploadErrors[p].empty()) sw::fail("pipe " + pipes[p]->name(), uploadErrors[p]);
  const double uploadMs = uploadClock.elapsedMs();

  std::vector<swp::DisplayPipe*> raw;
  for (auto& p : pipes) raw.push_back(p.get());
  swp::FrameSync sync(raw, o.syncTimeoutMs, std::max(o.syncTimeoutMs, 30000));
  std::printf("%s: %zu pipes, %d groups x %d ranks per pipe, volume %s %s, uploaded in %.0f ms\n",
              kProgram, pipes.size(), config.groupCount, o.ranksPerPipe, o.volume.c_str(),
              sw::volume::dimsText(volume.dims).c_str(), uploadMs);
  for (size_t p = 0; p < pipes.size(); ++p)
    std::printf("  %-22s %dx%d, warp on %s\n", pipes[p]->name().c_str(), pipes[p]->width(),
                pipes[p]->height(), pipes[p]->warpDescription().c_str());

  nlohmann::json frameStats = nlohmann::json::array();
  std::vector<double> frameMs, skewMs, compositeMs, decodeMs, warpMs, roundTripMs;
  int64_t planRows = 0, compositedRows = 0, culledPipes = 0, requestedPipes = 0, stalePipes = 0;
  const sw::Stopwatch runClock;
  for (int f = 0; f < frames; ++f) {
    // The head sample of this frame, latched once for every pipe.
    const sws::FrameState state = path.frame(f);
    sws::Observer observer = config.observer;
    observer.head = state.head;
    std::vector<swp::PipeJob> jobsThisFrame;
    for (const sws::Pipe& spec : config.pipes) {
      const sws::Screen& screen = config.screens[spec.screenIndex];
      const glm::dvec3 eye = sws::eyeRoom(observer, spec.eye);
      swp::PipeJob job;
      job.culled = !sws::screenSeesVolume(screen, eye, state.volume, halfDomain);
      if (!job.culled) job.camera = sws::offAxisCamera(screen, eye, state.volume);
      jobsThisFrame.push_back(job);
    }
    const swp::FrameReport report = sync.runFrame(static_cast<uint64_t>(f), jobsThisFrame);
    frameMs.push_back(report.frameMs);
    skewMs.push_back(report.skewMs);
    double frameComposite = 0.0, frameDecode = 0.0, frameWarp = 0.0, frameRoundTrip = 0.0;
    nlohmann::json pipeStats = nlohmann::json::array();
    for (size_t p = 0; p < pipes.size(); ++p) {
      const swp::PipeReport& r = report.pipes[p];
      const swp::PipeTimings& t = r.timings;
      if (r.status == swp::PipeStatus::kFresh) {
        frameComposite = std::max(frameComposite, t.compositeMs);
        frameDecode = std::max(frameDecode, t.decodeMs);
        frameWarp = std::max(frameWarp, t.warpMs);
        frameRoundTrip = std::max(frameRoundTrip, t.roundTripMs);
        planRows += t.planRows;
        compositedRows += t.compositedRows;
        ++requestedPipes;
      }
      culledPipes += r.status == swp::PipeStatus::kCulled ? 1 : 0;
      stalePipes +=
          (r.status == swp::PipeStatus::kStale || r.status == swp::PipeStatus::kLost) ? 1 : 0;
      if (r.status == swp::PipeStatus::kStale || r.status == swp::PipeStatus::kLost ||
          !r.note.empty())
        std::fprintf(stderr, "%s: frame %d: pipe %s %s: %s\n", kProgram, f,
                     pipes[p]->name().c_str(), swp::pipeStatusName(r.status), r.note.c_str());
      pipeStats.push_back({{"pipe", pipes[p]->name()},
                           {"status", swp::pipeStatusName(r.status)},
                           {"image_frame", r.imageFrame},
                           {"done_ms", r.doneMs},
                           {"round_trip_ms", t.roundTripMs},
                           {"group_ms", t.groupMs},
                           {"composite_ms", t.compositeMs},
                           {"encode_ms", t.encodeMs},
                           {"decode_ms", t.decodeMs},
                           {"upload_ms", t.uploadMs},
                           {"draw_ms", t.drawMs},
                           {"readback_ms", t.readbackMs},
                           {"warp_ms", t.warpMs},
                           {"reply_bytes", t.replyBytes},
                           {"plan_rows", t.planRows},
                           {"composited_rows", t.compositedRows},
                           {"note", r.note}});
    }
    compositeMs.push_back(frameComposite);
    decodeMs.push_back(frameDecode);
    warpMs.push_back(frameWarp);
    roundTripMs.push_back(frameRoundTrip);
    frameStats.push_back({{"frame", f},
                          {"frame_ms", report.frameMs},
                          {"skew_ms", report.skewMs},
                          {"fresh", report.fresh},
                          {"culled", report.culled},
                          {"stale", report.stale},
                          {"lost", report.lost},
                          {"pipes", pipeStats}});
    if (!o.out.empty()) {
      const std::string folder = o.out + "/" + frameFolder(f);
      fs::create_directories(folder);
      std::vector<std::vector<swp::MontageTile>> byEye(3);
      for (size_t p = 0; p < pipes.size(); ++p) {
        sw::writePng(sync.image(p), folder + "/" + config.pipes[p].outputFile);
        const sws::Screen& s = config.screens[config.pipes[p].screenIndex];
        byEye[static_cast<size_t>(config.pipes[p].eye)].push_back(
            {&sync.image(p), s.centreRoom(), s.rightRoom(), s.upRoom(), s.normalRoom(),
             config.pipes[p].name});
      }
      for (size_t e = 0; e < 3; ++e)
        if (!byEye[e].empty())
          sw::writePng(
              swp::montage(byEye[e]),
              folder + "/montage-" + std::string(sws::eyeName(static_cast<sws::Eye>(e))) + ".png");
    }
  }
  const double runMs = runClock.elapsedMs();
  const double savedRows =
      planRows > 0 ? 1.0 - static_cast<double>(compositedRows) / static_cast<double>(planRows)
                   : 0.0;
  const int64_t pipeFrames = static_cast<int64_t>(frames) * static_cast<int64_t>(pipes.size());
  std::printf(
      "%d frames in %.0f ms: %.1f synced frames/s (median frame %.1f ms: %.1f/s); per frame, "
      "slowest pipe: "
      "round trip %.1f ms (composite %.1f), decode %.1f, warp %.1f; skew %.1f ms\n",
      frames, runMs, 1000.0 * frames / runMs, median(frameMs),
      1000.0 / std::max(1e-9, median(frameMs)), median(roundTripMs), median(compositeMs),
      median(decodeMs), median(warpMs), median(skewMs));
  std::printf(
      "work saved: %lld of %lld pipe-frames culled (%.0f%%); screen windows composited %lld of "
      "%lld "
      "intermediate rows (%.0f%% saved); %lld pipe-frames stale or lost%s\n",
      static_cast<long long>(culledPipes), static_cast<long long>(pipeFrames),
      100.0 * static_cast<double>(culledPipes) /
          static_cast<double>(std::max<int64_t>(1, pipeFrames)),
      static_cast<long long>(compositedRows), static_cast<long long>(planRows), 100.0 * savedRows,
      static_cast<long long>(stalePipes),
      o.out.empty() ? "" : " (PNG writing included in frame times)");
  if (!o.stats.empty()) {
    const nlohmann::json out = {{"config", config.sourcePath},
                                {"volume", o.volume},
                                {"frames", frames},
                                {"ranks_per_pipe", o.ranksPerPipe},
                                {"run_ms", runMs},
                                {"synced_fps", 1000.0 * frames / runMs},
                                {"median_frame_ms", median(frameMs)},
                                {"median_skew_ms", median(skewMs)},
                                {"culled_pipe_frames", culledPipes},
                                {"pipe_frames", pipeFrames},
                                {"plan_rows", planRows},
                                {"composited_rows", compositedRows},
                                {"stale_pipe_frames", stalePipes},
                                {"upload_ms", uploadMs},
                                {"per_frame", frameStats}};
    sw::writeFileAtomically(
        o.stats, [&](std::FILE* file) { std::fputs((out.dump(1) + "\n").c_str(), file); });
  }
  for (auto& p : pipes) p->link().close();
  for (auto& job : jobs)
    if (!job->wait(30000))
      std::fprintf(stderr, "%s: a compositor job did not exit; killed it\n", kProgram);
  return stalePipes > 0 ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sw-display: a CAVE, powerwall or stereo desktop from its configuration"};
  Options o;
  app.add_option("--config", o.config, "display configuration (TOML, see config/README.md)")
      ->required();
  app.add_flag("--check", o.check, "validate the file and print the expanded pipes");
  app.add_flag("--json", o.json,
               "with --check: each pipe's eye and screen in the world frame, as JSON");
  app.add_option("--volume", o.volume, "volume file or synthetic:NAME[:NXxNYxNZ]");
  app.add_option("--frames", o.frames, "frames to show (default: the path's length)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--path", o.path,
                 "fixed, rotation, orbit, walk, or a tracker CSV (time,x,y,z,qw,qx,qy,qz)");
  app.add_option("--ranks-per-pipe", o.ranksPerPipe, "compositor ranks of each pipe (default 1)");
  app.add_option("--pipe-size", o.pipeSize, "WxH: override every pipe's output size");
  app.add_option("--out", o.out, "write each frame's pipe images and montages under this folder");
  app.add_option("--launch", o.launch,
                 "local: start the compositors on this machine through mpirun");
  app.add_option("--tf", o.tf, "transfer function (ramp or v:r:g:b:a,...)");
  app.add_option("--tf-file", o.tfFile, "transfer function file");
  app.add_option("--quality", o.quality, "intermediate pixels per voxel (default 1)");
  app.add_option("--interp", o.interp, "bilinear or nearest");
  app.add_option("--early-termination", o.earlyTermination,
                 "opacity at which a ray stops (default 0.99)");
  app.add_option("--opacity-correction", o.opacityCorrection, "true or false (default true)");
  app.add_option("--background", o.background, "R,G,B in [0, 1]");
  app.add_option("--codec", o.codec, "raw, rle-image, rle-window, lz4-window, zstd-window");
  app.add_option("--format", o.format, "float32 or float16");
  app.add_option("--partition", o.partition, "equal or cost (default cost)");
  app.add_option("--warp", o.warp, "auto (GL where EGL opens), gl or cpu");
  app.add_option("--listen-address", o.listenAddress, "address to listen on (default 127.0.0.1)");
  app.add_option("--port", o.port, "first listening port (pipe p gets PORT+p; default: free ports)")
      ->check(CLI::Range(0, 65000));
  app.add_option("--sync-timeout-ms", o.syncTimeoutMs, "swap-barrier timeout (default 2000)")
      ->check(CLI::Range(1, 600000));
  app.add_option("--connect-timeout-ms", o.connectTimeoutMs,
                 "wait for local compositors (default 60000)")
      ->check(CLI::Range(100, 3600000));
  app.add_option("--stats", o.stats, "per-frame, per-pipe timings as JSON");
  if (const std::optional<int> exit = sw::tools::parseOrExit(app, argc, argv, kProgram))
    return *exit;
  try {
    sws::DisplayConfig config = sws::loadDisplayConfig(o.config);
    if (o.check) return runCheck(config, o);
    if (o.volume.empty())
      sw::fail("--volume", "required unless --check (a file or synthetic:engine)");
    return runDisplay(std::move(config), o);
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return 1;
  }
}
