// What sw-bench paper writes: see paper_report.h.

#include "sw-bench/paper_report.h"

#include <cstdio>
#include <ctime>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "process/child_process.h"
#include "sw-bench/paper_tools.h"

namespace sw::bench {
namespace {

std::string cellText(const nlohmann::json& value, int decimals) {
  if (value.is_null()) return "-";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_boolean()) return value.get<bool>() ? "yes" : "no";
  if (value.is_number_integer()) return std::to_string(value.get<int64_t>());
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value.get<double>());
  return buffer;
}

void writeText(const std::string& path, const std::string& text) {
  sw::writeFileAtomically(path, [&](std::FILE* f) { std::fwrite(text.data(), 1, text.size(), f); });
}

std::string figureHeading(const nlohmann::json& figure) {
  const std::string id = figure.at("figure").get<std::string>();
  const bool paperFigure = !id.empty() && id.find_first_not_of("0123456789") == std::string::npos;
  const std::string label = paperFigure ? "Fig. " + id : id == "table1" ? "Table 1" : id;
  return "## " + label + ": " + figure.at("title").get<std::string>() + "\n\n";
}

}  // namespace

nlohmann::json paperColumn(const std::string& key, const std::string& label, int decimals) {
  return {{"key", key}, {"label", label}, {"decimals", decimals}};
}

std::string paperMarkdown(const nlohmann::json& figure) {
  std::string md = figureHeading(figure) + figure.at("measures").get<std::string>() + "\n\n|";
  const nlohmann::json& columns = figure.at("columns");
  for (const nlohmann::json& c : columns) md += " " + c.at("label").get<std::string>() + " |";
  md += "\n|";
  for (size_t i = 0; i < columns.size(); ++i) md += "---|";
  md += "\n";
  for (const nlohmann::json& row : figure.at("rows")) {
    md += "|";
    for (const nlohmann::json& c : columns)
      md += " " +
            cellText(row.value(c.at("key").get<std::string>(), nlohmann::json()),
                     c.at("decimals").get<int>()) +
            " |";
    md += "\n";
  }
  md += "\n";
  for (const nlohmann::json& note : figure.at("notes")) md += note.get<std::string>() + "\n\n";
  md += "Measured " + figure.at("date_utc").get<std::string>() + " on " +
        std::to_string(figure.at("cores").get<int>()) + " cores in " +
        cellText(figure.at("wall_s"), 0) + " s by:\n\n```sh\n";
  for (const nlohmann::json& command : figure.at("commands"))
    md += command.get<std::string>() + "\n";
  return md + "```\n";
}

bool writePaperFigure(const std::string& outDir, const std::string& stem,
                      const nlohmann::json& figure, const std::string& python) {
  const std::string base = outDir + "/" + stem;
  writeText(base + ".json", figure.dump(2) + "\n");
  writeText(base + ".md", paperMarkdown(figure));
  const std::string log = base + ".plot.log";
  try {
    runTool({{python, sourceDir() + "/tools/plot_paper.py", base + ".json", base + ".png"},
             {},
             log,
             120.0});
  } catch (const sw::Error& e) {
    std::fprintf(stderr, "sw-bench paper: %s.png not drawn (JSON and table written): %s\n",
                 stem.c_str(),
                 process::lastLogLine(log).empty() ? e.what() : process::lastLogLine(log).c_str());
    return false;
  }
  std::error_code ignored;
  std::filesystem::remove(log, ignored);
  return true;
}

std::string utcNowText() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M UTC", &utc);
  return buffer;
}

}  // namespace sw::bench
