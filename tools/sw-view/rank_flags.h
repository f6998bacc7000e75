#pragma once
// Where sw-view composites (tools/sw-view/README.md): on local threads (the default), on a
// compositor group that listens (--connect HOST:PORT: `mpirun ... sw-compositor --listen
// HOST:PORT`, the session token in SW_SESSION_TOKEN or SW_SESSION_TOKEN_FILE of both), or on
// N sw-compositor ranks that sw-view starts here through mpirun (--launch local N), as
// sw-display --launch local does for each pipe's group.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "net/socket.h"

namespace sw::tools {

struct RankChoice {
  enum class Where { kThreads, kConnect, kLaunch };
  Where where = Where::kThreads;
  net::Endpoint endpoint;  // kConnect
  int ranks = 0;           // kLaunch: the group's size, 1..kMaxLaunchRanks
};

inline constexpr int kMaxLaunchRanks = 256;  // sw-display's --ranks-per-pipe bound

void addRankFlags(CLI::App& app, std::string& connect, std::vector<std::string>& launch);
// Throws sw::Error naming the flag: a HOST:PORT that is not one, a --launch that is not
// "local N" with N in 1..kMaxLaunchRanks, or both flags.
RankChoice resolveRankFlags(const std::string& connect, const std::vector<std::string>& launch);

}  // namespace sw::tools
