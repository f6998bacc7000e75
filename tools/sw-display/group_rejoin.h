#pragma once
// How sw-display brings back a pipe whose compositor group is gone (docs/architecture.md,
// "Rejoining"): the pipe's listener stays open for the whole run, so a group started again
// dials the same endpoints with the same token. With --launch local the display starts it
// again itself: once the group's mpirun has ended (Open MPI ends a job that lost a rank;
// one that has not ended within jobEndTimeoutMs of its pipe's loss is ended), it is
// restarted at most maxRestarts times, after a pause that doubles each time (250 ms, 500 ms,
// 1 s, ...), each restart one line on stderr. The restarted group is given the volume
// and the run's parameters before the pipe takes frames again. Without --launch the user
// starts the group again by hand with the line sw-display printed at start-up (its token file
// is kept for the whole run for that); the first try after the loss prints that line again
// on stderr, and every try waits for the group to dial in, with no limit on how often.
//
// Threads: rejoin() runs on the lost pipe's frame-sync worker (pipes/frame_sync.h Rejoin);
// the pipes of one group share its restart under that group's mutex, so a group serving
// several pipes is started once for all of them.

#include <cstdio>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "net/compositor_client.h"
#include "net/local_launch.h"
#include "net/session_token.h"
#include "net/socket.h"

namespace sw::display {

struct RejoinSettings {
  int maxRestarts = 3;         // per group, for the whole run (--launch local)
  int acceptTimeoutMs = 5000;  // one try's wait for the group to dial in
  int jobEndTimeoutMs = 500;   // how long a lost group's mpirun may take to end by itself
};

class GroupRejoin {
 public:
  // Starts group g again for the restart-th time (a new MpiJob with the same arguments).
  using StartGroup = std::function<std::unique_ptr<net::MpiJob>(int group, int restart)>;
  // Uploads the volume and sets the parameters on a new connection; throws sw::Error.
  using PrepareLink = std::function<void(net::CompositorConnection& link)>;

  // listeners and groupOfPipe: one per pipe. jobs: one per group with --launch local (kept
  // by the caller, replaced here on a restart), empty when the groups are started by hand;
  // then handStartLines holds, per group, the command line that starts it (printed again
  // when the group is gone).
  GroupRejoin(std::vector<net::TcpListener*> listeners, std::vector<int> groupOfPipe,
              const net::SessionToken& token, std::vector<std::unique_ptr<net::MpiJob>>& jobs,
              StartGroup start, PrepareLink prepare, RejoinSettings settings,
              std::vector<std::string> handStartLines = {});

  // One try for pipe p: restart its group if that is due, wait for it to dial in, prepare
  // the connection. The new connection, or nothing with the reason in `note`.
  std::optional<net::CompositorConnection> rejoin(size_t pipe, std::string& note);

 private:
  // With --launch local, for pipe p of `group`: when the job p was connected to is the
  // current one (it broke), or the current one has ended, end it and start it again (within
  // the limit). False, with `note`, when it is given up on. Under the group's mutex.
  bool restartIfEnded(int group, size_t pipe, std::string& note);
  // Without --launch: the first try after group g was lost says on stderr how to start it
  // again. Under mHandMutex.
  void announceHandRestart(int group);

  std::vector<net::TcpListener*> mListeners;
  std::vector<int> mGroupOfPipe;
  const net::SessionToken& mToken;
  std::vector<std::unique_ptr<net::MpiJob>>& mJobs;
  StartGroup mStart;
  PrepareLink mPrepare;
  RejoinSettings mSettings;
  std::vector<std::unique_ptr<std::mutex>> mGroupMutex;
  std::vector<int> mRestarts;
  // Which start of a group is running (0: the first), and which one each pipe connected to.
  std::vector<int> mGeneration;
  std::vector<int> mPipeGeneration;
  std::vector<std::string> mHandStartLines;
  std::mutex mHandMutex;
  std::vector<bool> mHandAnnounced;  // per group: its start line was printed since its loss
};

}  // namespace sw::display
