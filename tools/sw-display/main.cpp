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
#include "common/adaptive_flags.h"
#include "common/flag_grammar.h"
#include "common/render_flags.h"
#include "common/volume_flags.h"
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
#include "stereo/head_latch.h"
#include "stereo/head_path.h"
#include "stereo/off_axis_camera.h"
#include "stereo/tracker_receiver.h"
#include "stereo/tracker_recording.h"
#include "stereo/volume_visibility.h"
#include "sw-display/display_quality.h"
#include "sw-display/display_session.h"
#include "sw-display/display_windows.h"
#include "sw-display/group_rejoin.h"
#include "sw-display/timepoint_series.h"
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
  sw::tools::VolumeChoices volume;  // spec empty: none given
  sw::tools::RenderChoices render;  // the shared rendering flags (tools/common/render_flags.h)
  int frames = 0;                   // 0: the path's own length
  std::string path;
  int ranksPerPipe = 1;
  std::string pipeSize;
  std::string out;
  bool pngAlpha = false;  // PNGs keep alpha = accumulated opacity (for comparisons)
  std::string launch;
  std::string warp = "auto";
  std::string listenAddress = "127.0.0.1";
  int port = 0;
  int syncTimeoutMs = 2000;
  int connectTimeoutMs = 60000;
  int restartGroups = 3;  // --launch local: restarts of each lost group (sw-display/group_rejoin.h)
  std::string stats;
  bool captureWindows = false;  // with --out: what each window shows, per frame
  std::string session;          // --session: sw-display/display_session.h
  glm::dmat3 viewFromWorld{1.0};
  std::optional<sw::tools::AdaptiveChoices> adaptive;  // --target-fps (display_quality.h)
  int timepointStep = 0;  // --timepoint-step (sw-display/timepoint_series.h)
  bool timepointStepGiven = false;
};

std::string frameFolder(int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "f%04d", frame);
  return name;
}

// The box of voxel centres in the world frame of docs/rendering-contract.md (half extents): what
// culling tests against. Without a volume, the unit cube (the largest any volume can be).
glm::dvec3 halfDomainOf(const sw::tools::VolumeChoices& choices) {
  if (choices.spec.empty()) return glm::dvec3(0.5);
  const sw::volume::VolumeDescription volume =
      sw::volume::describeVolume(choices.spec, choices.load);
  // The volume as the compositors hold it: on the header's axes with --orientation header.
  const sw::volume::Dims dims = sw::volume::orderedDims(volume.dims, volume.order);
  const glm::dvec3 spacing = sw::volume::orderedSpacing(volume.spacing, volume.order);
  const glm::dvec3 extent = glm::dvec3(dims.x, dims.y, dims.z) * spacing;
  const double longest = std::max({extent.x, extent.y, extent.z});
  return (glm::dvec3(dims.x - 1, dims.y - 1, dims.z - 1) * spacing) / (2.0 * longest);
}

// "fullscreen on monitor 'DP-1'", "fullscreen on monitor 0" or "at 10,20 (natural size)".
std::string placementText(const sws::Window& w) {
  if (!w.monitor.empty()) return "fullscreen on monitor '" + w.monitor + "'";
  if (w.monitorNumber >= 0) return "fullscreen on monitor " + std::to_string(w.monitorNumber);
  return "at " + std::to_string(w.x) + "," + std::to_string(w.y) +
         (w.width > 0 ? ", " + std::to_string(w.width) + "x" + std::to_string(w.height)
                      : std::string(" (natural size)"));
}

nlohmann::json windowsJson(const sws::DisplayConfig& config) {
  nlohmann::json windows = nlohmann::json::array();
  for (const sws::Window& w : config.windows) {
    nlohmann::json pipes = nlohmann::json::array();
    for (size_t p : w.pipes) pipes.push_back(config.pipes[p].name);
    windows.push_back({{"window", w.name},
                       {"stereo", sws::windowStereoName(w.stereo)},
                       {"placement", placementText(w)},
                       {"pipes", pipes}});
  }
  return windows;
}

void printWindowsOfConfig(const sws::DisplayConfig& config) {
  for (const sws::Window& w : config.windows) {
    std::string pipes;
    for (size_t p : w.pipes) pipes += (pipes.empty() ? "" : ", ") + config.pipes[p].name;
    std::printf("  window %-15s %-12s %s: %s\n", w.name.c_str(), sws::windowStereoName(w.stereo),
                placementText(w).c_str(), pipes.c_str());
  }
}

int runCheck(const sws::DisplayConfig& config, const Options& o) {
  std::vector<sws::PipeCheck> checks = sws::checkReport(config, 0);
  // With --volume, whether each pipe sees that volume's own box, as the display culls.
  const glm::dvec3 halfDomain = halfDomainOf(o.volume);
  sws::FrameState state = config.path.frame(0);
  state.volume.roomFromWorldRotation *= o.viewFromWorld;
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
                                {"pipes", pipes},
                                {"windows", windowsJson(config)}};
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
  printWindowsOfConfig(config);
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
  return sws::HeadPath::tracked(
      sws::loadTrackerCsv(o.path, config.metresPerUnit), config.volume, 60.0,
      o.frames > 0 ? std::optional<int64_t>(o.frames) : std::nullopt, o.path);
}

using sw::tools::median;

// What the run needs, from flags checked before any process starts.
struct Plan {
  swn::RenderParameters parameters;
  swp::WarpBackend backend = swp::WarpBackend::kAuto;
  sws::HeadPath path;
  int frames = 1;
  sw::volume::VolumeDescription volume;
  glm::dvec3 halfDomain{0.5};
  glm::dmat3 viewFromWorld{1.0};  // a session's view orientation (sw-display/display_session.h)
  sw::display::TimepointSeries series;  // --timepoint-step: the slot of each frame
};

// Everything that can be wrong with the flags is checked here, before any process starts.
Plan planRun(sws::DisplayConfig& config, const Options& o) {
  Plan plan;
  plan.parameters = o.render.renderParameters();
  const size_t warp = sw::tools::oneOf(o.warp, "--warp", {"auto", "gl", "cpu"});
  plan.backend = warp == 1   ? swp::WarpBackend::kGl
                 : warp == 2 ? swp::WarpBackend::kCpu
                             : swp::WarpBackend::kAuto;
  if (!o.launch.empty()) sw::tools::oneOf(o.launch, "--launch", {"local"});
  if (o.ranksPerPipe < 1 || o.ranksPerPipe > 256) sw::fail("--ranks-per-pipe", "must be 1..256");
  if (!o.pipeSize.empty()) {
    int64_t w = 0, h = 0;
    sw::parseSize2(o.pipeSize, "--pipe-size", sws::kMaxOutputSize, w, h);
    for (sws::Pipe& p : config.pipes) {
      p.width = static_cast<int>(w);
      p.height = static_cast<int>(h);
    }
  }
  plan.path = pathFor(config, o);
  plan.frames =
      o.frames > 0 ? o.frames : static_cast<int>(std::max<int64_t>(1, plan.path.frameCount()));
  plan.volume = sw::volume::describeVolume(o.volume.spec, o.volume.load);
  plan.series = sw::display::planTimepointSeries(o.timepointStepGiven, o.timepointStep,
                                                 o.volume.spec, plan.volume, o.volume.load);
  plan.halfDomain = halfDomainOf(o.volume);
  plan.viewFromWorld = o.viewFromWorld;
  return plan;
}

// The display's side of the compositor groups: one listener per pipe, and with --launch local
// one MPI job per group with one endpoint per pipe of the group.
struct Compositors {
  // The token file and the groups' logs without --out: only this user can enter it, and it is
  // removed with them at exit and on SIGINT/SIGTERM/SIGHUP. First, so it goes after the jobs.
  std::unique_ptr<swn::PrivateDir> privateDir;
  swn::SessionToken token = swn::SessionToken::generate();
  std::vector<std::unique_ptr<swn::TcpListener>> listeners;
  std::vector<std::unique_ptr<swn::MpiJob>> jobs;
  std::string tokenFile;  // without --launch: where the printed commands read the token
  std::vector<std::string> handStartLines;  // without --launch: the printed command per group

  swn::PrivateDir& folder() {
    if (!privateDir) privateDir = std::make_unique<swn::PrivateDir>();
    return *privateDir;
  }
};

// "HOST:PORT,..." of the pipes of group g.
std::string groupEndpoints(const sws::DisplayConfig& config, const Compositors& c, int g,
                           const Options& o, int& pipes) {
  std::string endpoints;
  pipes = 0;
  for (size_t p = 0; p < config.pipes.size(); ++p) {
    if (config.pipes[p].group != g) continue;
    const std::string host = o.listenAddress == "0.0.0.0" ? "HOST" : o.listenAddress;
    endpoints +=
        (endpoints.empty() ? "" : ",") + host + ":" + std::to_string(c.listeners[p]->port());
    ++pipes;
  }
  return endpoints;
}

// Group g's mpirun job here (--launch local); `restart` > 0 for the restart of a lost group,
// whose log is a new file beside the first (compositors-group<g>-restart<n>.log).
std::unique_ptr<swn::MpiJob> startGroupJob(const sws::DisplayConfig& config, const Options& o,
                                           Compositors& c, int g, int restart) {
  int pipes = 0;
  const std::string endpoints = groupEndpoints(config, c, g, o, pipes);
  const int ranks = pipes * o.ranksPerPipe;
  // Under --out (the user's folder) the log is truncated if there, never followed through
  // a symlink (MpiJob); otherwise it is made afresh in the private folder.
  const std::string name = "compositors-group" + std::to_string(g) +
                           (restart > 0 ? "-restart" + std::to_string(restart) : "") + ".log";
  const std::string log = o.out.empty() ? c.folder().createFile(name) : o.out + "/" + name;
  return std::make_unique<swn::MpiJob>(
      std::vector<std::string>{"-np", std::to_string(ranks)}, swn::compositorProgram(),
      std::vector<std::string>{"--connect", endpoints}, c.token.text(), log);
}

// Starts each group here (--launch local) or prints the command that starts it elsewhere.
void startCompositors(const sws::DisplayConfig& config, const Options& o, Compositors& c) {
  for (size_t p = 0; p < config.pipes.size(); ++p)
    c.listeners.push_back(std::make_unique<swn::TcpListener>(
        o.port > 0 ? o.port + static_cast<int>(p) : 0, o.listenAddress));
  for (int g = 0; g < config.groupCount; ++g) {
    if (o.launch == "local") {
      c.jobs.push_back(startGroupJob(config, o, c, g, 0));
      continue;
    }
    int pipes = 0;
    const std::string endpoints = groupEndpoints(config, c, g, o, pipes);
    const int ranks = pipes * o.ranksPerPipe;
    if (c.tokenFile.empty()) {
      c.tokenFile = c.token.writeFile(c.folder());
      std::printf("%s: waiting for the compositors; start each group (the token is in %s):\n",
                  kProgram, c.tokenFile.c_str());
    }
    c.handStartLines.push_back("  SW_SESSION_TOKEN_FILE=" + c.tokenFile + " mpirun -np " +
                               std::to_string(ranks) +
                               " -x SW_SESSION_TOKEN_FILE sw-compositor --connect " + endpoints);
    std::printf("%s\n", c.handStartLines.back().c_str());
  }
  std::fflush(stdout);
}

// Why a group started here did not dial in, for the error that says so: whether its mpirun
// is still running and how its log ends (the log may sit in a folder a test then removes).
std::string launchedGroupState(swn::MpiJob& job, int group) {
  constexpr size_t kLogTail = 2000;
  const std::optional<int> status = job.wait(0);
  std::string log = job.log();
  if (log.size() > kLogTail) log = "..." + log.substr(log.size() - kLogTail);
  return "; compositor group " + std::to_string(group) + " (mpirun) " +
         (status ? "exited with status " + std::to_string(*status) : std::string("is running")) +
         (log.empty() ? ", its log is empty" : ", its log ends:\n" + log);
}

// One pipe per listener, each once its group has dialled in and shown the token.
std::vector<std::unique_ptr<swp::DisplayPipe>> connectPipes(const sws::DisplayConfig& config,
                                                            const Options& o, const Plan& plan,
                                                            Compositors& c) {
  swn::ConnectionOptions connection;
  connection.handshakeTimeoutMs = o.launch == "local" ? o.connectTimeoutMs : 3600000;
  std::vector<std::unique_ptr<swp::DisplayPipe>> pipes;
  for (size_t p = 0; p < config.pipes.size(); ++p) {
    const sws::Pipe& spec = config.pipes[p];
    std::optional<swn::CompositorConnection> link;
    // A group launched here whose mpirun has ended will never dial in: say so at once.
    if (!c.jobs.empty())
      connection.giveUp = [&job = *c.jobs[spec.group]]() -> std::string {
        const std::optional<int> status = job.wait(0);
        return status ? "its mpirun exited with status " + std::to_string(*status) : "";
      };
    try {
      link.emplace(swn::CompositorConnection::accept(*c.listeners[p], c.token, connection));
    } catch (const sw::Error& e) {
      if (c.jobs.empty()) throw;
      sw::fail("pipe " + spec.name, e.what() + launchedGroupState(*c.jobs[spec.group], spec.group));
    }
    pipes.push_back(std::make_unique<swp::DisplayPipe>(
        spec.name, spec.width, spec.height, std::move(*link), plan.backend, o.render.background));
  }
  // Connected: the token has done its work and leaves no file behind, unless a group may be
  // started again by hand with the printed line (group_rejoin.h): then it stays, in the
  // private folder, until the run ends.
  if (!c.tokenFile.empty() && o.restartGroups == 0) c.privateDir->removeFile(c.tokenFile);
  return pipes;
}

// Uploads in parallel: each group loads the file from this machine's disk, streamed. Returns
// the milliseconds it took; the first pipe that failed fails the run.
double uploadVolume(std::vector<std::unique_ptr<swp::DisplayPipe>>& pipes, const Options& o,
                    const Plan& plan) {
  const sw::Stopwatch uploadClock;
  std::vector<std::string> uploadErrors(pipes.size());
  {
    std::vector<std::thread> uploads;
    for (size_t p = 0; p < pipes.size(); ++p)
      uploads.emplace_back([&, p] {
        try {
          sw::display::uploadSeries(pipes[p]->link(), o.volume.spec, o.volume.load, plan.series);
          pipes[p]->link().setParameters(plan.parameters);
        } catch (const sw::Error& e) {
          uploadErrors[p] = e.what();
        }
      });
    for (std::thread& t : uploads) t.join();
  }
  for (size_t p = 0; p < pipes.size(); ++p)
    if (!uploadErrors[p].empty()) sw::fail("pipe " + pipes[p]->name(), uploadErrors[p]);
  return uploadClock.elapsedMs();
}

// A live [tracker] source: its receiver thread and the once-per-frame latch.
struct LiveHead {
  sws::TrackerReceiver receiver;
  sws::HeadLatch latch;
  sws::TrackerSettings settings;
  int64_t badReported = 0;  // bad datagrams already reported
  int badReports = 0;       // frames that reported some
  bool held = false;        // the previous frame was held

  LiveHead(const sws::TrackerSettings& s, const sws::HeadPose& initial)
      : receiver(s), latch(initial, s.lostAfterMs), settings(s) {}
};

// Bound before anything starts, so a port in use fails the run at once.
std::unique_ptr<LiveHead> startTracker(const sws::DisplayConfig& config) {
  if (!config.tracker || !config.tracker->live()) return nullptr;
  auto live = std::make_unique<LiveHead>(*config.tracker, config.observer.head);
  std::printf("%s: tracker %s listening on %s:%d (body %lld)%s\n", kProgram,
              sws::trackerSourceName(live->settings.source), live->settings.bindAddress.c_str(),
              live->receiver.port(), static_cast<long long>(live->settings.body),
              live->settings.lockstep ? ", lockstep" : "");
  return live;
}

// New bad datagrams since the last frame, on stderr; after 10 such frames only counted.
void reportBadDatagrams(LiveHead& live, int f) {
  constexpr int kMaxBadReports = 10;
  const sws::BadDatagrams bad = live.receiver.bad();
  if (bad.count == live.badReported) return;
  if (live.badReports < kMaxBadReports)
    std::fprintf(stderr, "%s: frame %d: tracker: %lld bad datagram(s) dropped, the latest: %s%s\n",
                 kProgram, f, static_cast<long long>(bad.count - live.badReported),
                 bad.latest.c_str(),
                 live.badReports + 1 == kMaxBadReports ? " (further ones are only counted)" : "");
  ++live.badReports;
  live.badReported = bad.count;
}

// Frame f's head, latched once for every pipe before the frame-sync point: the live
// tracker's newest sample (in lockstep, the first whose DTrack frame counter reaches f), or
// the path's pose. A held frame says so on stderr when holding starts, and when it ends.
sws::LatchedHead latchHead(const Plan& plan, LiveHead* live, int f) {
  if (!live) return {plan.path.frame(f).head, false, "", std::nullopt};
  const std::optional<sws::LiveSample> sample =
      live->settings.lockstep
          ? live->receiver.waitForCounter(static_cast<uint64_t>(f), live->settings.lostAfterMs)
          : live->receiver.newest();
  sws::LatchedHead head = live->latch.latch(sample, sws::TrackerClock::now());
  reportBadDatagrams(*live, f);
  if (head.held != live->held || (!head.held && !head.note.empty()))
    std::fprintf(stderr, "%s: frame %d: %s\n", kProgram, f, head.note.c_str());
  live->held = head.held;
  return head;
}

// The head sample of frame f, latched once for every pipe: each pipe's view, or culled.
std::vector<swp::PipeJob> jobsOfFrame(const sws::DisplayConfig& config, const Plan& plan, int f,
                                      const sws::HeadPose& head) {
  sws::FrameState state = plan.path.frame(f);
  state.volume.roomFromWorldRotation *= plan.viewFromWorld;
  sws::Observer observer = config.observer;
  observer.head = head;
  std::vector<swp::PipeJob> jobs;
  for (const sws::Pipe& spec : config.pipes) {
    const sws::Screen& screen = config.screens[spec.screenIndex];
    const glm::dvec3 eye = sws::eyeRoom(observer, spec.eye);
    swp::PipeJob job;
    job.culled = !sws::screenSeesVolume(screen, eye, state.volume, plan.halfDomain);
    if (!job.culled) job.camera = sws::offAxisCamera(screen, eye, state.volume);
    job.slot = plan.series.slotOfFrame(f);
    jobs.push_back(job);
  }
  return jobs;
}

// Per-frame numbers over the run; per frame the slowest fresh pipe's stage times.
struct RunTotals {
  nlohmann::json frameStats = nlohmann::json::array();
  std::vector<double> frameMs, skewMs, compositeMs, decodeMs, warpMs, roundTripMs;
  std::vector<double> swapSkewMs;  // with windows: first to last buffer swap of each frame
  size_t windows = 0;
  std::string hardwareSwapGroup = "absent";
  int64_t planRows = 0, compositedRows = 0, culledPipes = 0, requestedPipes = 0, stalePipes = 0;
  int64_t setupPipes = 0;   // pipe-frames whose request classified a new axis (not stale)
  nlohmann::json tracker;   // a live tracker's datagram and held-frame counts; null without
  nlohmann::json adaptive;  // --target-fps: target, achieved rate, median quality per pipe
};

std::vector<std::string> pipeNames(const sws::DisplayConfig& config) {
  std::vector<std::string> names;
  for (const sws::Pipe& pipe : config.pipes) names.push_back(pipe.name);
  return names;
}

nlohmann::json vec3Json(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

// Frame f's latched head and each pipe's eye (room frame, metres) into its stats entry.
void recordHead(const sws::DisplayConfig& config, const sws::LatchedHead& head, RunTotals& totals) {
  sws::Observer observer = config.observer;
  observer.head = head.head;
  const glm::dquat& q = head.head.roomFromHead;
  nlohmann::json& frame = totals.frameStats.back();
  frame["head"] = {{"position_room", vec3Json(head.head.positionRoom)},
                   {"orientation", {q.w, q.x, q.y, q.z}},
                   {"held", head.held},
                   {"note", head.note}};
  if (head.frameCounter) frame["head"]["tracker_frame"] = *head.frameCounter;
  for (size_t p = 0; p < config.pipes.size(); ++p)
    frame["pipes"][p]["eye_room"] = vec3Json(sws::eyeRoom(observer, config.pipes[p].eye));
}

// The live tracker's totals: a line for the summary and the --stats entry.
void summariseTracker(const LiveHead& live, int frames, RunTotals& totals) {
  const sws::BadDatagrams bad = live.receiver.bad();
  std::printf("tracker: %lld datagrams, %lld bad%s%s; %lld of %d frames held the last pose\n",
              static_cast<long long>(live.receiver.datagrams()), static_cast<long long>(bad.count),
              bad.count > 0 ? " (the latest: " : "",
              bad.count > 0 ? (bad.latest + ")").c_str() : "",
              static_cast<long long>(live.latch.heldFrames()), frames);
  totals.tracker = {{"source", sws::trackerSourceName(live.settings.source)},
                    {"port", live.receiver.port()},
                    {"datagrams", live.receiver.datagrams()},
                    {"bad_datagrams", bad.count},
                    {"latest_bad_datagram", bad.latest},
                    {"held_pose_frames", live.latch.heldFrames()}};
}

nlohmann::json pipeJson(const std::string& name, const swp::PipeReport& r) {
  const swp::PipeTimings& t = r.timings;
  return {{"pipe", name},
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
          {"quality", r.status == swp::PipeStatus::kFresh ? nlohmann::json(t.quality) : nullptr},
          {"plan_quality", t.planQuality},
          {"setup", r.setup},
          {"setup_ms", t.setupMs},
          {"note", r.note}};
}

// Adds frame f's report to the totals; a stale or lost pipe, or one with a note, is one line
// on stderr.
void recordFrame(const swp::FrameReport& report,
                 const std::vector<std::unique_ptr<swp::DisplayPipe>>& pipes, int f,
                 RunTotals& totals) {
  totals.frameMs.push_back(report.frameMs);
  totals.skewMs.push_back(report.skewMs);
  double composite = 0.0, decode = 0.0, warp = 0.0, roundTrip = 0.0;
  nlohmann::json pipeStats = nlohmann::json::array();
  for (size_t p = 0; p < pipes.size(); ++p) {
    const swp::PipeReport& r = report.pipes[p];
    const swp::PipeTimings& t = r.timings;
    if (r.status == swp::PipeStatus::kFresh) {
      composite = std::max(composite, t.compositeMs);
      decode = std::max(decode, t.decodeMs);
      warp = std::max(warp, t.warpMs);
      roundTrip = std::max(roundTrip, t.roundTripMs);
      totals.planRows += t.planRows;
      totals.compositedRows += t.compositedRows;
      ++totals.requestedPipes;
    }
    const bool staleOrLost =
        r.status == swp::PipeStatus::kStale || r.status == swp::PipeStatus::kLost;
    totals.culledPipes += r.status == swp::PipeStatus::kCulled ? 1 : 0;
    totals.stalePipes += staleOrLost ? 1 : 0;
    totals.setupPipes += r.setup.empty() ? 0 : 1;
    if (!r.setup.empty() && r.status == swp::PipeStatus::kFresh)
      std::printf("%s: frame %d: pipe %s setup: classified %s in %.0f ms (the frame waited)\n",
                  kProgram, f, pipes[p]->name().c_str(), r.setup.c_str(), t.setupMs);
    if (staleOrLost || !r.note.empty())
      std::fprintf(stderr, "%s: frame %d: pipe %s %s: %s\n", kProgram, f, pipes[p]->name().c_str(),
                   swp::pipeStatusName(r.status), r.note.c_str());
    pipeStats.push_back(pipeJson(pipes[p]->name(), r));
  }
  totals.compositeMs.push_back(composite);
  totals.decodeMs.push_back(decode);
  totals.warpMs.push_back(warp);
  totals.roundTripMs.push_back(roundTrip);
  totals.frameStats.push_back({{"frame", f},
                               {"frame_ms", report.frameMs},
                               {"skew_ms", report.skewMs},
                               {"fresh", report.fresh},
                               {"culled", report.culled},
                               {"stale", report.stale},
                               {"lost", report.lost},
                               {"setup", report.setup},
                               {"pipes", pipeStats}});
}

// Frame f's pipe images and one montage per eye under --out. Opaque, as the screens showed
// them, and labelled with the pipes' names; --png-alpha keeps alpha = accumulated opacity (and
// the montage's gaps transparent) for comparisons.
void writeFramePngs(const sws::DisplayConfig& config, const swp::FrameSync& sync, const Options& o,
                    int f) {
  const std::string folder = o.out + "/" + frameFolder(f);
  fs::create_directories(folder);
  std::vector<std::vector<swp::MontageTile>> byEye(3);
  for (size_t p = 0; p < config.pipes.size(); ++p) {
    const sws::Pipe& pipe = config.pipes[p];
    const sw::Image& image = sync.image(p);
    sw::writePng(o.pngAlpha ? image : swp::opaqueCopy(image), folder + "/" + pipe.outputFile);
    const sws::Screen& s = config.screens[pipe.screenIndex];
    byEye[static_cast<size_t>(pipe.eye)].push_back(
        {&image, s.centreRoom(), s.rightRoom(), s.upRoom(), s.normalRoom(), pipe.name});
  }
  swp::MontageStyle style;
  style.keepAlpha = o.pngAlpha;
  for (size_t e = 0; e < 3; ++e)
    if (!byEye[e].empty())
      sw::writePng(
          swp::montage(byEye[e], style),
          folder + "/montage-" + std::string(sws::eyeName(static_cast<sws::Eye>(e))) + ".png");
}

void printRunSummary(const RunTotals& t, int frames, size_t pipes, double runMs, const Options& o) {
  const double savedRows =
      t.planRows > 0 ? 1.0 - static_cast<double>(t.compositedRows) / static_cast<double>(t.planRows)
                     : 0.0;
  const int64_t pipeFrames = static_cast<int64_t>(frames) * static_cast<int64_t>(pipes);
  std::printf(
      "%d frames in %.0f ms: %.1f synced frames/s (median frame %.1f ms: %.1f/s); per frame, "
      "slowest pipe: "
      "round trip %.1f ms (composite %.1f), decode %.1f, warp %.1f; skew %.1f ms\n",
      frames, runMs, 1000.0 * frames / runMs, median(t.frameMs),
      1000.0 / std::max(1e-9, median(t.frameMs)), median(t.roundTripMs), median(t.compositeMs),
      median(t.decodeMs), median(t.warpMs), median(t.skewMs));
  std::printf(
      "work saved: %lld of %lld pipe-frames culled (%.0f%%); screen windows composited %lld of "
      "%lld "
      "intermediate rows (%.0f%% saved); %lld pipe-frames stale or lost%s\n",
      static_cast<long long>(t.culledPipes), static_cast<long long>(pipeFrames),
      100.0 * static_cast<double>(t.culledPipes) /
          static_cast<double>(std::max<int64_t>(1, pipeFrames)),
      static_cast<long long>(t.compositedRows), static_cast<long long>(t.planRows),
      100.0 * savedRows, static_cast<long long>(t.stalePipes),
      o.out.empty() ? "" : " (PNG writing included in frame times)");
  if (t.setupPipes > 0)
    std::printf(
        "setup: %lld pipe-frames classified a new principal axis (frames held, not stale)\n",
        static_cast<long long>(t.setupPipes));
  if (t.windows > 0)
    std::printf(
        "windows: %zu, swapped together after the barrier: median swap skew %.2f ms; "
        "hardware swap group: %s\n",
        t.windows, median(t.swapSkewMs), t.hardwareSwapGroup.c_str());
}

void writeRunStats(const sws::DisplayConfig& config, const RunTotals& t, int frames, size_t pipes,
                   double runMs, double uploadMs, double setupMs, const Options& o) {
  const nlohmann::json out = {
      {"config", config.sourcePath},
      {"volume", o.volume.spec},
      {"frames", frames},
      {"ranks_per_pipe", o.ranksPerPipe},
      {"run_ms", runMs},
      {"synced_fps", 1000.0 * frames / runMs},
      {"median_frame_ms", median(t.frameMs)},
      {"median_skew_ms", median(t.skewMs)},
      {"culled_pipe_frames", t.culledPipes},
      {"pipe_frames", static_cast<int64_t>(frames) * static_cast<int64_t>(pipes)},
      {"plan_rows", t.planRows},
      {"composited_rows", t.compositedRows},
      {"stale_pipe_frames", t.stalePipes},
      {"setup_pipe_frames", t.setupPipes},
      {"upload_ms", uploadMs},
      {"setup_ms", setupMs},
      {"windows", t.windows},
      {"median_swap_skew_ms", t.swapSkewMs.empty() ? 0.0 : median(t.swapSkewMs)},
      {"hardware_swap_group", t.hardwareSwapGroup},
      {"tracker", t.tracker},
      {"adaptive", t.adaptive},
      {"per_frame", t.frameStats}};
  sw::writeFileAtomically(o.stats,
                          [&](std::FILE* file) { std::fputs((out.dump(1) + "\n").c_str(), file); });
}

// Setup before the first frame is due: every pipe renders frame 0's view once, with the
// upload's generous deadline, so that its compositors classify the volume for the transfer
// function (and the warp starts) outside the barrier; frame 0 then runs like any other and a
// pipe is stale only for a frame it really missed. With --timepoint-step every timepoint's slot
// is rendered once, so each is classified here and not in a frame. A pipe that fails here says
// why on stderr; its frames report it. Returns the milliseconds it took.
double warmUpPipes(swp::FrameSync& sync,
                   const std::vector<std::unique_ptr<swp::DisplayPipe>>& pipes,
                   const sws::DisplayConfig& config, const Plan& plan) {
  const sw::Stopwatch clock;
  std::vector<swp::PipeJob> jobs = jobsOfFrame(config, plan, 0, plan.path.frame(0).head);
  for (int64_t t = 0; t < plan.series.timepoints; ++t) {
    for (swp::PipeJob& job : jobs) job.slot = static_cast<int>(t);
    const swp::FrameReport setup =
        sync.warmUp(0, jobs, swn::ConnectionOptions{}.volumeReadyTimeoutMs);
    for (size_t p = 0; p < pipes.size(); ++p) {
      const swp::PipeReport& r = setup.pipes[p];
      if (r.status == swp::PipeStatus::kStale || r.status == swp::PipeStatus::kLost)
        std::fprintf(stderr, "%s: setup: pipe %s %s: %s\n", kProgram, pipes[p]->name().c_str(),
                     swp::pipeStatusName(r.status), r.note.c_str());
    }
  }
  const double ms = clock.elapsedMs();
  std::printf("%s: setup (classification, first warp) in %.0f ms\n", kProgram, ms);
  return ms;
}

// The windows' lines of the start-up report.
void printWindows(const sw::display::DisplayWindows& windows) {
  for (const std::string& line : windows.descriptions()) std::printf("  %s\n", line.c_str());
  if (!windows.empty())
    std::printf("  hardware swap group: %s\n", windows.hardwareSwapGroup().c_str());
}

// Frame f on the windows (after the barrier), its swap skew in the totals, and with
// --capture-windows what each window shows under --out.
void showFrame(sw::display::DisplayWindows& windows, const swp::FrameSync& sync, const Options& o,
               int f, RunTotals& totals) {
  if (windows.empty()) return;
  const double swapSkewMs = windows.present(sync);
  totals.swapSkewMs.push_back(swapSkewMs);
  totals.frameStats.back()["swap_skew_ms"] = swapSkewMs;
  if (o.captureWindows) windows.capture(o.out + "/" + frameFolder(f));
}

// With --restart-groups > 0, what brings a lost pipe back (restarting its group itself with
// --launch local, else waiting for the user to start it by hand); else null (a lost pipe
// stays lost).
std::unique_ptr<sw::display::GroupRejoin> makeRejoin(const sws::DisplayConfig& config,
                                                     const Options& o, const Plan& plan,
                                                     Compositors& c) {
  if (o.restartGroups <= 0) return nullptr;
  std::vector<swn::TcpListener*> listeners;
  for (auto& l : c.listeners) listeners.push_back(l.get());
  std::vector<int> groupOfPipe;
  for (const sws::Pipe& pipe : config.pipes) groupOfPipe.push_back(pipe.group);
  sw::display::RejoinSettings settings;
  settings.maxRestarts = o.restartGroups;
  return std::make_unique<sw::display::GroupRejoin>(
      listeners, groupOfPipe, c.token, c.jobs,
      [&config, &o, &c](int g, int restart) { return startGroupJob(config, o, c, g, restart); },
      [&o, &plan](swn::CompositorConnection& link) {
        sw::display::uploadSeries(link, o.volume.spec, o.volume.load, plan.series);
        link.setParameters(plan.parameters);
      },
      settings, c.handStartLines);
}

int runDisplay(sws::DisplayConfig config, const Options& o) {
  const Plan plan = planRun(config, o);
  if (o.captureWindows && o.out.empty()) sw::fail("--capture-windows", "needs --out DIR");
  // Before any compositor starts: a missing X display or monitor is the one error.
  sw::display::DisplayWindows windows(config);
  const std::unique_ptr<LiveHead> live = startTracker(config);
  // Only once every input has been checked, so a bad flag or volume leaves no folder behind.
  if (!o.out.empty()) fs::create_directories(o.out);
  Compositors compositors;
  startCompositors(config, o, compositors);
  std::vector<std::unique_ptr<swp::DisplayPipe>> pipes = connectPipes(config, o, plan, compositors);
  const double uploadMs = uploadVolume(pipes, o, plan);

  std::vector<swp::DisplayPipe*> raw;
  for (auto& p : pipes) raw.push_back(p.get());
  // Before the frame sync, whose workers call it; the sync ends first (below).
  const std::unique_ptr<sw::display::GroupRejoin> rejoin = makeRejoin(config, o, plan, compositors);
  std::optional<swp::FrameSync> syncSlot;
  swp::FrameSync& sync = syncSlot.emplace(raw, o.syncTimeoutMs, std::max(o.syncTimeoutMs, 30000));
  if (rejoin)
    sync.setRejoin([&](size_t p, std::string& note) {
      std::optional<swn::CompositorConnection> link = rejoin->rejoin(p, note);
      if (link) pipes[p]->replaceLink(std::move(*link));
      return link.has_value();
    });
  std::printf("%s: %zu pipes, %d groups x %d ranks per pipe, volume %s %s%s, uploaded in %.0f ms\n",
              kProgram, pipes.size(), config.groupCount, o.ranksPerPipe, o.volume.spec.c_str(),
              sw::volume::dimsText(plan.volume.dims).c_str(), plan.series.text().c_str(), uploadMs);
  for (size_t p = 0; p < pipes.size(); ++p)
    std::printf("  %-22s %dx%d, warp on %s\n", pipes[p]->name().c_str(), pipes[p]->width(),
                pipes[p]->height(), pipes[p]->warpDescription().c_str());
  printWindows(windows);

  const double setupMs = warmUpPipes(sync, pipes, config, plan);

  RunTotals totals;
  totals.windows = windows.size();
  totals.hardwareSwapGroup = windows.hardwareSwapGroup();
  std::optional<sw::display::DisplayQuality> adaptive;
  if (o.adaptive) adaptive.emplace(*o.adaptive, pipes.size(), o.render.quality);
  const sw::Stopwatch runClock;
  int frames = 0;
  while (frames < plan.frames && !windows.closeRequested()) {
    const int f = frames++;
    const sws::LatchedHead head = latchHead(plan, live.get(), f);
    std::vector<swp::PipeJob> jobs = jobsOfFrame(config, plan, f, head.head);
    if (adaptive) adaptive->assign({head.head, plan.path.frame(f).volume}, jobs);
    const swp::FrameReport report = sync.runFrame(static_cast<uint64_t>(f), jobs);
    recordFrame(report, pipes, f, totals);
    if (adaptive) adaptive->record(report, totals.frameStats.back());
    recordHead(config, head, totals);
    if (!o.out.empty()) writeFramePngs(config, sync, o, f);
    showFrame(windows, sync, o, f, totals);
  }
  const double runMs = runClock.elapsedMs();
  syncSlot.reset();  // no worker is rejoining while the links close and the jobs end
  printRunSummary(totals, frames, pipes.size(), runMs, o);
  if (adaptive) std::printf("%s\n", adaptive->summary(pipeNames(config)).c_str());
  if (adaptive) totals.adaptive = adaptive->statsJson(pipeNames(config));
  if (live) summariseTracker(*live, frames, totals);
  if (!o.stats.empty())
    writeRunStats(config, totals, frames, pipes.size(), runMs, uploadMs, setupMs, o);
  for (auto& p : pipes) p->link().close();
  for (auto& job : compositors.jobs)
    if (!job->wait(30000))
      std::fprintf(stderr, "%s: a compositor job did not exit; killed it\n", kProgram);
  return totals.stalePipes > 0 ? 3 : 0;
}

// The flags only sw-display has; the shared ones are added by the caller.
void addDisplayFlags(CLI::App& app, Options& o) {
  app.add_option("--config", o.config, "display configuration (TOML, see config/README.md)")
      ->required();
  app.add_flag("--check", o.check, "validate the file and print the expanded pipes");
  app.add_flag("--json", o.json,
               "with --check: each pipe's eye and screen in the world frame, as JSON");
  app.add_option("--frames", o.frames, "frames to show (default: the path's length)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--path", o.path,
                 "fixed, rotation, orbit, walk, or a tracker CSV (time,x,y,z,qw,qx,qy,qz)");
  app.add_option("--ranks-per-pipe", o.ranksPerPipe, "compositor ranks of each pipe (default 1)");
  app.add_option("--pipe-size", o.pipeSize, "WxH: override every pipe's output size");
  app.add_option("--out", o.out, "write each frame's pipe images and montages under this folder");
  app.add_flag("--png-alpha", o.pngAlpha,
               "PNGs under --out keep alpha = accumulated opacity (default: opaque, as shown)");
  app.add_option("--launch", o.launch,
                 "local: start the compositors on this machine through mpirun");
  app.add_option("--warp", o.warp, "auto (GL where EGL opens), gl or cpu");
  app.add_option("--listen-address", o.listenAddress, "address to listen on (default 127.0.0.1)");
  app.add_option("--port", o.port, "first listening port (pipe p gets PORT+p; default: free ports)")
      ->check(CLI::Range(0, 65000));
  app.add_option("--sync-timeout-ms", o.syncTimeoutMs, "swap-barrier timeout (default 2000)")
      ->check(CLI::Range(1, 600000));
  app.add_option("--restart-groups", o.restartGroups,
                 "--launch local: times each lost compositor group is started again (default 3; "
                 "0: a lost pipe stays lost); without --launch, 0 refuses a group started "
                 "again by hand")
      ->check(CLI::Range(0, 100));
  app.add_option("--connect-timeout-ms", o.connectTimeoutMs,
                 "wait for local compositors (default 60000)")
      ->check(CLI::Range(100, 3600000));
  app.add_option("--stats", o.stats, "per-frame, per-pipe timings as JSON");
  app.add_option("--session", o.session,
                 "a session file (docs/sessions.md): its volume, TF and settings on every pipe");
  app.add_option("--timepoint-step", o.timepointStep,
                 "a 4-D series: upload every timepoint once and show each for N frames in turn "
                 "(frame f shows timepoint (f / N) mod T; default: the --timepoint volume alone)");
  app.add_flag("--capture-windows", o.captureWindows,
               "with --out: what each window shows, as f0000/window-<name>.png (X screenshot)");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"sw-display: a CAVE, powerwall or stereo desktop from its configuration"};
  Options o;
  sw::tools::VolumeFlags volumeFlags;
  sw::tools::RenderFlags renderFlags;
  addDisplayFlags(app, o);
  volumeFlags.add(app, "", false);
  renderFlags.addTransferFunction(app);
  renderFlags.addQuality(app);
  renderFlags.addShading(app);
  renderFlags.addClassification(app);
  renderFlags.addLuminance(app);
  renderFlags.addBackground(app);
  renderFlags.addCodec(app);
  renderFlags.addPartition(app);
  sw::tools::AdaptiveFlags adaptiveFlags;
  adaptiveFlags.add(app);
  if (const std::optional<int> exit = sw::tools::parseOrExit(app, argc, argv, kProgram))
    return *exit;
  o.timepointStepGiven = app.count("--timepoint-step") > 0;
  try {
    sws::DisplayConfig config = sws::loadDisplayConfig(o.config);
    o.volume = volumeFlags.resolve();
    // The config names the volume's axes ([volume] axes); --orientation overrides it.
    if (config.volumeAxesFromHeader && !o.volume.orientationGiven)
      o.volume.load.orientation = sw::volume::Orientation::kHeader;
    o.render = renderFlags.resolve();
    if (!o.session.empty())
      o.viewFromWorld = sw::tools::applyDisplaySession(app, o.session, o.volume, o.render);
    o.adaptive = adaptiveFlags.resolve();
    if (o.check) return runCheck(config, o);
    if (o.volume.spec.empty())
      sw::fail("--volume", "required unless --check (a file or synthetic:engine)");
    return runDisplay(std::move(config), o);
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return 1;
  }
}
