// write_report: the report's directory with report.md, csv/ and pictures/.
#include "experiments/report_writer.hpp"

#include <filesystem>

#include "engine/core/engine_error.hpp"
#include "engine/core/file_io.hpp"

namespace drift::experiments {

namespace {

void make_dir(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::create_directories(p, ec);
  if (ec || !std::filesystem::is_directory(p))
    throw EngineError(ErrorCode::IoError, "cannot create the directory " + p.string() + ": " + ec.message());
}

}  // namespace

std::string write_report(const ExperimentResults& results, const std::string& dir, const std::string& command_line) {
  const std::filesystem::path root(dir);
  make_dir(root / "csv");
  make_dir(root / "pictures");
  for (const auto& [name, text] : csv_files(results)) write_file_atomically((root / "csv" / name).string(), text);
  std::vector<PictureFiles> pictures;
  for (std::size_t i = 0; i < results.maps.size(); ++i)
    pictures.push_back(write_pictures(results, i, (root / "pictures").string()));
  const ReportSummary summary = summarise(results);
  const std::string report = (root / "report.md").string();
  write_file_atomically(report, markdown_report(results, summary, pictures, command_line));
  return report;
}

}  // namespace drift::experiments
