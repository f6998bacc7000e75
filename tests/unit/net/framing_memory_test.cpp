// Framing's memory: what a receiver allocates follows the bytes that arrived, not the length a
// header announces (net/framing.cpp receivePayload; issue 13, found by tests/fuzz/framing_fuzz
// as a timeout). Oracles: the peak resident memory of a child process that receives a header
// announcing a 1 GiB frame reply and then a close (bounded generously at 200 MB: the old
// receiver allocated and zero-filled the whole GiB), and, for a payload larger than the
// first growth step, the exact bytes the sender wrote.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/socket.h>

#include <string>
#include <thread>
#include <vector>

#include "net/framing.h"
#include "net/wire.h"
#include "test_support.h"

namespace sw::net {
namespace {

constexpr long kPeakBoundKiB = 200 * 1024;

std::vector<uint8_t> header(MessageType type, uint32_t length) {
  WireWriter w;
  w.u32(kMagic);
  w.u16(kProtocolVersion);
  w.u16(static_cast<uint16_t>(type));
  w.u32(length);
  return w.take();
}

// A connected pair of local stream sockets: [0] receives, [1] sends.
std::pair<TcpSocket, TcpSocket> socketPair() {
  int fds[2];
  EXPECT_EQ(::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds), 0);
  return {TcpSocket(fds[0]), TcpSocket(fds[1])};
}

TEST(FramingMemory, AHeaderAloneAllocatesNothingNearTheLengthItAnnounces) {
  const test::ChildResult child = test::runInChild(
      [] {
        auto [receiver, sender] = socketPair();
        std::vector<uint8_t> bytes =
            header(MessageType::kFrameReply, maxPayload(MessageType::kFrameReply));
        bytes.resize(bytes.size() + 100, 7);  // a little of the payload, then the close
        sender.sendAll(bytes.data(), bytes.size(), 5000);
        sender.close();
        Message message;
        const ReceiveResult r = receiveMessage(receiver, message, 5000, 5000);
        struct rusage usage {};
        ::getrusage(RUSAGE_SELF, &usage);
        return std::to_string(usage.ru_maxrss) + "|" + r.reason;
      },
      60);
  ASSERT_TRUE(child.exited()) << child.output;
  const size_t bar = child.output.find('|');
  ASSERT_NE(bar, std::string::npos) << child.output;
  EXPECT_LT(std::stol(child.output.substr(0, bar)), kPeakBoundKiB);
  EXPECT_EQ(child.output.substr(bar + 1), "frame reply truncated: connection closed");
}

TEST(FramingMemory, APayloadOfSeveralGrowthStepsArrivesIntact) {
  auto [receiver, sender] = socketPair();
  std::vector<uint8_t> payload(3 * 1024 * 1024 + 5);
  for (size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<uint8_t>(i * 131 % 251);
  std::thread send([&] { sendMessage(sender, MessageType::kVolumeChunk, payload, 10000); });
  Message message;
  const ReceiveResult r = receiveMessage(receiver, message, 10000, 10000);
  send.join();
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(message.type, MessageType::kVolumeChunk);
  EXPECT_TRUE(message.payload == payload);
}

}  // namespace
}  // namespace sw::net
