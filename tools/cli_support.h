#pragma once
// Command-line parsing shared by the tools: --help prints the usage and exits 0; any parse
// error is one line on stderr ("PROGRAM: what (see --help)") and exit status 1.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>

namespace sw::tools {

// nullopt: parsed, carry on; otherwise the exit status to return from main().
inline std::optional<int> parseOrExit(CLI::App& app, int argc, char** argv, const char* program) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: %s (see --help)\n", program, e.what());
    return 1;
  }
  return std::nullopt;
}

}  // namespace sw::tools
