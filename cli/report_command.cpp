// coldgas report: size, replay and study one scenario and write its design report as one
// self-contained HTML file (cli/report_command.hpp, io/html_report.hpp).
#include "app/arguments.hpp"
#include "cli/report_command.hpp"

#include <chrono>
#include <ctime>
#include <exception>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "models/errors.hpp"
#include "models/sizing.hpp"
#include "io/html_report.hpp"
#include "io/output_file.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_schema.hpp"
#include "io/sizing_report.hpp"

namespace coldgas {

std::string DefaultReportPath(const std::string& scenario_path) {
  return std::filesystem::path(scenario_path).stem().string() + "_report.html";
}

int RunReport(const ReportArgs& args) {
  CheckIntegerArgument(kReportRunsArgument, ArgumentSource::kCommandLine, args.runs);
  CheckIntegerArgument(kThreadsArgument, ArgumentSource::kCommandLine, args.threads);
  const std::string output_path = args.output_path.empty() ? DefaultReportPath(args.scenario.path) : args.output_path;
  CheckOutputPath(output_path);
  const auto start = std::chrono::steady_clock::now();
  const std::string html = HtmlReport(RunReport({{args.scenario.path, std::nullopt, args.scenario.overrides}, args.runs,
                                                 args.seed, args.threads, args.studies, args.free}));
  TemporaryFile file(output_path);
  WriteTextFile(file, html);
  file.Commit();
  spdlog::info("wrote {} ({:.1f} KB) in {:.2f} s", output_path, html.size() / 1024.0,
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  std::cout << output_path << "\n";
  return 0;
}

}  // namespace coldgas
