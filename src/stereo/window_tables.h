#pragma once
// Internal to sw_stereo: reading the [[window]] tables and the pipes' output keys of a
// display configuration (schema: config/README.md). Errors as config_table.h: file:line,
// table, key, what to change.

#include <map>
#include <string>
#include <vector>

#include "stereo/config_table.h"
#include "stereo/display_config.h"
#include "stereo/window_config.h"

namespace sw::stereo::detail {

// One [[window]] table whose name the caller has read and checked.
Window readWindow(const ConfigTable& table, const std::string& name);
// A pipe's `output` and `window` keys.
void readPipeOutput(const ConfigTable& table, const std::map<std::string, size_t>& windowByName,
                    Pipe& pipe);
// Gives every window its pipes and checks them: a mono window one pipe, a stereo window one
// left-eye and one right-eye pipe of the same size; no window without pipes.
void attachWindowPipes(std::vector<Window>& windows, const std::vector<ConfigTable>& windowTables,
                       const std::vector<Pipe>& pipes, const std::vector<ConfigTable>& pipeTables);

}  // namespace sw::stereo::detail
