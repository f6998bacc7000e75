#pragma once
// One compositor group's side of a pipe's session (the remote renderer of Schulze & Lang):
// the root reads the pipe's messages, checks them, and broadcasts each one to the group as a
// command; every rank applies the same commands in the same order (load the volume, set
// parameters, composite a frame), so their state never diverges. The root then answers: volume
// ready, and one frame reply per request, in order.
//
// Failures. A malformed or out-of-order message, or a command the group cannot carry out (a
// bad transfer function, a volume over the memory budget), makes the root log the reason,
// send an error message and close the connection; every rank then returns. A view the
// renderer refuses (non-finite matrix) is answered with a frame reply carrying the error,
// and the session goes on. A rank that fails on its own (out of memory) aborts the job.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "compositor/group_communicator.h"
#include "net/socket.h"

namespace sw::net {

struct ServerOptions {
  uint64_t memoryBudgetBytes = 0;  // per rank, the volume and its frames; 0: the default
  int messageTimeoutMs = 30000;    // a started message must be complete within this
  int sendTimeoutMs = 60000;       // a reply must be taken by the pipe within this
  std::FILE* log = stderr;
  std::string name = "sw-compositor";  // prefix of log lines ("sw-compositor group 1")
  // Test seam: called on the root before each frame it composites, with the principal axes
  // (0 = x, 1 = y, 2 = z) that the frame classifies because no earlier view built them; the
  // tests make classification slow with it (tests/unit/pipes/frame_sync_test.cpp).
  std::function<void(const std::vector<int>& newAxes)> beforeFrame;
};

// Collective over `group`. The root passes its connection (after the handshake), the other
// ranks nullptr. Returns 0 when the pipe said bye or closed the connection, 1 after a
// protocol or command error.
int serveGroup(compositor::GroupCommunicator& group, TcpSocket* socket,
               const ServerOptions& options);

}  // namespace sw::net
