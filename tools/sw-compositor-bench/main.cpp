// sw-compositor-bench: the parallel compositor on the paper's benchmark (Schulze & Lang,
// section 5: the volume seen from 90 views 2 degrees apart, 1024x1024 intermediate image),
// for each rank count and partition mode, through the real path: this program is the
// display side, it starts `mpirun -np N sw-compositor` on this machine (or waits for one
// started elsewhere, --listen), uploads the volume and requests every frame over TCP.
// Prints median per-stage milliseconds (composite, wait, gather, encode, transfer, decode,
// warp), the compositing speed-up over one rank and the imbalance of the slowest rank's
// compositing over the mean (the paper's Fig. 9 metric) for equal and cost partitions.
// Every rank count's group is started at once and the frames are interleaved (frame f for
// 1 rank, then for 2, ...): this machine's speed drifts by tens of percent over minutes
// (shared host), and interleaving puts the same drift into every column, so the speed-ups
// are ratios of times measured side by side. Idle groups sleep (no busy-polling), so they
// do not slow the one at work.
// A benchmark, not a test: it checks nothing unless --check is given, and never fails on a
// number. --check compares every frame with the single-process renderer bit for bit.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "bench_support.h"
#include "cli_support.h"
#include "common/flag_grammar.h"
#include "common/render_flags.h"
#include "common/volume_flags.h"
#include "compositor/frame_renderer.h"
#include "compositor/screen_warp.h"
#include "compositor/shear_warp_renderer.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/parse.h"
#include "core/stopwatch.h"
#include "net/compositor_client.h"
#include "net/local_launch.h"
#include "net/session_token.h"
#include "volume/volume_description.h"
#include "volume/volume_loader.h"

namespace {

namespace swc = sw::compositor;
namespace swn = sw::net;

struct Settings {
  sw::tools::VolumeChoices volume;
  sw::tools::RenderChoices render;  // tf, quality, codec and format
  std::vector<int> ranks{1, 2, 3, 4};
  std::vector<std::string> partitions{"equal", "cost"};
  int frames = 90;
  double stepDeg = 2.0;
  double distance = 2.8;
  double fovyDeg = 30.0;
  int size = 512;
  bool encodeOnRanks = true;
  int pipeline = 1;
  std::string mca;
  int listenPort = -1;  // >= 0: wait for an external mpirun instead of starting one
  std::string listenAddress = "127.0.0.1";
  bool check = false;
  std::string outDir;
  std::string json;
};

using sw::tools::median;

sw::CameraSpec rotationCamera(const Settings& s, int frame) {
  return sw::tools::rotationCamera(frame, s.stepDeg, s.distance, s.fovyDeg);
}

struct Series {
  std::vector<double> compositeMax, compositeMean, imbalance, wait, gather, encode, group, transfer,
      decode, warp, frame, bytes, intermediate;
  double sumMax = 0.0, sumMean = 0.0;
  int mismatches = 0;
};

nlohmann::json summary(const Series& s) {
  return {{"composite_max_ms", median(s.compositeMax)},
          {"composite_mean_ms", median(s.compositeMean)},
          {"imbalance_median", median(s.imbalance)},
          {"imbalance_max",
           s.imbalance.empty() ? 0.0 : *std::max_element(s.imbalance.begin(), s.imbalance.end())},
          {"imbalance_run", s.sumMean > 0.0 ? s.sumMax / s.sumMean : 1.0},
          {"wait_ms", median(s.wait)},
          {"gather_ms", median(s.gather)},
          {"encode_ms", median(s.encode)},
          {"group_ms", median(s.group)},
          {"transfer_ms", median(s.transfer)},
          {"decode_ms", median(s.decode)},
          {"warp_ms", median(s.warp)},
          {"frame_ms", median(s.frame)},
          {"reply_bytes", median(s.bytes)},
          {"intermediate_pixels", median(s.intermediate)},
          {"mismatched_frames", s.mismatches}};
}

struct Group {
  std::unique_ptr<swn::MpiJob> job;  // none when started by hand (--listen)
  std::unique_ptr<swn::CompositorConnection> link;
  int ranks = 0;
  Series series;
  swn::ReceivedFrame frame;
};

void setParameters(Group& g, const Settings& s, swc::PartitionMode partition) {
  swn::RenderParameters p = s.render.renderParameters();
  p.partition = partition;
  p.encodeOnRanks = s.encodeOnRanks;
  p.pipelineDepth = s.pipeline;
  g.link->setParameters(p);
  g.series = Series{};
}

// Adds one received frame's stages to the group's series.
void record(Group& g, double warpMs) {
  const swn::ReceivedFrame& frame = g.frame;
  double maxMs = 0.0, sumMs = 0.0, waitMs = 0.0, encodeMs = frame.rootEncodeMs;
  for (const swc::RankReport& r : frame.reports) {
    maxMs = std::max(maxMs, r.compositeMs);
    sumMs += r.compositeMs;
    waitMs = std::max(waitMs, r.waitMs);
    encodeMs = std::max(encodeMs, r.encodeMs);
  }
  const double meanMs = sumMs / static_cast<double>(frame.reports.size());
  Series& series = g.series;
  series.compositeMax.push_back(maxMs);
  series.compositeMean.push_back(meanMs);
  series.imbalance.push_back(meanMs > 0.0 ? maxMs / meanMs : 1.0);
  series.sumMax += maxMs;
  series.sumMean += meanMs;
  series.wait.push_back(waitMs);
  series.gather.push_back(frame.reports[0].gatherMs);
  series.encode.push_back(encodeMs);
  series.group.push_back(frame.groupMs);
  // Request and reply on the wire and the root's serialisation: what the round trip holds
  // beyond the group's own time (meaningful without pipelining).
  series.transfer.push_back(std::max(0.0, frame.roundTripMs - frame.groupMs));
  series.decode.push_back(frame.decodeMs);
  series.warp.push_back(warpMs);
  series.frame.push_back(frame.roundTripMs + frame.decodeMs + warpMs);
  series.bytes.push_back(static_cast<double>(frame.bytes));
  double pixels = 0.0;
  for (const swc::IntermediateImage& image : frame.images)
    pixels += static_cast<double>(image.width()) * image.height();
  series.intermediate.push_back(pixels);
}

// The rotation with one partition mode, frames interleaved across the groups. Frame 0 is a
// warm-up (the first axis's classification, first touch of the buffers) and not recorded.
void runRotation(std::vector<Group>& groups, const Settings& s,
                 const sw::volume::Volume* serialVolume, const std::string& partition) {
  std::unique_ptr<swc::ShearWarpRenderer> serial;
  swc::FrameBuffers serialBuffers;
  if (serialVolume)
    serial = std::make_unique<swc::ShearWarpRenderer>(*serialVolume, s.render.transferFunction);
  sw::Image screen(s.size, s.size);
  const int total = s.frames + 1;
  std::vector<int> sent(groups.size(), 0);
  for (int step = 0; step < total; ++step) {
    for (size_t gi = 0; gi < groups.size(); ++gi) {
      Group& g = groups[gi];
      // Keep `pipeline` requests in flight per group.
      while (sent[gi] < total && g.link->outstanding() < static_cast<size_t>(s.pipeline)) {
        const int f = std::max(0, sent[gi] - 1);
        if (!g.link->requestFrame({static_cast<uint64_t>(sent[gi]),
                                   swc::viewSpecOf(rotationCamera(s, f), s.size, s.size),
                                   {}}))
          sw::fail("frame " + std::to_string(sent[gi]), g.link->lastError());
        ++sent[gi];
      }
      if (g.link->receiveFrame(g.frame, 120000) != swn::FrameStatus::kOk)
        sw::fail("frame " + std::to_string(step), g.link->lastError());
      if (!g.frame.error.empty()) sw::fail("frame " + std::to_string(step), g.frame.error);
      const sw::Stopwatch warpClock;
      swc::warpPlanToScreen(g.frame.plan, g.frame.images, glm::dvec3(0.0), screen);
      const double warpMs = warpClock.elapsedMs();
      const int f = std::max(0, step - 1);
      if (step > 0) record(g, warpMs);
      if (serial) {
        swc::FrameSettings fs;
        fs.width = fs.height = s.size;
        fs.quality = s.render.quality;
        swc::renderFrame(*serial, rotationCamera(s, f), fs, serialBuffers);
        bool same = serialBuffers.intermediate.size() == g.frame.images.size();
        for (size_t i = 0; same && i < g.frame.images.size(); ++i)
          same = g.frame.images[i].layout() == serialBuffers.intermediate[i].layout() &&
                 g.frame.images[i].samples().size() ==
                     serialBuffers.intermediate[i].samples().size() &&
                 std::memcmp(g.frame.images[i].samples().data(),
                             serialBuffers.intermediate[i].samples().data(),
                             g.frame.images[i].samples().size() * sizeof(float)) == 0;
        if (!same) ++g.series.mismatches;
      }
      if (!s.outDir.empty() && step > 0)
        sw::writePng(screen, s.outDir + "/r" + std::to_string(g.ranks) + "-" + partition +
                                 "-frame" + std::to_string(f) + ".png");
    }
  }
}

void printRow(const std::string& label, const Series& s) {
  std::printf("%-16s %8.2f %8.2f %6.3f %7.2f %7.2f %7.2f %8.2f %7.2f %7.2f %8.2f %9.0f\n",
              label.c_str(), median(s.compositeMax), median(s.compositeMean), median(s.imbalance),
              median(s.wait), median(s.gather), median(s.encode), median(s.transfer),
              median(s.decode), median(s.warp), median(s.frame), median(s.bytes) / 1024.0);
}

// Parsed and checked settings; nullopt with `exit` set after --help or a bad flag.
std::optional<Settings> parseSettings(int argc, char** argv, int& exit) {
  CLI::App app{"sw-compositor-bench: per-stage times of the MPI compositor on the paper's path"};
  Settings s;
  sw::tools::VolumeFlags volumeFlags;
  // Quality 4: a ~1024^2 intermediate image for the engine's 256^3-class volumes.
  sw::tools::RenderFlags renderFlags({.quality = 4.0});
  volumeFlags.add(app, "synthetic:engine", false);
  renderFlags.addTransferFunction(app);
  renderFlags.addQuality(app);
  renderFlags.addCodec(app);
  std::string encode = "ranks";
  app.add_option("--ranks", s.ranks, "rank counts to run (default 1,2,3,4)")->delimiter(',');
  app.add_option("--partition", s.partitions, "equal and/or cost (default both)")->delimiter(',');
  app.add_option("--frames", s.frames, "frames of the rotation (default 90)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--step", s.stepDeg, "degrees between frames (default 2)");
  app.add_option("--size", s.size, "screen pixels, square (default 512)")
      ->check(CLI::Range(1, 16384));
  app.add_option("--encode", encode,
                 "ranks: each rank encodes its section (default); root: the root encodes");
  app.add_option("--pipeline", s.pipeline, "frame requests in flight (default 1)")
      ->check(CLI::Range(1, 8));
  app.add_option("--mca", s.mca, "extra mpirun MCA pair, e.g. 'btl tcp,self'");
  app.add_option("--listen", s.listenPort,
                 "wait on this port for `mpirun ... sw-compositor --connect` started by hand");
  app.add_option("--listen-address", s.listenAddress,
                 "with --listen: the address to bind (default 127.0.0.1; 0.0.0.0 for a cluster)");
  app.add_flag("--check", s.check, "compare every frame with the single-process renderer");
  app.add_option("--out-dir", s.outDir, "write every warped frame as PNG here");
  app.add_option("--json", s.json, "write the results as JSON");
  if (const std::optional<int> status =
          sw::tools::parseOrExit(app, argc, argv, "sw-compositor-bench")) {
    exit = *status;
    return std::nullopt;
  }
  s.volume = volumeFlags.resolve();
  s.render = renderFlags.resolve();
  s.encodeOnRanks = sw::tools::oneOf(encode, "--encode", {"ranks", "root"}) == 0;
  for (const std::string& p : s.partitions) sw::tools::parsePartition(p, "--partition");
  if (!s.mca.empty() && sw::split(s.mca, ' ').size() != 2)
    sw::fail("--mca", "expected 'NAME VALUE', got '" + s.mca + "'");
  return s;
}

void printHeader(const Settings& s) {
  const sw::volume::VolumeDescription description =
      sw::volume::describeVolume(s.volume.spec, s.volume.load);
  std::printf(
      "volume %s %s, %d frames of %.1f deg, %dx%d screen, q %.2f, codec %s %s, encode on %s, "
      "pipeline %d\n",
      s.volume.spec.c_str(), sw::volume::dimsText(description.dims).c_str(), s.frames, s.stepDeg,
      s.size, s.size, s.render.quality, swn::codecName(s.render.codec),
      swn::pixelFormatName(s.render.pixelFormat), s.encodeOnRanks ? "ranks" : "root", s.pipeline);
  std::printf("%-16s %8s %8s %6s %7s %7s %7s %8s %7s %7s %8s %9s\n", "ranks/partition", "comp.max",
              "comp.avg", "imbal", "wait", "gather", "encode", "transfer", "decode", "warp",
              "frame", "KiB");
}

// One group per rank count, each started here through mpirun, or one group started by hand
// (--listen). The groups' logs and the token file of the printed command go in `folder`, a
// private directory (net/session_token.h), so no other user can read or redirect them;
// `tokenFile` is the token file's path.
std::vector<Group> startGroups(const Settings& s, const swn::SessionToken& token,
                               std::vector<std::unique_ptr<swn::TcpListener>>& listeners,
                               swn::PrivateDir& folder, std::string& tokenFile) {
  std::vector<Group> groups;
  const std::vector<int> rankCounts = s.listenPort >= 0 ? std::vector<int>{0} : s.ranks;
  for (int ranks : rankCounts) {
    listeners.push_back(
        std::make_unique<swn::TcpListener>(std::max(0, s.listenPort), s.listenAddress));
    Group g;
    g.ranks = ranks;
    if (s.listenPort < 0) {
      std::vector<std::string> mpirun{"-np", std::to_string(ranks)};
      if (!s.mca.empty()) {
        const std::vector<std::string_view> pair = sw::split(s.mca, ' ');
        mpirun.insert(mpirun.end(), {"--mca", std::string(pair[0]), std::string(pair[1])});
      }
      const std::string log =
          folder.createFile("compositors-" + std::to_string(ranks) + "-ranks.log");
      g.job = std::make_unique<swn::MpiJob>(
          mpirun, swn::compositorProgram(),
          std::vector<std::string>{"--connect",
                                   "127.0.0.1:" + std::to_string(listeners.back()->port())},
          token.text(), log);
    } else {
      tokenFile = token.writeFile(folder);
      std::printf(
          "waiting on port %d; in another terminal run:\n  SW_SESSION_TOKEN_FILE=%s mpirun -np N "
          "-x SW_SESSION_TOKEN_FILE sw-compositor --connect HOST:%d\n",
          listeners.back()->port(), tokenFile.c_str(), listeners.back()->port());
      std::fflush(stdout);
    }
    groups.push_back(std::move(g));
  }
  return groups;
}

void connectGroups(std::vector<Group>& groups, const Settings& s, const swn::SessionToken& token,
                   std::vector<std::unique_ptr<swn::TcpListener>>& listeners,
                   swn::PrivateDir& folder, const std::string& tokenFile) {
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    swn::ConnectionOptions options;
    options.handshakeTimeoutMs = s.listenPort >= 0 ? 600000 : 60000;
    groups[gi].link = std::make_unique<swn::CompositorConnection>(
        swn::CompositorConnection::accept(*listeners[gi], token, options));
    groups[gi].ranks = groups[gi].link->group().groupSize;
  }
  // Connected: the token has done its work and leaves no file behind.
  if (!tokenFile.empty()) folder.removeFile(tokenFile);
}

// The rotation with one partition mode on every group; one row per group, printed and added
// to `results` with the speed-ups over the one-rank group.
void runPartition(std::vector<Group>& groups, const Settings& s,
                  const sw::volume::Volume* serialVolume, const std::string& name,
                  const std::vector<double>& uploadMs, nlohmann::json& results) {
  const swc::PartitionMode mode = sw::tools::parsePartition(name, "--partition");
  for (Group& g : groups) setParameters(g, s, mode);
  // The loop's wall time: with one group (--listen, sw-bench paper) its throughput, which is
  // what pipelining changes, where a frame's own stages overlap the next one's (frame_ms is
  // one frame's latency). With several groups their frames interleave.
  const sw::Stopwatch rotationClock;
  runRotation(groups, s, serialVolume, name);
  const double rotationWallMs = rotationClock.elapsedMs();
  std::optional<double> oneRank;
  for (size_t gi = 0; gi < groups.size(); ++gi) {
    const Group& g = groups[gi];
    printRow(std::to_string(g.ranks) + "/" + name, g.series);
    if (s.check)
      std::printf("%-16s %d of %d frames differ from the single-process image\n", "",
                  g.series.mismatches, s.frames + 1);
    nlohmann::json row = summary(g.series);
    row["ranks"] = g.ranks;
    row["partition"] = name;
    row["upload_ms"] = uploadMs[gi];
    row["rotation_wall_ms"] = rotationWallMs;
    row["rotation_fps"] = 1000.0 * (s.frames + 1) / rotationWallMs;
    row["groups"] = groups.size();
    if (g.ranks == 1) oneRank = median(g.series.compositeMax);
    if (oneRank && median(g.series.compositeMax) > 0.0) {
      row["composite_speedup"] = *oneRank / median(g.series.compositeMax);
      // The same over the whole run: total time of the slowest rank, frame by frame.
      double one = 0.0;
      for (const nlohmann::json& r : results)
        if (r["ranks"] == 1 && r["partition"] == name) one = r["composite_total_ms"].get<double>();
      if (g.ranks == 1) one = g.series.sumMax;
      row["composite_speedup_run"] = g.series.sumMax > 0.0 ? one / g.series.sumMax : 0.0;
    }
    row["composite_total_ms"] = g.series.sumMax;
    results.push_back(row);
  }
}

void printSpeedups(const nlohmann::json& results) {
  std::printf("\n");
  for (const nlohmann::json& row : results)
    if (row.contains("composite_speedup"))
      std::printf(
          "%d ranks %-5s composite speed-up over 1 rank %.2fx median (%.2fx over the run), "
          "imbalance median %.3f (run %.3f, worst frame %.3f)\n",
          row["ranks"].get<int>(), row["partition"].get<std::string>().c_str(),
          row["composite_speedup"].get<double>(), row["composite_speedup_run"].get<double>(),
          row["imbalance_median"].get<double>(), row["imbalance_run"].get<double>(),
          row["imbalance_max"].get<double>());
}

void writeJson(const Settings& s, const nlohmann::json& results) {
  const nlohmann::json out = {{"volume", s.volume.spec},
                              {"frames", s.frames},
                              {"size", s.size},
                              {"quality", s.render.quality},
                              {"codec", swn::codecName(s.render.codec)},
                              {"format", swn::pixelFormatName(s.render.pixelFormat)},
                              {"encode_on_ranks", s.encodeOnRanks},
                              {"pipeline", s.pipeline},
                              {"results", results}};
  sw::writeFileAtomically(s.json,
                          [&](std::FILE* f) { std::fputs((out.dump(2) + "\n").c_str(), f); });
}

int run(const Settings& s) {
  std::optional<sw::volume::Volume> serialVolume;
  if (s.check) serialVolume = sw::volume::loadVolume(s.volume.spec, s.volume.load);
  printHeader(s);
  const swn::SessionToken token = swn::SessionToken::generate();
  std::vector<std::unique_ptr<swn::TcpListener>> listeners;
  // Declared before the groups, so their jobs end before their logs' folder goes.
  swn::PrivateDir folder;
  std::string tokenFile;
  std::vector<Group> groups = startGroups(s, token, listeners, folder, tokenFile);
  connectGroups(groups, s, token, listeners, folder, tokenFile);
  std::vector<double> uploadMs;
  for (Group& g : groups) {
    const sw::Stopwatch uploadClock;
    g.link->uploadVolume(s.volume.spec, s.volume.load);
    uploadMs.push_back(uploadClock.elapsedMs());
  }
  nlohmann::json results = nlohmann::json::array();
  for (const std::string& name : s.partitions)
    runPartition(groups, s, serialVolume ? &*serialVolume : nullptr, name, uploadMs, results);
  for (Group& g : groups) g.link->close();
  for (Group& g : groups)
    if (g.job && !g.job->wait(30000))
      std::fprintf(stderr, "a compositor job did not exit; killed\n");
  printSpeedups(results);
  if (!s.json.empty()) writeJson(s, results);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    int exit = 0;
    const std::optional<Settings> settings = parseSettings(argc, argv, exit);
    if (!settings) return exit;
    return run(*settings);
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-compositor-bench: %s\n", e.what());
    return 1;
  }
}
