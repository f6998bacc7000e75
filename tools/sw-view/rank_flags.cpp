#include "sw-view/rank_flags.h"

#include "common/flag_grammar.h"
#include "core/error.h"

namespace sw::tools {

void addRankFlags(CLI::App& app, std::string& connect, std::vector<std::string>& launch) {
  app.add_option("--connect", connect,
                 "HOST:PORT of a compositor group that listens (sw-compositor --listen); the "
                 "token in SW_SESSION_TOKEN or SW_SESSION_TOKEN_FILE");
  app.add_option("--launch", launch, "local N: composite on N sw-compositor ranks started here")
      ->expected(2);
}

RankChoice resolveRankFlags(const std::string& connect, const std::vector<std::string>& launch) {
  RankChoice choice;
  if (!connect.empty() && !launch.empty())
    fail("--connect", "give --connect or --launch, not both");
  if (!connect.empty()) {
    choice.where = RankChoice::Where::kConnect;
    choice.endpoint = net::parseEndpoint(connect, "--connect");
  }
  if (!launch.empty()) {
    if (launch.size() != 2 || launch[0] != "local")
      fail("--launch", "expected 'local N' (N sw-compositor ranks on this machine)");
    choice.where = RankChoice::Where::kLaunch;
    choice.ranks = static_cast<int>(
        integerIn(launch[1], "--launch local", "a rank count", 1, kMaxLaunchRanks, ""));
  }
  return choice;
}

}  // namespace sw::tools
