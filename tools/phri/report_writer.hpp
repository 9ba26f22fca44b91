#pragma once
// Markdown reports with plots made by the Python scripts under tools/report/.
#include <nlohmann/json.hpp>
#include <string>

namespace phri::cli {

/// Runs tools/report/NAME with `arguments` under Debian's python3 (matplotlib). Returns false,
/// after one line on stderr, if the script or python3 with matplotlib is missing.
bool runReportScript(const std::string& name, const std::string& arguments);

/// DIR/report.md for `phri score-recorded` from its summary, with plots in DIR.
void writeScoreReport(const std::string& dir, const nlohmann::json& summary);

}  // namespace phri::cli
