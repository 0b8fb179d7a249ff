#pragma once
// Writing a report: report.md, csv/*.csv (every row) and pictures/ (PNG map overlays and
// heat maps, SVG curves) under one directory.
#include <string>
#include <vector>

#include "experiments/experiment_types.hpp"
#include "experiments/report_summary.hpp"

namespace drift::experiments {

// The CSV files, by name, with a header row each.
std::vector<std::pair<std::string, std::string>> csv_files(const ExperimentResults& results);

struct PictureFiles {
  std::string map, heuristics, ablation, width, dwa, velocity;  // names under pictures/
};
// Writes the pictures of map i into dir and returns their names.
PictureFiles write_pictures(const ExperimentResults& results, std::size_t map, const std::string& dir);

std::string markdown_report(const ExperimentResults& results, const ReportSummary& summary,
                            const std::vector<PictureFiles>& pictures, const std::string& command_line);

// All of it; returns the path of report.md. Throws EngineError(IoError) when it cannot write.
std::string write_report(const ExperimentResults& results, const std::string& dir, const std::string& command_line);

}  // namespace drift::experiments
