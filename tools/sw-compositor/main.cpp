// sw-compositor: the parallel compositor, the paper's remote renderer. A batch MPI program:
//   mpirun -np N sw-compositor --connect HOST:PORT[,HOST:PORT...]
// splits MPI_COMM_WORLD into one group per endpoint (one per display pipe); the root of each
// group dials its pipe, shows the session token, and then serves that pipe until it closes
// the connection. Nothing else is on the command line: the volume, the transfer function
// and every setting arrive over the socket. No X, no GL.
//
// The token comes from the environment (SW_SESSION_TOKEN, or a file named by
// SW_SESSION_TOKEN_FILE, which must be a regular file of this user, mode 0600, not a symlink:
// SessionToken::fromFile refuses anything else and the job ends with that one error); pass it
// to remote hosts with `mpirun -x SW_SESSION_TOKEN`.

#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "cli_support.h"
#include "common/volume_flags.h"
#include "compositor/mpi_communicator.h"
#include "core/error.h"
#include "core/parse.h"
#include "net/compositor_server.h"
#include "net/handshake.h"
#include "net/handshake_gate.h"
#include "net/session_token.h"
#include "net/socket.h"
#include "sw-compositor/group_layout.h"

namespace {

constexpr const char* kProgram = "sw-compositor";

// Only the main thread calls MPI (the root's reply thread writes to its socket alone).
constexpr int kRequiredThreadLevel = MPI_THREAD_FUNNELED;

struct Options {
  std::string connect;
  std::string listen;
  int timeoutMs = 30000;
};

const char* threadLevelName(int level) {
  switch (level) {
    case MPI_THREAD_SINGLE:
      return "MPI_THREAD_SINGLE";
    case MPI_THREAD_FUNNELED:
      return "MPI_THREAD_FUNNELED";
    case MPI_THREAD_SERIALIZED:
      return "MPI_THREAD_SERIALIZED";
    case MPI_THREAD_MULTIPLE:
      return "MPI_THREAD_MULTIPLE";
    default:
      return "an unknown thread level";
  }
}

std::vector<sw::net::Endpoint> endpointsOf(const std::string& list, const std::string& flag,
                                           bool listening) {
  std::vector<sw::net::Endpoint> endpoints;
  for (const std::string_view part : sw::split(list, ',')) {
    const std::string item(part);
    // --listen accepts a bare port (bound to loopback).
    if (listening && item.find(':') == std::string::npos)
      endpoints.push_back(sw::net::parseEndpoint("127.0.0.1:" + item, flag, true));
    else
      endpoints.push_back(sw::net::parseEndpoint(item, flag, listening));
  }
  return endpoints;
}

// Shown to the display in the handshake, for its messages; a host without a name says so
// rather than failing the job.
std::string hostName() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0 || name[0] == '\0') return "unnamed-host";
  return name;
}

// The root's connection to its pipe; aborts the job when it cannot be made (a fatal error
// on one rank ends the job rather than leaving the other groups waiting).
sw::net::TcpSocket openPipe(const Options& options, const sw::net::Endpoint& endpoint,
                            const sw::tools::GroupSlot& slot, int groups,
                            sw::compositor::GroupCommunicator& group) {
  try {
    const sw::net::SessionToken token = sw::net::SessionToken::fromEnvironment();
    if (!options.listen.empty()) {
      sw::net::TcpListener listener(endpoint.port, endpoint.host);
      std::printf("%s: group %d listening on %s:%d\n", kProgram, slot.group,
                  listener.address().c_str(), listener.port());
      std::fflush(stdout);
      // Displays, and whatever else reaches the port, are handled in parallel: an idle or
      // slow connection cannot hold up the real display (handshake_gate.h).
      sw::net::GateOptions gate;
      gate.helloTimeoutMs = std::min(options.timeoutMs, sw::net::kHelloTimeoutMs);
      gate.name = std::string(kProgram) + " group " + std::to_string(slot.group);
      sw::net::HandshakeGate door(listener, token, sw::net::Role::kDisplay,
                                  sw::net::Role::kCompositor, gate);
      std::optional<sw::net::GreetedPeer> peer = door.next(options.timeoutMs * 10);
      if (!peer) sw::fail("listen", "no display connected");
      return std::move(peer->socket);
    }
    sw::net::TcpSocket socket =
        sw::net::TcpSocket::connect(endpoint.host, endpoint.port, options.timeoutMs);
    sw::net::greet(
        socket,
        {token.text(), sw::net::Role::kCompositor, slot.group, groups, slot.groupSize, hostName()},
        options.timeoutMs);
    return socket;
  } catch (const sw::Error& e) {
    group.abort(std::string("group ") + std::to_string(slot.group) + ": " + e.what());
  }
  std::abort();  // not reached: abort() ends the job
}

// Parses the command line, the same on every rank, before MPI starts: nullopt after --help
// or a bad flag, with `exit` the status each rank exits with.
std::optional<Options> parseOptions(int argc, char** argv,
                                    std::vector<sw::net::Endpoint>& endpoints,
                                    sw::net::ServerOptions& server, int& exit) {
  CLI::App app{"sw-compositor: parallel shear-warp compositing over MPI, one group per pipe"};
  Options options;
  sw::tools::VolumeFlags volumeFlags;
  app.add_option("--connect", options.connect,
                 "HOST:PORT[,HOST:PORT...]: the pipes to dial, one group of ranks each");
  app.add_option("--listen", options.listen,
                 "[ADDR:]PORT[,...]: wait for the pipes to dial instead (loopback unless ADDR)");
  volumeFlags.addMemoryBudget(app, "largest volume per rank, GiB (default 3/4 of RAM)");
  app.add_option("--timeout-ms", options.timeoutMs, "handshake and message timeout")
      ->check(CLI::Range(100, 3600000));
  if (const std::optional<int> status = sw::tools::parseOrExit(app, argc, argv, kProgram)) {
    exit = *status;
    return std::nullopt;
  }
  exit = 1;
  try {
    if (options.connect.empty() == options.listen.empty())
      sw::fail("--connect", "give exactly one of --connect and --listen (see --help)");
    endpoints = options.listen.empty() ? endpointsOf(options.connect, "--connect", false)
                                       : endpointsOf(options.listen, "--listen", true);
    const sw::tools::VolumeChoices volume = volumeFlags.resolve();
    if (volume.memoryBudgetGiven) server.memoryBudgetBytes = volume.load.memoryBudgetBytes;
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return std::nullopt;
  }
  server.messageTimeoutMs = options.timeoutMs;
  return options;
}

// MPI_Init_thread, and the thread level it gave checked against the one the server needs: a
// library built without thread support fails here, with what it gave, and not in a frame.
bool startMpi(int& argc, char**& argv) {
  int provided = MPI_THREAD_SINGLE;
  const int code = MPI_Init_thread(&argc, &argv, kRequiredThreadLevel, &provided);
  if (code != MPI_SUCCESS) {
    std::fprintf(stderr, "%s: MPI_Init_thread failed with error %d\n", kProgram, code);
    return false;
  }
  if (provided >= kRequiredThreadLevel) return true;
  int worldRank = 0;
  sw::compositor::checkMpi(MPI_Comm_rank(MPI_COMM_WORLD, &worldRank), "MPI_Comm_rank");
  if (worldRank == 0)
    std::fprintf(stderr,
                 "%s: MPI_Init_thread: %s required, the MPI library provides %s (use an MPI "
                 "built with thread support)\n",
                 kProgram, threadLevelName(kRequiredThreadLevel), threadLevelName(provided));
  MPI_Finalize();
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<sw::net::Endpoint> endpoints;
  sw::net::ServerOptions server;
  int exit = 0;
  // Parse errors are the same on every rank: each exits without starting MPI.
  const std::optional<Options> options = parseOptions(argc, argv, endpoints, server, exit);
  if (!options) return exit;
  if (!startMpi(argc, argv)) return 1;
  int worldRank = 0, worldSize = 1;
  sw::compositor::checkMpi(MPI_Comm_rank(MPI_COMM_WORLD, &worldRank), "MPI_Comm_rank");
  sw::compositor::checkMpi(MPI_Comm_size(MPI_COMM_WORLD, &worldSize), "MPI_Comm_size");
  const int groups = static_cast<int>(endpoints.size());
  if (groups > worldSize) {
    if (worldRank == 0)
      std::fprintf(stderr, "%s: %d endpoints need at least %d ranks (mpirun -np %d)\n", kProgram,
                   groups, groups, groups);
    MPI_Finalize();
    return 1;
  }
  const sw::tools::GroupSlot slot = sw::tools::groupSlot(worldRank, worldSize, groups);
  MPI_Comm groupComm = MPI_COMM_NULL;
  sw::compositor::checkMpi(MPI_Comm_split(MPI_COMM_WORLD, slot.group, worldRank, &groupComm),
                           "MPI_Comm_split");
  int status = 0;
  {
    sw::compositor::MpiCommunicator group(&groupComm);
    server.name = std::string(kProgram) + " group " + std::to_string(slot.group);
    std::optional<sw::net::TcpSocket> socket;
    if (group.rank() == 0)
      socket = openPipe(*options, endpoints[static_cast<size_t>(slot.group)], slot, groups, group);
    status = sw::net::serveGroup(group, socket ? &*socket : nullptr, server);
  }
  sw::compositor::checkMpi(MPI_Comm_free(&groupComm), "MPI_Comm_free");
  MPI_Finalize();
  return status;
}
