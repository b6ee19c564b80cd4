#pragma once
/// The design report of `coldgas report`: one self-contained HTML file a reviewer can read
/// (issue 14 sec. 6). Pure functions from the results to a string: the command
/// (cli/report_command.cpp) computes, this writes. The page references nothing outside
/// itself (no URL, no file: the styles inline, the plots inline SVG from io/svg_plot.hpp);
/// every text from the scenario is escaped. Its sections, each an element with an id:
///   given         the scenario's values (the main inputs, every numeric key, the scenario text)
///   sizing        the global values and the station table
///   criteria      the criteria with their margins and, for a failing one, its driver
///   warnings      likely unit slips and the physics the numbers rest on (SizingWarnings)
///   replay        the replay's verdict: corrections supported against N_c, how it ended
///   pressure-decay, correction, tank-state   the three plots
///   assessment    what each of the report's assumptions costs (coldgas assess)
///   montecarlo    the Monte Carlo summary ([[dispersion]]), or the command that gives it
///   optimum       the cheapest passing design of a box (coldgas optimize's default, or --free's), which it names

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "models/sizing.hpp"
#include "sim/mission.hpp"
#include "sim/records.hpp"
#include "studies/assess.hpp"
#include "studies/montecarlo.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

/// The replay as the report shows it: the verdict, every correction's row, and the time series
/// of the first and of the last correction replayed (each with its rest, simulation.output = "full").
struct ReportReplay {
  sim::MissionResult result;
  std::vector<sim::CorrectionRecord> corrections;
  std::vector<sim::Sample> first_correction;
  std::vector<sim::Sample> last_correction;
  double wall_time_s = 0.0;
};

struct ReportMonteCarlo {
  std::size_t runs = 0;
  std::uint64_t seed = 1;
  studies::MonteCarloSummary summary;
  studies::RunOutcome nominal;
  double wall_time_s = 0.0;
};

/// One active criterion at the optimum and what relaxing its limit is worth.
struct ReportShadowPrice {
  std::string criterion;
  std::string limit_key;
  std::string limit_unit;
  double d_objective_d_limit = 0.0;
};

struct ReportOptimum {
  std::string objective_name;                              // "total_cost" or "total_mass_kg"
  double objective = 0.0;
  std::optional<double> scenario_objective;                // the scenario's own design, if it solves
  std::vector<std::pair<std::string, double>> free_values;  // key, value at the optimum (file unit)
  std::vector<std::string> box;                            // "design.thrust_N in [0.4, 2]"
  bool default_box = true;                                 // optimize's default box (no --free)
  std::vector<std::string> outside_box;                    // the scenario's own values outside the box: "design.thrust_N = 3"
  std::vector<std::string> active;
  std::vector<ReportShadowPrice> prices;
  double wall_time_s = 0.0;
};

/// A study the report may include: its result, or why it is left out and which command gives it.
template <typename Result>
struct ReportStudy {
  std::optional<Result> result;
  std::string note;  // left out: why, and the command; included: "" or a remark
};

struct ReportInputs {
  const Scenario* scenario = nullptr;
  const SizingResult* design = nullptr;
  std::vector<std::string> warnings;  // SizingWarnings
  ReportReplay replay;
  ReportStudy<studies::Assessment> assessment;
  double assessment_wall_time_s = 0.0;
  ReportStudy<ReportMonteCarlo> montecarlo;
  ReportStudy<ReportOptimum> optimum;
  std::string version;      // coldgas's
  std::string created_utc;  // ISO 8601
};

/// The section ids, in order (the tests check each is present).
const std::vector<std::string>& ReportSectionIds();

/// The whole page.
std::string HtmlReport(const ReportInputs& inputs);

}  // namespace coldgas
