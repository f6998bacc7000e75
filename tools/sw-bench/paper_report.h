#pragma once
// What every figure of `sw-bench paper` writes (docs/benchmarks.md, "The paper's
// experiments"): DIR/<stem>.json, DIR/<stem>.md and DIR/<stem>.png.
//
// The JSON of one figure:
//   figure    the paper's number ("6", "table1") or the extra's name ("stereo", "pipelining")
//   title, measures   what the paper's figure shows and what this run measured for it
//   date_utc, wall_s, cores, commands (the tool runs that measured it, as typed)
//   columns   [{key, label, decimals}]: the table's columns, in order
//   rows      [{key: value}]: one object per table row; numbers, strings or null (not
//             measured); every row has "paper": the paper's own number for that row, or "-"
//   notes     lines printed under the table (oversubscription, what was skipped and why)
//   tools     the tools' own JSON, unchanged, for everything the table leaves out
// The table is the columns and rows as markdown; tools/plot_paper.py draws the PNG from the
// rows.

#include <nlohmann/json.hpp>
#include <string>

namespace sw::bench {

nlohmann::json paperColumn(const std::string& key, const std::string& label, int decimals);

// The figure's markdown: a heading, what it measures, the table, the notes, the commands.
std::string paperMarkdown(const nlohmann::json& figure);

// Writes <stem>.json and <stem>.md under outDir (atomically), then runs the plot script with
// `python` for <stem>.png. A plot that cannot be drawn (no python, no matplotlib) is one line
// on stderr and returns false; the JSON and the table are written either way.
bool writePaperFigure(const std::string& outDir, const std::string& stem,
                      const nlohmann::json& figure, const std::string& python);

// "2026-12-25 06:10 UTC"
std::string utcNowText();

}  // namespace sw::bench
