#include "stereo/tracker_receiver.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "core/check.h"
#include "core/error.h"
#include "stereo/dtrack_datagram.h"
#include "stereo/tracker_text.h"
#include "stereo/udp_line_sample.h"

namespace sw::stereo {

namespace {

constexpr int kPollMs = 50;

int bindUdp(const std::string& address, int port, int& boundPort) {
  const std::string where = "[tracker] " + address + ":" + std::to_string(port);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_port = htons(static_cast<uint16_t>(port));
  if (inet_pton(AF_INET, address.c_str(), &local.sin_addr) != 1)
    fail(where, "'" + address + "' is not an IPv4 address (use 127.0.0.1 or 0.0.0.0)");
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) fail(where, std::string("socket: ") + std::strerror(errno));
  if (bind(fd, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
    const int error = errno;
    close(fd);
    fail(where, std::string("bind: ") + std::strerror(error) +
                    " (is another program, or another sw-display, using the port?)");
  }
  socklen_t length = sizeof local;
  getsockname(fd, reinterpret_cast<sockaddr*>(&local), &length);
  boundPort = ntohs(local.sin_port);
  return fd;
}

// The configured body of a DTrack datagram, in the room; untracked when it is absent or its
// quality is below 0.
LiveSample dtrackSample(const TrackerSettings& settings, std::string_view datagram) {
  const DTrackDatagram parsed = parseDTrackDatagram(datagram);
  if (!parsed.hasBodies)
    fail("DTrack datagram",
         "no 6d record (enable the 6d output on the DTrack controller; is "
         "this a DTrack sender?), starting " +
             excerpt(datagram));
  LiveSample sample;
  sample.frameCounter = parsed.frameCounter;
  sample.untrackedReason =
      "body " + std::to_string(settings.body) + " is not in the datagram's 6d record";
  for (const DTrackBody& body : parsed.bodies) {
    if (body.id != settings.body) continue;
    if (body.quality < 0.0) {
      sample.untrackedReason =
          "body " + std::to_string(settings.body) + " is not tracked (quality below 0)";
      break;
    }
    sample.untrackedReason.clear();
    sample.head =
        headInRoom(settings, body.positionMm, glm::normalize(glm::quat_cast(body.trackerFromBody)));
    break;
  }
  return sample;
}

}  // namespace

LiveSample TrackerReceiver::sampleOf(const TrackerSettings& settings, std::string_view datagram) {
  if (settings.source == TrackerSource::kDTrack) return dtrackSample(settings, datagram);
  const UdpLineSample line = parseUdpLineSample(datagram);
  LiveSample sample;
  sample.head = headInRoom(settings, line.position, line.trackerFromHead);
  return sample;
}

TrackerReceiver::TrackerReceiver(const TrackerSettings& settings) : mSettings(settings) {
  SW_CHECK(settings.live());
  mSocket = bindUdp(settings.bindAddress, settings.port, mPort);
  mThread = std::thread([this] { run(); });
}

TrackerReceiver::~TrackerReceiver() {
  mStop = true;
  if (mThread.joinable()) mThread.join();
  if (mSocket >= 0) close(mSocket);
}

void TrackerReceiver::run() {
  std::vector<char> buffer(kMaxTrackerDatagramBytes + 1);
  while (!mStop) {
    pollfd p{mSocket, POLLIN, 0};
    if (poll(&p, 1, kPollMs) <= 0) continue;
    // MSG_TRUNC: the datagram's real length, so one too long is told from one that fits.
    const ssize_t n = recv(mSocket, buffer.data(), buffer.size(), MSG_TRUNC | MSG_DONTWAIT);
    if (n < 0) continue;
    ++mDatagrams;
    if (static_cast<size_t>(n) > kMaxTrackerDatagramBytes) {
      const std::lock_guard lock(mMutex);
      ++mBad.count;
      mBad.latest = "a datagram of " + std::to_string(n) + " bytes (at most " +
                    std::to_string(kMaxTrackerDatagramBytes) + " are read)";
      continue;
    }
    handle(std::string_view(buffer.data(), static_cast<size_t>(n)));
  }
}

void TrackerReceiver::handle(std::string_view datagram) {
  try {
    LiveSample sample = sampleOf(mSettings, datagram);
    sample.receivedAt = TrackerClock::now();
    sample.sequence = ++mSequence;
    {
      const std::lock_guard lock(mMutex);
      mNewest = std::move(sample);
    }
    mArrived.notify_all();
  } catch (const Error& e) {
    const std::lock_guard lock(mMutex);
    ++mBad.count;
    mBad.latest = e.what();
  }
}

std::optional<LiveSample> TrackerReceiver::newest() const {
  const std::lock_guard lock(mMutex);
  return mNewest;
}

BadDatagrams TrackerReceiver::bad() const {
  const std::lock_guard lock(mMutex);
  return mBad;
}

template <class Ready>
std::optional<LiveSample> TrackerReceiver::waitFor(Ready ready, int timeoutMs) const {
  std::unique_lock lock(mMutex);
  mArrived.wait_for(lock, std::chrono::milliseconds(timeoutMs),
                    [&] { return mNewest && ready(*mNewest); });
  return mNewest;
}

std::optional<LiveSample> TrackerReceiver::waitForCounter(uint64_t counter, int timeoutMs) const {
  return waitFor(
      [counter](const LiveSample& s) { return s.frameCounter && *s.frameCounter >= counter; },
      timeoutMs);
}

std::optional<LiveSample> TrackerReceiver::waitNewerThan(uint64_t sequence, int timeoutMs) const {
  return waitFor([sequence](const LiveSample& s) { return s.sequence > sequence; }, timeoutMs);
}

}  // namespace sw::stereo
