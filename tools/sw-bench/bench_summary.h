#pragma once
// printSummary: sw-bench's result for a person, read from the same JSON object that --json
// writes, so the two can never disagree. Missing numbers (a skipped peer, a counter the
// renderer does not fill in) print as "-".

#include <cstdio>
#include <nlohmann/json.hpp>

namespace sw::bench {

void printSummary(const nlohmann::json& result, std::FILE* out);

}  // namespace sw::bench
