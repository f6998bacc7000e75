// Bad peers. A compositor group fed malformed, oversized, truncated or out-of-order messages
// must log the reason, send an error message, close the connection and return 1 on every
// rank: no crash, no hang (each test ends within the group's 2 s message timeout), no
// allocation beyond a message's limit. Oracle: the error message the group sends and every
// rank's exit status. The handshake refuses a wrong token before reading anything else.

#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cstdio>

#include "core/error.h"
#include "local_session.h"
#include "net/framing.h"
#include "net/wire.h"
#include "test_support.h"

namespace sw::net {
namespace {

// Sends raw bytes, then expects the group's error message (containing `reason`) and the
// connection closed, and every rank to return 1.
void expectRefused(int ranks, const std::vector<uint8_t>& bytes, const std::string& reason,
                   const std::vector<std::pair<MessageType, std::vector<uint8_t>>>& before = {}) {
  std::FILE* log = std::tmpfile();
  test::LocalSession session(ranks, test::LocalSession::Client::kRawSocket, log);
  TcpSocket& socket = session.raw();
  for (const auto& [type, payload] : before)
    ASSERT_EQ(sendMessage(socket, type, payload, 5000), IoStatus::kOk);
  ASSERT_EQ(socket.sendAll(bytes.data(), bytes.size(), 5000), IoStatus::kOk);
  Message reply;
  ReceiveResult r = receiveMessage(socket, reply, 10000, 10000);
  // A volume upload before the bad message is answered first.
  if (r.ok() && reply.type == MessageType::kVolumeReady)
    r = receiveMessage(socket, reply, 10000, 10000);
  ASSERT_TRUE(r.ok()) << r.reason;
  ASSERT_EQ(reply.type, MessageType::kError);
  EXPECT_NE(decodeError(reply.payload).find(reason), std::string::npos)
      << decodeError(reply.payload);
  Message after;
  EXPECT_EQ(receiveMessage(socket, after, 10000, 10000).status, ReceiveStatus::kClosed);
  for (int s : session.finish()) EXPECT_EQ(s, 1);
  std::fclose(log);
}

std::vector<uint8_t> header(uint32_t magic, uint16_t version, uint16_t type, uint32_t length) {
  WireWriter w;
  w.u32(magic);
  w.u16(version);
  w.u16(type);
  w.u32(length);
  return w.take();
}

std::vector<uint8_t> framed(MessageType type, const std::vector<uint8_t>& payload) {
  std::vector<uint8_t> bytes = header(kMagic, kProtocolVersion, static_cast<uint16_t>(type),
                                      static_cast<uint32_t>(payload.size()));
  bytes.insert(bytes.end(), payload.begin(), payload.end());
  return bytes;
}

const std::vector<std::pair<MessageType, std::vector<uint8_t>>> kUpload = {
    {MessageType::kVolumeBegin, encodeVolumeBegin({true,
                                                   "synthetic:sphere:16x16x16",
                                                   volume::SampleType::kUint8,
                                                   {16, 16, 16},
                                                   glm::dvec3(1.0),
                                                   {},
                                                   0,
                                                   {}})},
    {MessageType::kVolumeEnd, encodeVolumeEnd({0, 0})}};

TEST(ServerRobustness, BadMagicVersionTypeAndLength) {
  for (int ranks : {1, 3}) {
    expectRefused(ranks, header(0x12345678, kProtocolVersion, 9, 0), "bad magic");
    expectRefused(ranks, header(kMagic, kProtocolVersion + 1, 9, 0), "protocol version");
    expectRefused(ranks, header(kMagic, kProtocolVersion, 999, 0), "unknown message type");
    // Announces 2 GiB: refused from the header alone, nothing allocated.
    expectRefused(ranks,
                  header(kMagic, kProtocolVersion, static_cast<uint16_t>(MessageType::kParameters),
                         0x80000000u),
                  "over its limit");
  }
}

TEST(ServerRobustness, TruncatedMessageTimesOutInsteadOfHanging) {
  std::vector<uint8_t> bytes = framed(MessageType::kParameters, encodeParameters({}));
  bytes.resize(bytes.size() - 3);  // the peer stops sending mid-message
  expectRefused(2, bytes, "incomplete");
}

TEST(ServerRobustness, OutOfOrderMessages) {
  FrameRequest request;
  request.view = compositor::viewSpecOf(CameraSpec{}, 32, 32);
  expectRefused(2, framed(MessageType::kFrameRequest, encodeFrameRequest(request)), "no volume");
  expectRefused(2, framed(MessageType::kVolumeChunk, encodeVolumeChunkHeader(0)),
                "no file volume upload");
  expectRefused(2, framed(MessageType::kVolumeEnd, encodeVolumeEnd({0, 0})), "no volume upload");
  expectRefused(2, framed(MessageType::kHello, encodeHello({"x", Role::kDisplay, 0, 1, 1, ""})),
                "unexpected hello");
  expectRefused(2, framed(MessageType::kFrameReply, {}), "unexpected frame reply");
}

TEST(ServerRobustness, BadVolumeUploads) {
  VolumeBegin begin{false, "test.raw", volume::SampleType::kUint8, {4, 4, 4}, glm::dvec3(1.0), {},
                    64,    {}};
  const std::vector<std::pair<MessageType, std::vector<uint8_t>>> started = {
      {MessageType::kVolumeBegin, encodeVolumeBegin(begin)}};
  std::vector<uint8_t> skip = encodeVolumeChunkHeader(8);  // offset must be 0
  skip.resize(skip.size() + 8);
  expectRefused(2, framed(MessageType::kVolumeChunk, skip), "expected 0", started);
  std::vector<uint8_t> tooMuch = encodeVolumeChunkHeader(0);
  tooMuch.resize(tooMuch.size() + 65);
  expectRefused(2, framed(MessageType::kVolumeChunk, tooMuch), "beyond the volume", started);
  expectRefused(2, framed(MessageType::kVolumeEnd, encodeVolumeEnd({64, 0})), "received 0 of 64",
                started);
  VolumeBegin huge = begin;
  huge.dims = {1 << 20, 1 << 20, 1 << 10};
  huge.byteSize = uint64_t{1} << 50;
  expectRefused(2, framed(MessageType::kVolumeBegin, encodeVolumeBegin(huge)), "memory");
  VolumeBegin notSynthetic{
      true, "/etc/passwd", volume::SampleType::kUint8, {1, 1, 1}, glm::dvec3(1.0), {}, 0, {}};
  expectRefused(2, framed(MessageType::kVolumeBegin, encodeVolumeBegin(notSynthetic)),
                "not a synthetic");
}

TEST(ServerRobustness, BadParametersAfterAVolume) {
  RenderParameters badTf;
  badTf.transferFunction = "0:0:0";
  expectRefused(2, framed(MessageType::kParameters, encodeParameters(badTf)), "transfer function",
                kUpload);
  std::vector<uint8_t> trailing = encodeParameters({});
  trailing.push_back(1);
  expectRefused(2, framed(MessageType::kParameters, trailing), "unexpected bytes", kUpload);
}

TEST(ServerRobustness, ABadViewIsAnErrorReplyAndTheSessionGoesOn) {
  test::LocalSession session(2);
  CompositorConnection& link = session.connection();
  link.uploadVolume("synthetic:sphere:16x16x16", {});
  RenderParameters p;
  link.setParameters(p);
  FrameRequest bad;
  bad.frameId = 1;
  bad.view = compositor::viewSpecOf(CameraSpec{}, 32, 32);
  bad.view.clipFromRelative = glm::dmat4(0.0);  // finite but degenerate: no eye
  ASSERT_TRUE(link.requestFrame(bad));
  ReceivedFrame frame;
  ASSERT_EQ(link.receiveFrame(frame, 10000), FrameStatus::kOk);
  EXPECT_FALSE(frame.error.empty());
  FrameRequest good{2, compositor::viewSpecOf(CameraSpec{}, 32, 32), {}};
  ASSERT_TRUE(link.requestFrame(good));
  ASSERT_EQ(link.receiveFrame(frame, 10000), FrameStatus::kOk) << link.lastError();
  EXPECT_TRUE(frame.error.empty()) << frame.error;
  EXPECT_EQ(frame.frameId, 2u);
  for (int s : session.finish()) EXPECT_EQ(s, 0);
}

TEST(ServerRobustness, AnOversizedIntermediateImageIsAnErrorReplyAndTheSessionGoesOn) {
  // A 300x300x8 plate seen along z at quality 16 needs an intermediate image of about
  // 4800x4800 pixels, over the display's limit (kMaxPartPixels, 4096^2): the group must say
  // so in the reply, naming the size and the limit, instead of sending what the display
  // would refuse (which loses the pipe). Quality 1 then renders as usual.
  test::LocalSession session(2);
  CompositorConnection& link = session.connection();
  link.uploadVolume("synthetic:sphere:300x300x8", {});
  RenderParameters p;
  p.quality = 16.0;
  link.setParameters(p);
  FrameRequest request{1, compositor::viewSpecOf(CameraSpec{}, 64, 64), {}};
  ASSERT_TRUE(link.requestFrame(request));
  ReceivedFrame frame;
  ASSERT_EQ(link.receiveFrame(frame, 30000), FrameStatus::kOk) << link.lastError();
  EXPECT_NE(frame.error.find("over the limit of " + std::to_string(kMaxPartPixels) + " pixels"),
            std::string::npos)
      << frame.error;
  EXPECT_NE(frame.error.find("intermediate image 4"), std::string::npos) << frame.error;
  p.quality = 1.0;
  link.setParameters(p);
  request.frameId = 2;
  ASSERT_TRUE(link.requestFrame(request));
  ASSERT_EQ(link.receiveFrame(frame, 30000), FrameStatus::kOk) << link.lastError();
  EXPECT_TRUE(frame.error.empty()) << frame.error;
  EXPECT_EQ(frame.frameId, 2u);
  for (int s : session.finish()) EXPECT_EQ(s, 0);
}

TEST(ServerRobustness, AFrameOverTheRankBudgetIsAnErrorReplyAndTheSessionGoesOn) {
  // A 256x256x64 uint8 volume (4 MiB) loads within a budget of 64 MiB, but its first frame
  // along z would add the classified copy (at most 25 MiB: 8 MiB of samples, 16 MiB of runs
  // at one per two cells, the row starts) and the tables (48.1 MiB at their cap): the group
  // says so in the reply, before classifying, naming the budget and the copy, and the
  // session goes on (a second frame gets its own reply, the group exits cleanly).
  test::LocalSession session(2, test::LocalSession::Client::kConnection, stderr,
                             uint64_t{64} << 20);
  CompositorConnection& link = session.connection();
  link.uploadVolume("synthetic:fog:256x256x64", {});
  link.setParameters(RenderParameters{});
  ReceivedFrame frame;
  for (const uint64_t id : {1u, 2u}) {
    FrameRequest request{id, compositor::viewSpecOf(CameraSpec{}, 64, 64), {}};
    ASSERT_TRUE(link.requestFrame(request));
    ASSERT_EQ(link.receiveFrame(frame, 30000), FrameStatus::kOk) << link.lastError();
    EXPECT_EQ(frame.frameId, id);
    EXPECT_NE(frame.error.find("more than the memory budget of 64.0 MiB"), std::string::npos)
        << frame.error;
    EXPECT_NE(frame.error.find("its classified copy for views along z (at most)"),
              std::string::npos)
        << frame.error;
  }
  for (int s : session.finish()) EXPECT_EQ(s, 0);
}

TEST(ServerRobustness, AnAnnouncedVolumeIsNotZeroFilledBeforeItsBytesArrive) {
  // A volume begin announcing 512 MiB, then a volume end with no chunks: the group refuses
  // the short upload, and the announcement alone must not have cost the memory (the volume
  // is allocated for overwriting, not zero-filled). Oracle: how far the child's peak memory
  // rises from the moment the session is up, bounded at 200 MB: zero-filling 512 MiB would
  // lift the peak by at least 512 MiB less the difference between the peak and the memory in
  // use when the session came up, far more than the bound.
#if defined(__SANITIZE_THREAD__)
  // ThreadSanitizer maps shadow memory for every allocation: this announcement alone raised
  // the peak by 263 MB under the tsan preset, so there the number measures the tool. The ci
  // and asan runs check the bound.
  GTEST_SKIP() << "peak memory under ThreadSanitizer measures its shadow memory";
#endif
  const test::ChildResult child = test::runInChild(
      [] {
        std::FILE* log = std::tmpfile();
        std::string told = "nothing";
        long peakBefore = 0;
        {
          test::LocalSession session(1, test::LocalSession::Client::kRawSocket, log);
          struct rusage before {};
          ::getrusage(RUSAGE_SELF, &before);
          peakBefore = before.ru_maxrss;
          const uint64_t bytes = uint64_t{1024} * 1024 * 512;
          const VolumeBegin begin{
              false, "big.raw", volume::SampleType::kUint8, {1024, 1024, 512}, glm::dvec3(1.0), {},
              bytes, {}};
          sendMessage(session.raw(), MessageType::kVolumeBegin, encodeVolumeBegin(begin), 5000);
          sendMessage(session.raw(), MessageType::kVolumeEnd, encodeVolumeEnd({bytes, 0}), 5000);
          Message reply;
          if (receiveMessage(session.raw(), reply, 20000, 20000).ok() &&
              reply.type == MessageType::kError)
            told = decodeError(reply.payload);
          session.finish();
        }
        std::fclose(log);
        struct rusage usage {};
        ::getrusage(RUSAGE_SELF, &usage);
        return std::to_string(usage.ru_maxrss - peakBefore) + "|" + told;
      },
      60);
  ASSERT_TRUE(child.exited()) << child.output;
  const size_t bar = child.output.find('|');
  ASSERT_NE(bar, std::string::npos) << child.output;
  EXPECT_NE(child.output.find("received 0 of 536870912 bytes"), std::string::npos) << child.output;
  EXPECT_LT(std::stol(child.output.substr(0, bar)), 200 * 1024) << child.output;
}

TEST(Handshake, WrongTokenIsRefusedBeforeAnythingElse) {
  const SessionToken token = SessionToken::generate();
  TcpListener listener(0);
  std::thread dialer([&] {
    TcpSocket socket = TcpSocket::connect("127.0.0.1", listener.port(), 5000);
    Hello hello{SessionToken::generate().text(), Role::kCompositor, 0, 1, 1, "stray"};
    try {
      greet(socket, hello, 5000);
      ADD_FAILURE() << "a wrong token was welcomed";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("wrong session token"), std::string::npos) << e.what();
    }
  });
  std::optional<TcpSocket> socket = listener.accept(5000);
  ASSERT_TRUE(socket.has_value());
  EXPECT_THROW(welcome(*socket, token, Role::kCompositor, Role::kDisplay, 5000), Error);
  dialer.join();
}

TEST(Handshake, TheClientKeepsWaitingAfterAStrayConnection) {
  const SessionToken token = SessionToken::generate();
  TcpListener listener(0);
  std::thread peers([&] {
    // A stray client that sends garbage, then the real group.
    TcpSocket stray = TcpSocket::connect("127.0.0.1", listener.port(), 5000);
    const std::vector<uint8_t> junk(40, 0xab);
    stray.sendAll(junk.data(), junk.size(), 5000);
    TcpSocket real = TcpSocket::connect("127.0.0.1", listener.port(), 5000);
    greet(real, {token.text(), Role::kCompositor, 0, 1, 1, "real"}, 5000);
    Message bye;
    receiveMessage(real, bye, 5000, 5000);
  });
  ConnectionOptions options;
  options.handshakeTimeoutMs = 5000;
  CompositorConnection link = CompositorConnection::accept(listener, token, options);
  EXPECT_EQ(link.group().host, "real");
  link.close();
  peers.join();
}

TEST(SessionToken, GeneratedTokensAreLongRandomAndCheckedInFull) {
  const SessionToken a = SessionToken::generate(), b = SessionToken::generate();
  EXPECT_EQ(a.text().size(), 64u);
  EXPECT_NE(a.text(), b.text());
  EXPECT_TRUE(a.matches(a.text()));
  EXPECT_FALSE(a.matches(b.text()));
  EXPECT_FALSE(a.matches(a.text().substr(0, 63)));
  EXPECT_FALSE(a.matches(a.text() + "0"));
  EXPECT_FALSE(a.matches(""));
  EXPECT_THROW(SessionToken::fromText("short", "test"), Error);
  EXPECT_THROW(SessionToken::fromText(std::string(40, 'g'), "test"), Error);
  EXPECT_EQ(SessionToken::fromText(" " + a.text() + "\n", "test").text(), a.text());
}

}  // namespace
}  // namespace sw::net
