#pragma once
// Command-line parsing shared by the tools: --help prints the usage and exits 0; any parse
// error is one line on stderr ("PROGRAM: what (see --help)") and exit status 1.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include "core/error.h"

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

// For a tool that parses into settings and lets main() report errors: false after printing
// --help (the caller returns nullopt); a parse error becomes sw::Error "what (see --help)".
inline bool parseOrHelp(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return false;
  } catch (const CLI::ParseError& e) {
    throw Error(std::string(e.what()) + " (see --help)");
  }
  return true;
}

}  // namespace sw::tools
