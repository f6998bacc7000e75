// sw-compositor under mpirun, with this test as the display side. Oracles:
//  - distributed equals serial: every rank count (1-4), partition mode, codec and encoding
//    place gives the single-process renderer's intermediate and screen images bit for bit,
//    and the screen image equals `sw-render --out-float` (the command users run) bit for bit;
//  - K groups serve K clients at once, each its own view, each equal to its serial image;
//  - the job ends when the display disconnects, and a killed compositor gives the display a
//    clear error within the timeout, not a hang;
//  - the same with `--mca btl tcp,self`, so nothing depends on shared memory.
// The volume is a file streamed from disk (an NRRD written here), not a synthetic name.
// Every image compared has content (hasContent below), so two blank images cannot agree.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <thread>

#include "compositor/frame_renderer.h"
#include "compositor/screen_warp.h"
#include "compositor/shear_warp_renderer.h"
#include "core/error.h"
#include "core/image_io.h"
#include "net/compositor_client.h"
#include "net/frame_compare.h"
#include "net/local_launch.h"
#include "net/session_token.h"
#include "test_support.h"
#include "volume/formats.h"
#include "volume/transfer_function.h"
#include "volume/volume_loader.h"

namespace sw::net {
namespace {

namespace swc = sw::compositor;

constexpr const char* kTf = test::kSessionTf;
constexpr int kSize = 96;
constexpr int kTimeoutMs = 60000;

using test::orbitCamera;
using test::sameBits;

// An image "has content" when some pixel's alpha exceeds kContentAlpha. The engine's metal
// has alpha 0.3 per voxel in kTf and its shafts 0.9, so a ray that crosses the part at all
// reaches about 0.3 or more; the largest screen alpha of every view here measures 0.996 to 1
// (sw-render, 96 x 96), and the intermediate images, which the screen interpolates, hold at
// least as much. A blank or background-only image has alpha 0 everywhere; 0.25 is far from
// both.
constexpr float kContentAlpha = 0.25f;

float maxAlpha(const Image& image) {
  float largest = 0.0f;
  for (const glm::vec4& p : image.pixels()) largest = std::max(largest, p.a);
  return largest;
}

// Over all the parts of a view: a split view's parts may be empty one by one.
float maxAlpha(const std::vector<swc::IntermediateImage>& images) {
  float largest = 0.0f;
  for (const swc::IntermediateImage& image : images)
    for (int y = 0; y < image.height(); ++y)
      for (int x = 0; x < image.width(); ++x) largest = std::max(largest, image.alpha(x, y));
  return largest;
}

::testing::AssertionResult hasContent(const std::vector<swc::IntermediateImage>& images,
                                      const Image* screen = nullptr) {
  const float intermediate = maxAlpha(images);
  const float onScreen = screen != nullptr ? maxAlpha(*screen) : kContentAlpha + 1.0f;
  if (intermediate > kContentAlpha && onScreen > kContentAlpha)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "an empty image: largest alpha " << intermediate << " in the intermediate images"
         << (screen != nullptr ? ", " + std::to_string(onScreen) + " on the screen" : "")
         << " (kContentAlpha " << kContentAlpha << ")";
}

// A test's own volume file, its serial renderer, and a listener for the compositors.
class Session : public testing::Test {
 protected:
  void SetUp() override {
    mPath = mScratch.file("engine.nrrd");
    volume::writeNrrd(volume::loadVolume("synthetic:engine:64x64x28", {}), mPath, {});
    mVolume = volume::loadVolume(mPath, {});
  }

  std::unique_ptr<MpiJob> launch(int ranks, const std::vector<int>& ports,
                                 const std::vector<std::string>& mca = {}) {
    std::string endpoints;
    for (int port : ports)
      endpoints +=
          (endpoints.empty() ? "" : ",") + std::string("127.0.0.1:") + std::to_string(port);
    std::vector<std::string> mpirun{"-np", std::to_string(ranks)};
    mpirun.insert(mpirun.end(), mca.begin(), mca.end());
    return std::make_unique<MpiJob>(mpirun, SW_COMPOSITOR_PATH,
                                    std::vector<std::string>{"--connect", endpoints}, mToken.text(),
                                    mScratch.file("mpirun.log"));
  }

  swc::FrameResult serial(const CameraSpec& camera, swc::FrameBuffers& buffers) {
    swc::ShearWarpRenderer renderer(mVolume, volume::TransferFunction::parse(kTf));
    swc::FrameSettings settings;
    settings.width = settings.height = kSize;
    return swc::renderFrame(renderer, camera, settings, buffers);
  }

  // Requests `camera` and checks the decoded and warped images against the serial renderer.
  void expectSerialFrame(CompositorConnection& link, uint64_t id, const CameraSpec& camera,
                         const std::string& what) {
    swc::FrameBuffers expected;
    serial(camera, expected);
    // Bit equality below carries this over to the received images.
    EXPECT_TRUE(hasContent(expected.intermediate, &expected.screen)) << what;
    ASSERT_TRUE(link.requestFrame({id, swc::viewSpecOf(camera, kSize, kSize), {}}))
        << link.lastError();
    ReceivedFrame frame;
    ASSERT_EQ(link.receiveFrame(frame, kTimeoutMs), FrameStatus::kOk) << link.lastError();
    ASSERT_TRUE(frame.error.empty()) << frame.error;
    ASSERT_EQ(frame.images.size(), expected.intermediate.size()) << what;
    for (size_t p = 0; p < frame.images.size(); ++p)
      EXPECT_TRUE(sameBits(frame.images[p], expected.intermediate[p])) << what << " part " << p;
    EXPECT_TRUE(
        sameBits(swc::warpPlanToScreen(frame.plan, frame.images, kSize, kSize, glm::dvec3(0.0)),
                 expected.screen))
        << what;
  }

  test::ScratchDir mScratch;
  SessionToken mToken = SessionToken::generate();
  std::string mPath;
  volume::Volume mVolume;
};

// The port a `sw-compositor --listen 0` group printed in its log (0 after 30 s without it).
int listeningPort(const MpiJob& job) {
  for (int attempt = 0; attempt < 300; ++attempt) {
    const std::string log = job.log();
    const size_t at = log.find("listening on 127.0.0.1:");
    if (at != std::string::npos) return std::atoi(log.c_str() + at + 23);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return 0;
}

class RankCount : public Session, public testing::WithParamInterface<int> {};

TEST_P(RankCount, EveryPartitionCodecAndEncoderReproducesTheSerialImage) {
  const int ranks = GetParam();
  TcpListener listener(0);
  const auto job = launch(ranks, {listener.port()});
  ConnectionOptions options;
  options.handshakeTimeoutMs = kTimeoutMs;
  CompositorConnection link = CompositorConnection::accept(listener, mToken, options);
  EXPECT_EQ(link.group().groupSize, ranks);
  const VolumeReady ready = link.uploadVolume(mPath, {});
  EXPECT_EQ(ready.dims, mVolume.dims());
  uint64_t id = 0;
  for (Codec codec :
       {Codec::kRaw, Codec::kRleImage, Codec::kRleWindow, Codec::kLz4Window, Codec::kZstdWindow}) {
    for (swc::PartitionMode partition : {swc::PartitionMode::kEqual, swc::PartitionMode::kCost}) {
      for (bool onRanks : {false, true}) {
        RenderParameters p;
        p.transferFunction = kTf;
        p.codec = codec;
        p.partition = partition;
        p.encodeOnRanks = onRanks;
        link.setParameters(p);
        const std::string what =
            std::string(codecName(codec)) + " " + swc::partitionModeName(partition) +
            (onRanks ? " on ranks" : " on root") + ", " + std::to_string(ranks) + " ranks";
        expectSerialFrame(link, ++id, orbitCamera(30.0), what);
        expectSerialFrame(link, ++id, orbitCamera(75.0), what);       // cost partition from here
        expectSerialFrame(link, ++id, orbitCamera(20.0, 0.2), what);  // eye inside: split view
      }
    }
  }
  // The command users run renders the same picture: sw-render's float output, bit for bit.
  const CameraSpec camera = orbitCamera(30.0);
  const std::string pfm = mScratch.file("sw-render.pfm");
  const test::CommandResult r = test::runCommand(
      std::string(SW_TOOLS_DIR) + "/sw-render/sw-render --volume " + mPath + " --tf " + kTf +
      " --eye " + std::to_string(camera.eye.x) + "," + std::to_string(camera.eye.y) + "," +
      std::to_string(camera.eye.z) + " --size 96x96 --out " + mScratch.file("sw-render.png") +
      " --out-float " + pfm);
  ASSERT_EQ(r.status, 0) << r.output;
  CameraSpec printed = camera;  // the eye as the command line carried it
  printed.eye = {std::stod(std::to_string(camera.eye.x)), std::stod(std::to_string(camera.eye.y)),
                 std::stod(std::to_string(camera.eye.z))};
  RenderParameters p;
  p.transferFunction = kTf;
  link.setParameters(p);
  ASSERT_TRUE(link.requestFrame({++id, swc::viewSpecOf(printed, kSize, kSize), {}}));
  ReceivedFrame frame;
  ASSERT_EQ(link.receiveFrame(frame, kTimeoutMs), FrameStatus::kOk) << link.lastError();
  const Image warped =
      swc::warpPlanToScreen(frame.plan, frame.images, kSize, kSize, glm::dvec3(0.0));
  EXPECT_TRUE(hasContent(frame.images, &warped));
  const std::vector<uint8_t> bytes = test::readBytes(pfm);
  const std::string head = "PF\n96 96\n-1.0\n";
  ASSERT_EQ(bytes.size(), head.size() + 96u * 96u * 12u);
  int differing = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      for (int c = 0; c < 3; ++c) {
        float v;
        std::memcpy(&v,
                    bytes.data() + head.size() +
                        ((static_cast<size_t>(kSize - 1 - y) * kSize + static_cast<size_t>(x)) * 3 +
                         static_cast<size_t>(c)) *
                            4,
                    4);
        differing += std::memcmp(&v, &warped.at(x, y)[c], 4) != 0 ? 1 : 0;
      }
  EXPECT_EQ(differing, 0);
  link.close();
  const std::optional<int> status = job->wait(kTimeoutMs);
  ASSERT_TRUE(status.has_value()) << "the compositors did not exit after bye\n" << job->log();
  EXPECT_EQ(*status, 0) << job->log();
}

INSTANTIATE_TEST_SUITE_P(Ranks, RankCount, testing::Values(1, 2, 3, 4));

TEST_F(Session, KGroupsServeKClientsAtOnceEachWithItsOwnView) {
  // 4 ranks, 3 endpoints: groups of 2, 1 and 1 ranks.
  std::vector<std::unique_ptr<TcpListener>> listeners;
  std::vector<int> ports;
  for (int g = 0; g < 3; ++g) {
    listeners.push_back(std::make_unique<TcpListener>(0));
    ports.push_back(listeners.back()->port());
  }
  const auto job = launch(4, ports);
  std::vector<std::thread> pipes;
  std::vector<std::string> failures(3);
  for (int g = 0; g < 3; ++g) {
    pipes.emplace_back([&, g] {
      ConnectionOptions options;
      options.handshakeTimeoutMs = kTimeoutMs;
      CompositorConnection link =
          CompositorConnection::accept(*listeners[static_cast<size_t>(g)], mToken, options);
      if (link.group().groupIndex != g) failures[static_cast<size_t>(g)] += "wrong group index; ";
      if (link.group().groupSize != (g == 0 ? 2 : 1))
        failures[static_cast<size_t>(g)] += "wrong group size; ";
      link.uploadVolume(mPath, {});
      RenderParameters p;
      p.transferFunction = kTf;
      link.setParameters(p);
      for (int f = 0; f < 3; ++f) {
        const CameraSpec camera = orbitCamera(40.0 * g + 15.0 * f);
        swc::FrameBuffers expected;
        swc::ShearWarpRenderer renderer(mVolume, volume::TransferFunction::parse(kTf));
        swc::FrameSettings settings;
        settings.width = settings.height = kSize;
        swc::renderFrame(renderer, camera, settings, expected);
        if (!hasContent(expected.intermediate, &expected.screen))
          failures[static_cast<size_t>(g)] += "frame " + std::to_string(f) + " is empty; ";
        ReceivedFrame frame;
        if (!link.requestFrame(
                {static_cast<uint64_t>(f), swc::viewSpecOf(camera, kSize, kSize), {}}) ||
            link.receiveFrame(frame, kTimeoutMs) != FrameStatus::kOk) {
          failures[static_cast<size_t>(g)] += "frame failed: " + link.lastError();
          return;
        }
        for (size_t part = 0; part < frame.images.size(); ++part)
          if (!sameBits(frame.images[part], expected.intermediate[part]))
            failures[static_cast<size_t>(g)] += "frame " + std::to_string(f) + " differs; ";
      }
    });
  }
  for (std::thread& t : pipes) t.join();
  for (int g = 0; g < 3; ++g) EXPECT_EQ(failures[static_cast<size_t>(g)], "") << "group " << g;
  const std::optional<int> status = job->wait(kTimeoutMs);
  ASSERT_TRUE(status.has_value()) << job->log();
  EXPECT_EQ(*status, 0) << job->log();
}

TEST_F(Session, WithTcpOnlyTransportThreeRanksStillMatchAndPipeliningKeepsOrder) {
  TcpListener listener(0);
  const auto job = launch(3, {listener.port()}, {"--mca", "btl", "tcp,self"});
  ConnectionOptions options;
  options.handshakeTimeoutMs = kTimeoutMs;
  CompositorConnection link = CompositorConnection::accept(listener, mToken, options);
  link.uploadVolume(mPath, {});
  RenderParameters p;
  p.transferFunction = kTf;
  p.partition = swc::PartitionMode::kCost;
  p.pipelineDepth = 3;
  link.setParameters(p);
  // Three requests before the first reply is read; replies must come back in order and
  // each equal to its own view's serial image.
  std::vector<CameraSpec> cameras;
  for (int f = 0; f < 9; ++f) cameras.push_back(orbitCamera(10.0 * f));
  size_t sent = 0, received = 0;
  while (received < cameras.size()) {
    while (sent < cameras.size() && link.outstanding() < 3) {
      ASSERT_TRUE(link.requestFrame({sent, swc::viewSpecOf(cameras[sent], kSize, kSize), {}}))
          << link.lastError();
      ++sent;
    }
    ReceivedFrame frame;
    ASSERT_EQ(link.receiveFrame(frame, kTimeoutMs), FrameStatus::kOk) << link.lastError();
    EXPECT_EQ(frame.frameId, received);
    swc::FrameBuffers expected;
    serial(cameras[received], expected);
    EXPECT_TRUE(hasContent(expected.intermediate, &expected.screen)) << "frame " << received;
    for (size_t part = 0; part < frame.images.size(); ++part)
      EXPECT_TRUE(sameBits(frame.images[part], expected.intermediate[part]))
          << "frame " << received;
    ++received;
  }
  link.close();
  const std::optional<int> status = job->wait(kTimeoutMs);
  ASSERT_TRUE(status.has_value()) << job->log();
  EXPECT_EQ(*status, 0) << job->log();
}

// Jobs started together each get their own Open MPI session folder (mpiruns sharing
// /tmp/ompi.HOST.UID failed "mkdir ... File exists" in CI), made private and gone once the
// job ends. The job's program prints the folder mpirun hands its ranks.
TEST_F(Session, EachJobHasItsOwnSessionFolderRemovedAtItsEnd) {
  std::vector<std::string> folders;
  {
    std::vector<std::unique_ptr<MpiJob>> jobs;
    for (int j = 0; j < 2; ++j)
      jobs.push_back(std::make_unique<MpiJob>(
          std::vector<std::string>{"-np", "1"}, "/bin/sh",
          std::vector<std::string>{"-c", "echo \"folder=$OMPI_MCA_orte_tmpdir_base\""},
          mToken.text(), mScratch.file("job" + std::to_string(j) + ".log")));
    for (auto& job : jobs) {
      ASSERT_EQ(job->wait(kTimeoutMs), std::optional<int>(0)) << job->log();
      const std::string log = job->log();
      const size_t at = log.find("folder=");
      ASSERT_NE(at, std::string::npos) << log;
      folders.push_back(log.substr(at + 7, log.find('\n', at) - at - 7));
      struct stat st {};
      ASSERT_EQ(::stat(folders.back().c_str(), &st), 0) << folders.back();
      EXPECT_TRUE(S_ISDIR(st.st_mode));
      EXPECT_EQ(st.st_mode & 0777, 0700u) << folders.back();
    }
  }
  ASSERT_EQ(folders.size(), 2u);
  EXPECT_NE(folders[0], folders[1]);
  for (const std::string& folder : folders) {
    EXPECT_NE(folder.find("/sw-mpirun-"), std::string::npos) << folder;
    struct stat st {};
    EXPECT_NE(::stat(folder.c_str(), &st), 0) << folder << " is still there";
  }
}

TEST_F(Session, TheDisplayCanDialCompositorsThatListen) {
  // sw-compositor --listen 0: the root binds a free loopback port and prints it.
  MpiJob job({"-np", "2"}, SW_COMPOSITOR_PATH, {"--listen", "0"}, mToken.text(),
             mScratch.file("listen.log"));
  const int port = listeningPort(job);
  ASSERT_GT(port, 0) << job.log();
  CompositorConnection link = CompositorConnection::connect({"127.0.0.1", port}, mToken);
  link.uploadVolume(mPath, {});
  RenderParameters p;
  p.transferFunction = kTf;
  link.setParameters(p);
  expectSerialFrame(link, 1, orbitCamera(50.0), "listening group");
  link.close();
  const std::optional<int> status = job.wait(kTimeoutMs);
  ASSERT_TRUE(status.has_value()) << job.log();
  EXPECT_EQ(*status, 0) << job.log();
}

TEST_F(Session, AWrongTokenIsRefusedByAListeningGroup) {
  MpiJob job({"-np", "1"}, SW_COMPOSITOR_PATH, {"--listen", "0"}, mToken.text(),
             mScratch.file("listen.log"));
  const int port = listeningPort(job);
  ASSERT_GT(port, 0) << job.log();
  try {
    CompositorConnection::connect({"127.0.0.1", port}, SessionToken::generate());
    ADD_FAILURE() << "a wrong token was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("wrong session token"), std::string::npos) << e.what();
  }
  // The group keeps waiting for the right display; this one ends the session.
  CompositorConnection link = CompositorConnection::connect({"127.0.0.1", port}, mToken);
  link.close();
  const std::optional<int> status = job.wait(kTimeoutMs);
  ASSERT_TRUE(status.has_value()) << job.log();
  EXPECT_EQ(*status, 0) << job.log();
}

TEST_F(Session, CompositorsExitWhenTheDisplayDisconnects) {
  TcpListener listener(0);
  const auto job = launch(2, {listener.port()});
  {
    ConnectionOptions options;
    options.handshakeTimeoutMs = kTimeoutMs;
    CompositorConnection link = CompositorConnection::accept(listener, mToken, options);
    link.uploadVolume("synthetic:sphere:16x16x16", {});
    // Leaves scope: the socket closes (bye first); a display that crashes just closes it.
  }
  const std::optional<int> status = job->wait(kTimeoutMs);
  ASSERT_TRUE(status.has_value()) << "still running after the display left\n" << job->log();
  EXPECT_EQ(*status, 0) << job->log();
}

TEST_F(Session, AKilledCompositorGivesTheDisplayAClearErrorNotAHang) {
  TcpListener listener(0);
  const auto job = launch(3, {listener.port()});
  ConnectionOptions options;
  options.handshakeTimeoutMs = kTimeoutMs;
  CompositorConnection link = CompositorConnection::accept(listener, mToken, options);
  link.uploadVolume(mPath, {});
  RenderParameters p;
  p.transferFunction = kTf;
  link.setParameters(p);
  expectSerialFrame(link, 1, orbitCamera(10.0), "before the kill");
  const std::optional<pid_t> victim = job->rankPid(2);
  ASSERT_TRUE(victim.has_value()) << "no process of world rank 2 found";
  ASSERT_EQ(::kill(*victim, SIGKILL), 0);
  // Open MPI ends the whole job when one process dies: the root's socket closes and the
  // display sees the loss, within the timeout.
  FrameStatus status = FrameStatus::kOk;
  ReceivedFrame frame;
  for (uint64_t id = 2; id < 50 && status == FrameStatus::kOk; ++id) {
    if (!link.requestFrame({id, swc::viewSpecOf(orbitCamera(10.0), kSize, kSize), {}})) {
      status = FrameStatus::kLost;
      break;
    }
    status = link.receiveFrame(frame, 20000);
  }
  EXPECT_EQ(status, FrameStatus::kLost);
  EXPECT_FALSE(link.lastError().empty());
  const std::optional<int> exit = job->wait(kTimeoutMs);
  ASSERT_TRUE(exit.has_value()) << job->log();
  EXPECT_NE(*exit, 0);
}

}  // namespace
}  // namespace sw::net
