/// The coldgas command line: size, select, simulate and sweep a cold-gas attitude-control system
/// (report INPE-3638). This file only parses the command line, sets up logging and turns the three
/// kinds of error into messages and exit statuses (docs/results-format.md):
///   0 success (a design that fails a criterion is a success), 2 bad input (scenario, key, value,
///   command line, an -o path that cannot be written), 3 no solution of the model, 4 numerical
///   failure, 1 anything else: a file or standard output that could not be written.

#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "models/errors.hpp"
#include "app/assess_run.hpp"
#include "cli/blowdown_command.hpp"
#include "cli/commands.hpp"
#include "cli/export_command.hpp"
#include "cli/montecarlo_command.hpp"
#include "cli/properties_command.hpp"
#include "cli/report_command.hpp"
#include "cli/optimize_command.hpp"
#include "io/output_file.hpp"
#include "scenario/scenario.hpp"

namespace {

constexpr int kExitBadInput = 2;
constexpr int kExitNoSolution = 3;
constexpr int kExitNumericalFailure = 4;
constexpr int kExitOtherFailure = 1;

constexpr int kMaxThreads = 4096;  // --threads

const char* const kExamples = R"(
Examples:
  coldgas size scenarios/default.toml
  coldgas size scenarios/default.toml --json
  coldgas size scenarios/default.toml --set design.thrust_N=1.2
  coldgas select scenarios/inpe3638/case*.toml
  coldgas simulate scenarios/default.toml -o run.h5
  coldgas sweep scenarios/default.toml --vary design.thrust_N=0.4:2.0:33 --vary design.stagnation_pressure_Pa=2e5:8e5:25 -o sweep.h5
  coldgas report scenarios/default.toml -o default_report.html

Exit status: 0 success (also when a design fails a criterion), 2 bad input (also an -o that is
not a regular file, or in a missing or read-only directory), 3 no solution of the model for the
given variables, 4 numerical failure, 1 a file or standard output that could not be written.
Scenario keys, units and ranges: docs/scenario-format.md; result fields: docs/results-format.md.)";

const char* const kSizeExamples = R"(
Examples:
  coldgas size scenarios/default.toml
  coldgas size scenarios/default.toml --json
  coldgas size scenarios/inpe3638/case02.toml --set model.equations=report-text
  coldgas size scenarios/default.toml --set design.stagnation_pressure_Pa=4e5 --set design.residual_fraction=0.03
  coldgas size scenarios/default.toml --set thrusters.valve_opening_time_s=0.003 --set thrusters.valve_closing_time_s=0.005 --set thrusters.min_on_time_s=0.02
  coldgas size scenarios/examples/timeline.toml   # a [[maneuver]] timeline: its propellant budget, and the load it needs

With valve ramps (thrusters.valve_opening_time_s, valve_closing_time_s) a jet commanded for t_1 flows
t_e = t_1 - t_o/2 + t_c/2 open; thrusters.min_on_time_s gives the minimum impulse bit (--json
minimum_impulse_bit_Ns). tank.leak_rate_scc_per_s (standard cm^3/s at the initial state, choked)
is carried in m_i (--json leaked_gas_kg).

With [[maneuver]] entries (slew, hold, detumble; docs/scenario-format.md) the load is sized from the
timeline's budget, m_i = (1 + margin) (sum + leak) / (1 - x_m), and the report adds the budget table (--json:
`budget`). `simulate`, `montecarlo` and `assess` fly a timeline; report, export, sweep, optimize and
select refuse it for now (exit 2, not yet: issue 21). thrusters.axes = 3 (the couples about each body axis) adds the three sets'
nozzle mass (--json thrusters_mass_kg).)";

const char* const kSelectExamples = R"(
Examples:
  coldgas select scenarios/inpe3638/case*.toml
  coldgas select scenarios/inpe3638/case*.toml --json --set limits.max_initial_pressure_Pa=210e5)";

const char* const kSimulateExamples = R"(
Examples:
  coldgas simulate scenarios/default.toml -o run.h5
  coldgas simulate scenarios/default.toml --json --set simulation.mass_flow=stagnation
  coldgas simulate scenarios/default.toml -o full.h5 --set simulation.output=full --set simulation.corrections=20
  coldgas simulate scenarios/default.toml --set thrusters.valve_opening_time_s=0.003 --set thrusters.valve_closing_time_s=0.005 --set simulation.control=closed_loop
  coldgas simulate scenarios/default.toml --json --set tank.leak_rate_scc_per_s=1e-3 --set as_built.leak_rate_scale=2
  coldgas simulate scenarios/examples/timeline_slews.toml --json   # a [[maneuver]] timeline of slews
  coldgas simulate scenarios/examples/copv_default.toml --set tank.heat_transfer=wall --set tank.wall_model=conduction
  tools/plot_pressure_decay.py run.h5 -o pressure.png --no-timeseries
Valve ramps are phases of each jet (its closing ramp past the close command), a timeline's slews',
holds' and detumbles' too; a jet the control ends (closed loop's braking, a detumble's) is held to
thrusters.min_on_time_s at least; a leak
(tank.leak_rate_scc_per_s) empties the tank in every phase, /corrections/leaked_gas_kg and --json
leaked_gas_kg say how much. A [[maneuver]] timeline's slews fly in time order, each at its entry's
t_1, angle and axis: one /corrections/ row per slew, and per entry the replay's gas against its closed
form (--json budget); its holds and detumbles fly on every body axis (/hold/, /detumble/), with
thrusters.layout = "explicit" on the nozzles whose torque r x d has a positive component along the
commanded torque (docs/scenario-format.md, "The thruster selection"). tank.wall_model = "conduction"
(with tank.heat_transfer = "wall") conducts through the wall's layers (the sized shell, a COPV's
liner and overwrap, or [[tank.wall_layer]]): the layers' cells reduced once per design to their slow
modes, the replay's states, the fast ones at their steady response (docs/scenario-format.md);
/corrections/ and /timeseries/ add its inner and outer surfaces. A correction not supported says
why: the report's "first not supported" line, --json first_unsupported (the closed loop's braking
against delta psi, the disturbance against the couples' torque). A gas.model = "reference" tank
gas that expands to its two-phase dome (never re-warmed) is no solution (exit 3), named.)";

const char* const kSweepExamples = R"(
Examples:
  coldgas sweep scenarios/default.toml --vary design.thrust_N=0.4:2.0:33 -o sweep.csv
  coldgas sweep scenarios/default.toml --vary design.thrust_N=0.4:2.0:33 --vary design.stagnation_pressure_Pa=2e5:8e5:25 -o sweep.h5
  coldgas sweep scenarios/default.toml --vary design.thrust_N=0.4:2.0:9 --json --threads 2 --no-progress
  mpirun -n 4 coldgas sweep scenarios/default.toml --vary design.thrust_N=0.4:2.0:1001 --vary design.stagnation_pressure_Pa=2e5:8e5:1001 -o sweep.h5)";

const char* const kMonteCarloExamples = R"(
Examples:
  coldgas montecarlo scenarios/montecarlo.toml --runs 10000 -o mc.h5
  coldgas montecarlo scenarios/montecarlo.toml --runs 2000 --seed 7 --json --no-progress
  coldgas montecarlo scenarios/montecarlo.toml --runs 1000 --set as_built.firing_time_error_s=0.01
  coldgas montecarlo scenarios/montecarlo.toml --seed 7 --run 42 -o run42.h5   # run 42's simulate file
  mpirun -n 4 coldgas montecarlo scenarios/montecarlo.toml --runs 100000 --threads 2 -o mc.h5
  tools/plot_montecarlo.py mc.h5 -o mc.png
A [[maneuver]] timeline: each run flies the whole timeline with the nominal sizing's budget; a run
supports it when every slew is supported and no hold or detumble ran out (else the entry that
failed first: /runs/failed_entry, the summary's count per entry); /runs/ adds end_gas_kg (against
the design's residual) and each kind's replay gas.)";

const char* const kOptimizeExamples = R"(
Without --free, the free keys are the nozzle variables the scenario gives, over their default ranges:
  design.thrust_N 0.4:2 N, design.stagnation_pressure_Pa 200000:800000 Pa,
  design.throat_diameter_m 0.0008:0.002 m, design.exit_diameter_m 0.01:0.1 m.
Examples:
  coldgas optimize scenarios/default.toml
  coldgas optimize scenarios/default.toml --json > optimum.json
  coldgas optimize scenarios/default.toml --free design.thrust_N=0.4:2.0 --objective total_mass_kg
  coldgas optimize scenarios/default.toml --set limits.max_tank_diameter_m=0.3
  tools/plot_sweep.py sweep.h5 --optimum optimum.json)";

/// An integer option parsed strictly: decimal digits only (a leading '-' for a signed type), within
/// [low, high]; a sign '+', spaces, a fraction, an exponent, hexadecimal, an empty text or a value
/// out of range are bad input naming the option, the text as given (in quotes) and the range as
/// integers. (CLI11's own conversion read "1e2" as 100, an empty text as 0, and clamped a value
/// beyond the type's range to its end.) The range is also said in --help.
template <typename T>
CLI::Option* AddIntegerOption(CLI::App& command, const std::string& name, T& value, const std::string& help,
                              T low, T high) {
  const std::string range = fmt::format("[{}, {}]", low, high);
  auto parse = [&value, name, range, low, high](const std::string& text) {
    T parsed{};
    const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), parsed);
    if (text.empty() || error != std::errc() || end != text.data() + text.size() || parsed < low || parsed > high) {
      throw CLI::ValidationError(fmt::format("{} \"{}\"", name, text), "expected an integer in " + range);
    }
    value = parsed;
  };
  return command.add_option_function<std::string>(name, parse, fmt::format("{}; an integer in {}", help, range))
      ->type_name("N");
}

/// --set KEY=VALUE, repeatable; each occurrence takes exactly one value.
void AddOverrideOption(CLI::App& command, std::vector<std::string>& overrides) {
  command
      .add_option("--set", overrides,
                  "Override a scenario key, e.g. --set design.thrust_N=1.2 (repeatable; checked as "
                  "the file is)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);
}

void AddJsonFlag(CLI::App& command, bool& json) {
  command.add_flag("--json", json, "Print one JSON object on standard output instead of the report");
}

/// Logs go to standard error, so that standard output holds only the report or the JSON.
void SetUpLogging(int verbosity, bool quiet) {
  auto logger = spdlog::stderr_color_mt("coldgas");
  logger->set_pattern("coldgas: %l: %v");
  spdlog::set_default_logger(logger);
  if (quiet) {
    spdlog::set_level(spdlog::level::err);
  } else if (verbosity >= 2) {
    spdlog::set_level(spdlog::level::trace);
  } else if (verbosity == 1) {
    spdlog::set_level(spdlog::level::debug);
  } else {
    spdlog::set_level(spdlog::level::info);
  }
}

void PrintError(const std::string& kind, const std::exception& error) {
  std::fflush(stdout);
  fmt::print(stderr, "coldgas: {}: {}\n", kind, error.what());
}

/// Everything written to standard output must have reached it: a report lost to a full disk or a
/// closed pipe is a failure (exit 1), not a success. Flushes it and checks every write since the
/// start (the stream's error flag is sticky).
int FinishStandardOutput(int status) {
  std::cout.flush();
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  if (flushed && std::cout && !std::ferror(stdout)) return status;
  fmt::print(stderr, "coldgas: error: cannot write standard output{}\n",
             error != 0 ? fmt::format(": {}", std::strerror(error)) : "");
  return status == 0 ? kExitOtherFailure : status;
}

// AddressSanitizer: GCC says so with __SANITIZE_ADDRESS__, clang with __has_feature only.
#if defined(__SANITIZE_ADDRESS__)
#define COLDGAS_ADDRESS_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define COLDGAS_ADDRESS_SANITIZER 1
#endif
#endif

// The heap range advised to use huge pages (BackTheHeapWithHugePages), 0 0 when none.
std::uintptr_t g_huge_heap_begin = 0;
std::uintptr_t g_huge_heap_end = 0;

/// The heap on transparent huge pages (issue 24). A process's first touch of each 4 KiB page of
/// memory is a page fault, and on the build machine (a virtual machine) one costs ~10 us: the
/// ~600 heap pages that simulate -o of the default touches (HDF5's objects and its 512 KiB
/// metadata-cache index, zlib's state, the columns) cost more than its replay. With THP "madvise"
/// (Debian's default) a 2 MiB page is one fault. So large blocks come from the heap too (not
/// mmap), the heap grows in steps of kHeapStep_bytes, and its free top, moved just below a 2 MiB
/// boundary by a block that is never touched (brk starts at a random address), is advised to use
/// huge pages before anything writes to it (a page written before would keep its 2 MiB on small
/// pages). Where THP is off or not Linux's, madvise fails and nothing else changes (bench/
/// process_bench.sh: what it bought). Not in sanitizer builds: their allocator is not glibc's.
/// Called once, at the start.
void BackTheHeapWithHugePages() {
#if !defined(COLDGAS_ADDRESS_SANITIZER) && defined(M_TOP_PAD) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHugePage_bytes = std::uintptr_t{2} << 20;
  constexpr std::size_t kHeapStep_bytes = std::size_t{32} << 20;
  constexpr std::uintptr_t kChunkHeader_bytes = 2 * sizeof(std::size_t);  // glibc's malloc
  mallopt(M_MMAP_THRESHOLD, static_cast<int>(kHeapStep_bytes));
  mallopt(M_TRIM_THRESHOLD, static_cast<int>(2 * kHeapStep_bytes));
  mallopt(M_TOP_PAD, static_cast<int>(kHeapStep_bytes));
  const auto heap_end = [] { return reinterpret_cast<std::uintptr_t>(sbrk(0)); };
  const std::uintptr_t top = heap_end() - mallinfo2().keepcost;  // the free top chunk
  // Past the break: the block below makes the heap grow by kHeapStep_bytes and ends where the
  // new top's header sits in the last small page under the boundary.
  const std::uintptr_t boundary = (heap_end() + (64 << 10) + kHugePage_bytes - 1) & ~(kHugePage_bytes - 1);
  static void* const untouched = std::malloc(boundary - 2 * kChunkHeader_bytes - top - sizeof(std::size_t));
  const std::uintptr_t end = heap_end() & ~(kHugePage_bytes - 1);
  if (reinterpret_cast<std::uintptr_t>(untouched) == top + kChunkHeader_bytes && end > boundary &&
      madvise(reinterpret_cast<void*>(boundary), end - boundary, MADV_HUGEPAGE) == 0) {
    g_huge_heap_begin = boundary;
    g_huge_heap_end = end;
  }
#endif
}

/// The heap's pages not touched yet back on 4 KiB pages (the ones touched stay as they are).
void PutTheRestOfTheHeapOnSmallPages() {
#if defined(MADV_NOHUGEPAGE)
  if (g_huge_heap_end > g_huge_heap_begin) {
    madvise(reinterpret_cast<void*>(g_huge_heap_begin), g_huge_heap_end - g_huge_heap_begin, MADV_NOHUGEPAGE);
  }
#endif
}

int Run(int argc, char** argv) {
  CLI::App app{"coldgas: sizing (report INPE-3638, ch. 2-4) and time-domain mission replay of "
               "cold-gas attitude-control systems for satellites.",
               "coldgas"};
  app.set_version_flag("--version", std::string("coldgas ") + COLDGAS_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // -v and -q are accepted after the subcommand too

  int verbosity = 0;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbosity, "More log messages on standard error (-vv: all)");
  app.add_flag("-q,--quiet", quiet, "Only errors on standard error");

  coldgas::ScenarioArgs scenario_args;
  std::vector<std::string> select_paths;
  std::string output_path;
  coldgas::SweepArgs sweep_args;
  coldgas::OptimizeArgs optimize_args;
  coldgas::MonteCarloArgs montecarlo_args;
  bool no_progress = false;

  CLI::App* size = app.add_subcommand("size", "Size the design of one scenario (report ch. 4) and report it");
  size->add_option("scenario", scenario_args.path, "The scenario file (TOML)")->type_name("FILE")->required();
  AddJsonFlag(*size, scenario_args.json);
  AddOverrideOption(*size, scenario_args.overrides);
  size->footer(kSizeExamples);

  CLI::App* select = app.add_subcommand(
      "select", "Size several scenarios and compare them: criteria passed, cost, the cheapest that passes");
  select->add_option("scenarios", select_paths, "The scenario files (TOML)")->type_name("FILE")->required();
  AddJsonFlag(*select, scenario_args.json);
  std::string select_objective = "total_cost";
  select->add_option("--objective", select_objective, "What ranks the designs that pass (default total_cost)")
      ->type_name("total_cost|total_mass_kg");
  AddOverrideOption(*select, scenario_args.overrides);
  select->footer(kSelectExamples);

  CLI::App* simulate = app.add_subcommand(
      "simulate", "Size one scenario, then replay its mission correction by correction in time");
  simulate->add_option("scenario", scenario_args.path, "The scenario file (TOML)")->type_name("FILE")->required();
  simulate->add_option("-o,--output", output_path, "Write the result file (HDF5, .h5)")->type_name("FILE");
  AddJsonFlag(*simulate, scenario_args.json);
  AddOverrideOption(*simulate, scenario_args.overrides);
  simulate->add_flag("--no-progress", no_progress, "No progress bar on standard error");
  simulate->footer(kSimulateExamples);

  CLI::App* sweep = app.add_subcommand(
      "sweep", "Size a grid of designs around one scenario, varying one or two keys");
  sweep->add_option("scenario", sweep_args.scenario.path, "The scenario file (TOML)")->type_name("FILE")->required();
  sweep->add_option("--vary", sweep_args.vary,
                    "A key and its grid: LO to HI in N points, e.g. design.thrust_N=0.4:2.0:33 (once or twice)")
      ->type_name("KEY=LO:HI:N")
      ->required()
      ->allow_extra_args(false);
  sweep->add_option("-o,--output", sweep_args.output_path, "Write the grid (.h5 or .csv)")->type_name("FILE");
  sweep->add_option("--objective", sweep_args.objective, "What ranks the feasible points (default total_cost)")
      ->type_name("total_cost|total_mass_kg");
  AddIntegerOption(*sweep, "--threads", sweep_args.threads, "Worker threads (0: all cores)", 0, kMaxThreads);
  sweep->add_flag("--no-progress", no_progress, "No progress bar on standard error");
  AddJsonFlag(*sweep, sweep_args.scenario.json);
  AddOverrideOption(*sweep, sweep_args.scenario.overrides);
  sweep->footer(kSweepExamples);

  CLI::App* optimize = app.add_subcommand(
      "optimize", "Find the cheapest design of a box of scenario keys that passes every criterion in force");
  optimize->add_option("scenario", optimize_args.scenario.path, "The scenario file (TOML)")->type_name("FILE")->required();
  optimize->add_option("--free", optimize_args.free,
                       "A free key and its bounds, e.g. design.thrust_N=0.4:2.0 (repeatable; default below)")
      ->type_name("KEY=LO:HI")
      ->allow_extra_args(false);
  optimize->add_option("--objective", optimize_args.objective, "What to minimise")
      ->type_name("total_cost|total_mass_kg");
  AddIntegerOption(*optimize, "--grid", optimize_args.grid_points,
                   fmt::format("Coarse-grid points per axis (0: 33, 13, 7, ... for 1, 2, 3, ... free keys; at most {} "
                               "points in all)",
                               coldgas::kMaxGridPoints),
                   0, 1000);
  AddIntegerOption(*optimize, "--starts", optimize_args.starts, "COBYLA runs from the grid's best points", 1, 100);
  AddIntegerOption(*optimize, "--threads", optimize_args.threads, "Worker threads (0: all cores)", 0, kMaxThreads);
  AddJsonFlag(*optimize, optimize_args.scenario.json);
  AddOverrideOption(*optimize, optimize_args.scenario.overrides);
  optimize->footer(kOptimizeExamples);

  CLI::App* montecarlo = app.add_subcommand(
      "montecarlo", "Replay the as-built system N times under the scenario's [[dispersion]] entries");
  montecarlo->add_option("scenario", montecarlo_args.scenario.path, "The scenario file (TOML)")
      ->type_name("FILE")
      ->required();
  AddIntegerOption(*montecarlo, "--runs", montecarlo_args.runs, "How many runs (or --run)", 1LL,
                   coldgas::kMaxMonteCarloRuns);
  AddIntegerOption(*montecarlo, "--run", montecarlo_args.run,
                   "Replay run I alone, as simulate does: its report or JSON, and with -o its simulate result file "
                   "(the run's dispersed values set, the nominal sizing)",
                   0LL, coldgas::kMaxMonteCarloRuns - 1)
      ->type_name("I");
  AddIntegerOption(*montecarlo, "--seed", montecarlo_args.seed, "The seed: run i's numbers come from (seed, i) alone",
                   std::uint64_t{0}, std::numeric_limits<std::uint64_t>::max())
      ->type_name("S");
  montecarlo->add_option("-o,--output", montecarlo_args.output_path,
                         "Write the runs and the summary (HDF5, .h5); with --run, the run's simulate result file")
      ->type_name("FILE");
  AddIntegerOption(*montecarlo, "--threads", montecarlo_args.threads, "Worker threads per process (0: all cores)", 0,
                   kMaxThreads);
  montecarlo->add_flag("--no-progress", no_progress, "No progress bar on standard error");
  AddJsonFlag(*montecarlo, montecarlo_args.scenario.json);
  AddOverrideOption(*montecarlo, montecarlo_args.scenario.overrides);
  montecarlo->footer(kMonteCarloExamples);

  coldgas::ScenarioArgs assess_args;
  CLI::App* assess = app.add_subcommand(
      "assess", "Replay the sized design under each departure from the report's physics alone, then all together");
  assess->add_option("scenario", assess_args.path, "The scenario file (TOML)")->type_name("FILE")->required();
  AddJsonFlag(*assess, assess_args.json);
  AddOverrideOption(*assess, assess_args.overrides);
  // The rows from the table the command replays (studies/assess.hpp), so the help names each.
  assess->footer(fmt::format(R"(
Rows: {}.
Each: corrections supported, gas left and tank pressure at correction N_c, and the initial load that
supports exactly N_c. A [[maneuver]] timeline: each row flies the whole timeline once (slews
supported, completed or the entry that failed, the gas at its end against m_f, each kind's gas; no
load for exactly N_c); the valve ramps' row flies its slews, holds and detumbles with the ramps
(not applicable, saying why, where in open loop a slew's closing ramp outlasts its coast).
Examples:
  coldgas assess scenarios/default.toml
  coldgas assess scenarios/default.toml --json)", coldgas::AssessRowsText()));

  coldgas::ExportArgs export_args;
  CLI::App* export_command = app.add_subcommand(
      "export", "Write the design as a GMAT script fragment, or a Basilisk Python module or JSON thruster description");
  export_command->add_option("target", export_args.target, "The receiving tool")
      ->type_name("gmat|basilisk")
      ->required()
      ->check(CLI::IsMember({"gmat", "basilisk"}));
  export_command->add_option("scenario", export_args.scenario.path, "The scenario file (TOML)")->type_name("FILE")->required();
  export_command->add_option("-o,--output", export_args.output_path, "Write to FILE (.script for GMAT; .py or .json for "
                             "Basilisk) instead of standard output")->type_name("FILE");
  export_command->add_option("--format", export_args.format, "basilisk only: python (a module that adds the thrusters "
                             "through Basilisk's thrusterFactory) or json; default: python for -o *.py, else json")
      ->type_name("python|json")
      ->check(CLI::IsMember({"python", "json"}));
  AddOverrideOption(*export_command, export_args.scenario.overrides);
  export_command->footer(R"(
Examples:
  coldgas export gmat scenarios/default.toml -o coldgas.script
  coldgas export basilisk scenarios/default.toml -o coldgas_thrusters.py
  coldgas export basilisk scenarios/default.toml -o thruster.json
gmat: a ChemicalTank and the ChemicalThrusters of one jet (a couple, opposite directions), whose C1..C16 and
K1..K16 are coldgas's thrust and Isp below the regulator dropout exactly, in GMAT's form; the header shows how
to #Include it, attach it to a Spacecraft and a FiniteBurn, and set the tank's Pressure below the dropout mass.
basilisk: thrusters for simIncludeThruster.thrusterFactory().create('Blank_Thruster', ...), the fuel tank's
propMassInit, and blow-down polynomials in the tank's fuel mass (fitted to the replay) for below the dropout
mass. Each file says the form it follows, its range and (for a fit) its worst residual.)");

  coldgas::BlowdownArgs blowdown_args;
  CLI::App* blowdown = app.add_subcommand(
      "blowdown", "Discharge a vessel through an orifice in time ([blowdown]); --calibrate fits C_d to a measured pressure");
  blowdown->add_option("scenario", blowdown_args.scenario.path, "The scenario file (TOML)")->type_name("FILE")->required();
  blowdown->add_option("-o,--output", blowdown_args.output_path, "Write the time series (HDF5, .h5)")->type_name("FILE");
  blowdown->add_option("--calibrate", blowdown_args.calibrate_path,
                       "Fit the discharge coefficient to a measured pressure series (CSV: time_s,pressure_Pa), "
                       "then run with it")
      ->type_name("MEASURED.csv");
  AddJsonFlag(*blowdown, blowdown_args.scenario.json);
  AddOverrideOption(*blowdown, blowdown_args.scenario.overrides);
  blowdown->add_flag("--no-progress", no_progress, "No progress bar on standard error");
  blowdown->footer(R"(
Examples:
  coldgas blowdown scenarios/validation/haque1992_I1.toml -o i1.h5
  coldgas blowdown scenarios/validation/haque1992_I1.toml --calibrate tests/data/haque1992_I1_pressure.csv --json
  coldgas blowdown scenarios/validation/haque1992_I1.toml --set blowdown.heat_transfer=adiabatic
  coldgas blowdown scenarios/validation/haque1992_I1.toml --set blowdown.wall_model=conduction
  coldgas blowdown scenarios/validation/kit_helium_typeIV.toml --calibrate tests/data/kit_helium_typeIV_pressure.csv
  tools/plot_blowdown.py i1.h5 --measured tests/data/haque1992_I1.json -o i1.png
The wall: lumped, or its [[blowdown.wall_layer]] layers with 1-D conduction (blowdown.wall_model).
The orifice: the perfect gas's nozzle with the real p_0, rho_0 (HydDown's), or the real gas's isentropic
nozzle (blowdown.orifice = "real_gas").
The gas read through a thermocouple (a lumped sheath or bead in natural convection, its lag from its size):
blowdown.gas_sensor = "sheath" | "bead", blowdown.gas_sensor_diameter_m; /timeseries/gas_temperature_sensor_K.
The [blowdown] keys: docs/scenario-format.md; the file: docs/results-format.md, "The blowdown file".)");

  coldgas::PropertiesArgs properties_args;
  CLI::App* properties = app.add_subcommand(
      "properties", "The reference equation of state's properties of a gas at (p, T), and its viscosity and conductivity");
  properties->add_option("gas", properties_args.gas, "The gas")->type_name("nitrogen|helium|argon")->required();
  properties->add_option("--pressure-Pa", properties_args.pressure_Pa, "The pressure, Pa")->type_name("P")->required();
  properties->add_option("--temperature-K", properties_args.temperature_K, "The temperature, K")
      ->type_name("T")
      ->required();
  AddJsonFlag(*properties, properties_args.json);
  properties->footer(R"(
Examples:
  coldgas properties nitrogen --pressure-Pa 150e5 --temperature-K 288
  coldgas properties helium --pressure-Pa 1e6 --temperature-K 20 --json
u, h and s are those of each equation's reference state, which the output names (only their
differences have a meaning). A state outside the equation's validity is no solution (exit 3).)");

  coldgas::ReportArgs report_args;
  CLI::App* report = app.add_subcommand(
      "report", "Write the design report of one scenario: one self-contained HTML file (sizing, criteria, replay, plots, studies)");
  report->add_option("scenario", report_args.scenario.path, "The scenario file (TOML)")->type_name("FILE")->required();
  report->add_option("-o,--output", report_args.output_path,
                     "Write the report here (default: NAME_report.html in the current directory, NAME the scenario "
                     "file's name without .toml)")
      ->type_name("REPORT.html");
  AddIntegerOption(*report, "--runs", report_args.runs,
                   "Monte Carlo runs when the scenario has [[dispersion]] entries (default 200; 0: none)", 0LL,
                   coldgas::kMaxMonteCarloRuns);
  AddIntegerOption(*report, "--seed", report_args.seed, "The Monte Carlo's seed (default 1)", std::uint64_t{0},
                   std::numeric_limits<std::uint64_t>::max())
      ->type_name("S");
  AddIntegerOption(*report, "--threads", report_args.threads, "Worker threads (0: all cores)", 0, kMaxThreads);
  report->add_option("--free", report_args.free,
                     "The optimum's box as optimize's --free: a key and its bounds (repeatable; default: optimize's "
                     "default box, which the page names)")
      ->type_name("KEY=LO:HI")
      ->allow_extra_args(false);
  bool no_studies = false;
  report->add_flag("--no-studies", no_studies,
                   "Leave out the assessment, the optimum and the Monte Carlo (each section then names its command)");
  AddOverrideOption(*report, report_args.scenario.overrides);
  report->footer(R"(
The page: the given data, the sizing and its station table, the criteria with their margins and drivers,
the warnings, the replay's verdict, the pressure-decay, one-correction and tank-state plots (inline SVG),
what each of the report's assumptions costs (coldgas assess), the optimum of a box (coldgas optimize: its
default box, or that of --free; the page says which, and whether the scenario's design lies outside it)
and, with [[dispersion]] entries, a Monte Carlo summary. Nothing in it refers outside the file.
Examples:
  coldgas report scenarios/default.toml                       # writes default_report.html
  coldgas report scenarios/montecarlo.toml -o mc_report.html --runs 500
  coldgas report scenarios/default.toml -o quick.html --no-studies
  coldgas report scenarios/default.toml --free design.thrust_N=0.4:4 --free design.stagnation_pressure_Pa=2e5:8e5)");

  app.footer(kExamples);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // --help and --version end here with status 0; a usage error is bad input.
    if (error.get_exit_code() == 0) return app.exit(error);
    fmt::print(stderr, "coldgas: error: {}\nRun 'coldgas --help' or 'coldgas SUBCOMMAND --help' for usage.\n",
               error.what());
    return kExitBadInput;
  }

  SetUpLogging(verbosity, quiet);
  // Not for the studies of thousands of replays: their page faults are spread over seconds, and
  // their memory a run is held to a bound (issue 20) that 2 MiB pages would round.
  if (montecarlo->parsed() || sweep->parsed()) PutTheRestOfTheHeapOnSmallPages();
  try {
    if (size->parsed()) return coldgas::RunSize(scenario_args);
    if (select->parsed()) return coldgas::RunSelect(select_paths, scenario_args.overrides, scenario_args.json, select_objective);
    if (simulate->parsed()) {
      coldgas::CheckOutputPath(output_path);
      scenario_args.progress = !no_progress;
      return coldgas::RunSimulate(scenario_args, output_path);
    }
    if (optimize->parsed()) return coldgas::RunOptimize(optimize_args);
    if (assess->parsed()) return coldgas::RunAssess(assess_args);
    if (export_command->parsed()) {
      coldgas::CheckOutputPath(export_args.output_path);
      return coldgas::RunExport(export_args);
    }
    if (properties->parsed()) return coldgas::RunProperties(properties_args);
    if (report->parsed()) {
      report_args.studies = !no_studies;
      return coldgas::RunReport(report_args);
    }
    if (blowdown->parsed()) {
      coldgas::CheckOutputPath(blowdown_args.output_path);
      blowdown_args.scenario.progress = !no_progress;
      return coldgas::RunBlowdownCommand(blowdown_args);
    }
    if (montecarlo->parsed()) {
      coldgas::CheckOutputPath(montecarlo_args.output_path);
      montecarlo_args.progress = !no_progress;
      montecarlo_args.scenario.progress = !no_progress;  // --run: simulate's bar
      return coldgas::RunMonteCarlo(montecarlo_args);
    }
    coldgas::CheckOutputPath(sweep_args.output_path);
    sweep_args.progress = !no_progress;
    return coldgas::RunSweep(sweep_args);
  } catch (const coldgas::ScenarioError& error) {
    PrintError("error", error);
    return kExitBadInput;
  } catch (const coldgas::OutputPathError& error) {
    PrintError("error", error);
    return kExitBadInput;
  } catch (const coldgas::NoSolutionError& error) {
    PrintError("no solution", error);
    return kExitNoSolution;
  } catch (const coldgas::NumericalError& error) {
    PrintError("numerical failure", error);
    return kExitNumericalFailure;
  } catch (const std::exception& error) {
    PrintError("error", error);
    return kExitOtherFailure;
  }
}

}  // namespace

int main(int argc, char** argv) {
  coldgas::RemoveTemporariesOnSignals();  // SIGINT, SIGTERM, SIGHUP during a write leave no .tmp
  coldgas::IgnoreFileSizeSignal();        // past ulimit -f a write fails (exit 1), no .tmp left
  coldgas::SkipHdf5CloseAtExit();         // every file is closed before its rename
  BackTheHeapWithHugePages();             // fewer page faults
  return FinishStandardOutput(Run(argc, argv));
}
