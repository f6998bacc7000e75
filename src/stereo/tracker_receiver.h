#pragma once
// A live tracker on UDP: a socket bound to the [tracker] section's address and port, and a
// receiver thread that reads every datagram, parses it (dtrack_datagram.h or
// udp_line_sample.h), maps the configured body into the room (tracker_settings.h) and keeps
// only the newest sample. The display reads that sample once a frame (head_latch.h).
//
// A datagram longer than kMaxTrackerDatagramBytes, or one that does not parse, is counted
// with its problem (the latest one is kept) and dropped; tracking goes on with the next.
// The thread polls with a 50 ms timeout, so stop (the destructor) returns within about that.
// The only POSIX sockets of sw_stereo.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>

#include "stereo/head_latch.h"
#include "stereo/tracker_settings.h"

namespace sw::stereo {

// Longer datagrams are refused unread (a DTrack2 datagram of 50 bodies is about 6 KB).
inline constexpr size_t kMaxTrackerDatagramBytes = 32768;

struct BadDatagrams {
  int64_t count = 0;
  std::string latest;  // what was wrong with the latest one
};

class TrackerReceiver {
 public:
  // Binds and starts the thread; sw::Error naming [tracker], the address and the port when
  // the socket cannot be bound. Requires settings.live().
  explicit TrackerReceiver(const TrackerSettings& settings);
  ~TrackerReceiver();
  TrackerReceiver(const TrackerReceiver&) = delete;
  TrackerReceiver& operator=(const TrackerReceiver&) = delete;

  int port() const { return mPort; }  // the bound port (settings.port, or the free one for 0)
  std::optional<LiveSample> newest() const;
  // Waits up to timeoutMs for a sample whose frame counter is >= counter (lockstep), or
  // whose sequence is > sequence (waitNewerThan); returns the newest either way.
  std::optional<LiveSample> waitForCounter(uint64_t counter, int timeoutMs) const;
  std::optional<LiveSample> waitNewerThan(uint64_t sequence, int timeoutMs) const;
  int64_t datagrams() const { return mDatagrams.load(); }
  BadDatagrams bad() const;

  // One datagram as the thread handles it (public for the parser-level tests): the sample,
  // or sw::Error naming what is wrong.
  static LiveSample sampleOf(const TrackerSettings& settings, std::string_view datagram);

 private:
  void run();
  void handle(std::string_view datagram);
  template <class Ready>
  std::optional<LiveSample> waitFor(Ready ready, int timeoutMs) const;

  TrackerSettings mSettings;
  int mSocket = -1;
  int mPort = 0;
  std::atomic<bool> mStop{false};
  std::atomic<int64_t> mDatagrams{0};
  mutable std::mutex mMutex;
  mutable std::condition_variable mArrived;
  std::optional<LiveSample> mNewest;  // guarded by mMutex
  BadDatagrams mBad;                  // guarded by mMutex
  uint64_t mSequence = 0;             // receiver thread only
  std::thread mThread;
};

}  // namespace sw::stereo
