// The Python module `coldgas` (issue 13 item 1): the command line's size, simulate and sweep as
// functions returning the same JSON objects as dicts, with the replay's tables as numpy arrays
// named as the HDF5 datasets (docs/results-format.md). Scenarios are read by the same loader, so
// bad input raises coldgas.ScenarioError with the command line's message. Every function calls
// the application layer the command line calls (app/: the pipelines, their JSON objects, the
// exports, the integer arguments' ranges) and io/, never cli/ (issue 25), so the
// two front ends cannot drift.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "models/errors.hpp"
#include "models/sizing.hpp"
#include "sim/records.hpp"
#include "sim/recorder.hpp"
#include "app/assess_run.hpp"
#include "io/assess_report.hpp"
#include "app/blowdown_run.hpp"
#include "io/blowdown_file.hpp"
#include "io/blowdown_json.hpp"
#include "app/exports.hpp"
#include "app/montecarlo_run.hpp"
#include "io/export_text.hpp"
#include "io/montecarlo_json.hpp"
#include "app/optimize_run.hpp"
#include "io/optimize_report.hpp"
#include "io/properties_json.hpp"
#include "app/report_run.hpp"
#include "io/html_report.hpp"
#include "io/simulate_json.hpp"
#include "app/simulate_run.hpp"
#include "app/size_run.hpp"
#include "app/sweep_run.hpp"
#include "io/sweep_summary.hpp"
#include "io/output_file.hpp"
#include "io/result_file.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_schema.hpp"
#include "io/sizing_fields.hpp"
#include "io/sizing_report.hpp"
#include "python/arguments.hpp"

namespace py = pybind11;

namespace coldgas {
namespace {

/// The tag of coldgas.Error, the base of the three error types below.
struct PythonError {};

/// The name a scenario given as TOML text carries in messages and in Scenario::path.
constexpr const char* kTextScenarioName = "<string>";

/// A JSON value as the Python value json.loads would give.
py::object ToPython(const nlohmann::json& json) {
  switch (json.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(json.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(json.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(json.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: {
      const double value = json.get<double>();
      return std::isfinite(value) ? py::object(py::float_(value)) : py::none();  // dump() writes null
    }
    case nlohmann::json::value_t::string: return python::Text(json.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& item : json) list.append(ToPython(item));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, value] : json.items()) dict[python::Text(key)] = ToPython(value);
      return dict;
    }
    default: return py::none();  // binary, discarded: never in coldgas's JSON
  }
}

/// set={"design.thrust_N": 1.2, ...} as the --set KEY=VALUE strings, in the dict's order. Floats
/// as Python's repr (shortest round trip, valid TOML), booleans as true / false, strings as given
/// (their bytes, surrogateescape: the loader refuses what is not UTF-8, python/arguments.hpp).
std::vector<std::string> Overrides(const py::object& set) {
  std::vector<std::string> overrides;
  if (set.is_none()) return overrides;
  if (!py::isinstance<py::dict>(set)) throw py::type_error("set= takes a dict of scenario keys to values");
  for (const auto& [key, value] : set.cast<py::dict>()) {
    std::string text;
    if (py::isinstance<py::bool_>(value)) {
      text = value.cast<bool>() ? "true" : "false";
    } else if (py::isinstance<py::str>(value)) {
      text = python::EncodedText(value);
    } else if (py::isinstance<py::float_>(value)) {
      text = py::repr(value).cast<std::string>();
    } else if (py::hasattr(value, "__index__")) {  // int, numpy integers
      text = py::str(py::int_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
    } else if (py::hasattr(value, "__float__")) {  // numpy floats that are not Python floats
      text = py::repr(py::float_(py::reinterpret_borrow<py::object>(value))).cast<std::string>();
    } else {
      throw py::type_error(fmt::format("set=: the value of '{}' must be a number, a boolean or a string",
                                       python::Repr(key)));
    }
    overrides.push_back(python::EncodedText(py::str(key)) + "=" + text);
  }
  return overrides;
}

/// A path (str, bytes or os.PathLike, python/arguments.hpp) is loaded from its file; a str that is
/// not a file and holds a line break or a '=' is TOML text.
/// `blowdown`: the same for a ground-test file ([blowdown], coldgas blowdown's loader).
Scenario ReadScenario(const py::object& scenario, const std::vector<std::string>& overrides, bool blowdown = false) {
  const auto load = blowdown ? &LoadBlowdownScenario : &LoadScenario;
  if (py::isinstance<py::str>(scenario)) {
    const std::string text = python::EncodedText(scenario);
    const bool toml = text.find('\n') != std::string::npos || text.find('=') != std::string::npos;
    std::error_code error;
    if (toml && !std::filesystem::is_regular_file(text, error)) {
      return blowdown ? ParseBlowdownScenario(text, kTextScenarioName, overrides)
                      : ParseScenario(text, kTextScenarioName, overrides);
    }
  }
  return load(python::PathArgument(scenario, "scenario"), overrides);
}

/// The same choice of file or TOML text as ReadScenario, as the app layer's ScenarioSource
/// (app/simulate_run.hpp), for the pipelines the command line shares.
ScenarioSource SourceOf(const py::object& scenario, std::vector<std::string> overrides) {
  if (py::isinstance<py::str>(scenario)) {
    const std::string text = python::EncodedText(scenario);
    const bool toml = text.find('\n') != std::string::npos || text.find('=') != std::string::npos;
    std::error_code error;
    if (toml && !std::filesystem::is_regular_file(text, error)) return {kTextScenarioName, text, std::move(overrides)};
  }
  return {python::PathArgument(scenario, "scenario"), std::nullopt, std::move(overrides)};
}

template <typename Record>
py::dict Table(std::span<const sim::RecordField<Record>> fields, const std::vector<Record>& rows) {
  py::dict table;
  for (const auto& field : fields) {
    const auto column = [&]<typename T>(T) {
      py::array_t<T> array(static_cast<py::ssize_t>(rows.size()));
      auto out = array.template mutable_unchecked<1>();
      for (std::size_t i = 0; i < rows.size(); ++i) out(static_cast<py::ssize_t>(i)) = static_cast<T>(field.value(rows[i]));
      return array;
    };
    switch (field.type) {
      case sim::ColumnType::kReal: table[field.name] = column(double{}); break;
      case sim::ColumnType::kInt8: table[field.name] = column(std::int8_t{}); break;
      case sim::ColumnType::kInt32: table[field.name] = column(std::int32_t{}); break;
      case sim::ColumnType::kInt64: table[field.name] = column(std::int64_t{}); break;
    }
  }
  return table;
}

/// Keeps every row in memory for the arrays and passes it on to the result file, if any.
class CollectingRecorder final : public sim::MissionRecorder {
 public:
  explicit CollectingRecorder(sim::MissionRecorder* file) : file_(file) {}
  void OnCorrection(const sim::CorrectionRecord& row) override {
    corrections.push_back(row);
    if (file_) file_->OnCorrection(row);
  }
  void OnEvent(const sim::EventRecord& event) override {
    events.push_back(event);
    if (file_) file_->OnEvent(event);
  }
  void OnSample(const sim::Sample& sample) override {
    samples.push_back(sample);
    if (file_) file_->OnSample(sample);
  }
  void OnActivity(const sim::ActivityOutcome& outcome) override {
    if (outcome.kind == ManeuverKind::kHold) hold_days.insert(hold_days.end(), outcome.days.begin(), outcome.days.end());
    if (outcome.kind == ManeuverKind::kDetumble) detumbles.push_back(outcome);
    if (file_) file_->OnActivity(outcome);
  }
  std::vector<sim::CorrectionRecord> corrections;
  std::vector<sim::HoldDayRow> hold_days;         // a timeline's holds: the /hold/ rows
  std::vector<sim::ActivityOutcome> detumbles;    // and detumbles: the /detumble/ rows
  std::vector<sim::EventRecord> events;
  std::vector<sim::Sample> samples;

 private:
  sim::MissionRecorder* file_;
};

py::dict Blowdown(const py::object& scenario_arg, const py::object& set, const py::object& calibrate_arg,
                  const py::object& path_arg) {
  const Scenario scenario = ReadScenario(scenario_arg, Overrides(set), true);
  const std::string calibrate_path = python::OptionalPathArgument(calibrate_arg, "calibrate");
  const std::string output_path = python::OptionalPathArgument(path_arg, "path");
  CheckOutputPath(output_path);
  BlowdownRun run;
  {
    py::gil_scoped_release release;  // the runs touch no Python object
    run = RunScenarioBlowdown(scenario, calibrate_path, ReadPressureSeries);
  }
  if (!output_path.empty()) WriteBlowdownHdf5({&scenario, &run.params, &run.result, run.calibration}, output_path);
  py::dict dict = ToPython(BlowdownJson(scenario, run, output_path));
  // The /timeseries/ datasets of the blowdown file, by the same names.
  const auto& samples = run.result.samples;
  const auto column = [&](double sim::BlowdownSample::*member) {
    py::array_t<double> array(static_cast<py::ssize_t>(samples.size()));
    auto out = array.mutable_unchecked<1>();
    for (std::size_t i = 0; i < samples.size(); ++i) out(static_cast<py::ssize_t>(i)) = samples[i].*member;
    return array;
  };
  py::dict timeseries;
  timeseries["time_s"] = column(&sim::BlowdownSample::time_s);
  timeseries["pressure_Pa"] = column(&sim::BlowdownSample::pressure_Pa);
  timeseries["gas_temperature_K"] = column(&sim::BlowdownSample::gas_temperature_K);
  timeseries["wall_temperature_K"] = column(&sim::BlowdownSample::wall_temperature_K);
  timeseries["gas_mass_kg"] = column(&sim::BlowdownSample::gas_mass_kg);
  timeseries["mass_flow_kg_per_s"] = column(&sim::BlowdownSample::mass_flow_kg_per_s);
  if (run.params.gas_sensor != GasSensor::kNone) {  // blowdown.gas_sensor only, as the file's dataset
    timeseries["gas_temperature_sensor_K"] = column(&sim::BlowdownSample::gas_temperature_sensor_K);
  }
  dict["timeseries"] = timeseries;
  return dict;
}

py::dict Size(const py::object& scenario_arg, const py::object& set) {
  return ToPython(SizeJson(SizeScenario(ReadScenario(scenario_arg, Overrides(set)))));  // as `coldgas size --json`
}

py::dict Simulate(const py::object& scenario_arg, const py::object& set, const py::object& output,
                  const py::object& path_arg) {
  std::vector<std::string> overrides = Overrides(set);
  overrides.push_back("simulation.output=" + python::EncodedText(py::str(output)));  // checked as --set is
  const ScenarioSource source = SourceOf(scenario_arg, overrides);
  const std::string output_path = python::OptionalPathArgument(path_arg, "path");
  CheckOutputPath(output_path);
  std::unique_ptr<ResultFileWriter> file;
  std::optional<CollectingRecorder> recorder;
  std::optional<SimulateOutcome> run;
  {
    py::gil_scoped_release release;  // the pipeline touches no Python object
    // The command line's pipeline (app/simulate_run.hpp): load, size, check the interval,
    // replay the as-built system ([as_built] in the file or in set=).
    run = SimulateScenario({source, std::nullopt}, [&](const Scenario& scenario, const SizingResult& design)
                                                       -> sim::MissionRecorder& {
      if (!output_path.empty()) {
        file = std::make_unique<ResultFileWriter>(output_path, scenario, design, SizingJson(scenario, design));
      }
      return recorder.emplace(file.get());
    });
  }
  const Scenario& scenario = run->scenario;
  const SizingResult& design = run->design;
  nlohmann::json summary = SimulateJson(scenario, design, run->result, recorder->events, run->wall_time_s, output_path);
  // The command line lists the first events_listed_max events; the arrays below hold them all.
  const auto listed = summary["events_listed_max"].get<std::size_t>();
  auto& events = summary["events"];
  if (events.size() > listed) events.erase(events.begin() + static_cast<std::ptrdiff_t>(listed), events.end());
  if (file) file->Commit(summary);

  py::dict dict = ToPython(summary);
  // The result file's /closed_form/ rows, from the same function (app/simulate_run.hpp).
  const ClosedFormStart closed_form_start = ClosedFormStartOf(scenario, design);
  std::vector<sim::ClosedFormRecord> closed_form;
  closed_form.reserve(recorder->corrections.size());
  for (const auto& row : recorder->corrections) closed_form.push_back(closed_form_start.Row(row.index));
  dict["corrections"] = Table(sim::CorrectionFields(scenario.tank.leak_rate_scc_per_s > 0.0, HasConductingWall(scenario.tank)),
                              recorder->corrections);
  dict["closed_form"] = Table(sim::ClosedFormFields(), closed_form);
  dict["event_table"] = Table(sim::EventFields(), recorder->events);
  // A timeline's holds and detumbles: the /hold/ and /detumble/ datasets, by the same names.
  const auto has = [&](ManeuverKind kind) {
    return std::any_of(scenario.timeline.begin(), scenario.timeline.end(), [&](const Maneuver& m) { return m.kind == kind; });
  };
  if (has(ManeuverKind::kHold)) dict["hold"] = Table(sim::HoldDayFields(scenario.tank.leak_rate_scc_per_s > 0.0), recorder->hold_days);
  if (has(ManeuverKind::kDetumble)) dict["detumble"] = Table(sim::DetumbleFields(scenario.tank.leak_rate_scc_per_s > 0.0), recorder->detumbles);
  if (scenario.simulation.output == OutputLevel::kFull) {
    py::dict timeseries = Table(sim::SampleFields(HasConductingWall(scenario.tank)), recorder->samples);
    if (scenario.simulation.attitude == AttitudeModel::kThreeAxis) {
      // The N x width columns (quaternion, body_rate_rad_per_s), as the HDF5 datasets.
      for (const auto& field : sim::SampleVectorFields()) {
        const auto rows = static_cast<py::ssize_t>(recorder->samples.size());
        py::array_t<double> array({rows, static_cast<py::ssize_t>(field.width)});
        double* out = array.mutable_data();
        for (py::ssize_t i = 0; i < rows; ++i) field.values(recorder->samples[static_cast<std::size_t>(i)], out + i * field.width);
        timeseries[field.name] = array;
      }
    }
    dict["timeseries"] = timeseries;
  }
  return dict;
}

/// `coldgas montecarlo --json` as a dict, plus "run_table": one numpy array per /runs/ dataset of the
/// Monte Carlo file (the dispersed keys by their full names, and the outcomes).
py::dict MonteCarlo(const py::object& scenario_arg, const py::object& runs_arg, const py::object& seed_arg,
                    const py::object& set, const py::object& threads_arg) {
  // The command line's ranges (app/arguments.hpp), checked before the scenario is read, as there.
  const auto runs = static_cast<long long>(python::IntegerArgumentValue(runs_arg, kRunsArgument));
  const std::uint64_t seed = python::IntegerArgumentValue(seed_arg, kSeedArgument);
  const auto threads = static_cast<int>(python::IntegerArgumentValue(threads_arg, kThreadsArgument));
  MonteCarloRequest request{SourceOf(scenario_arg, Overrides(set)), static_cast<std::size_t>(runs), seed, threads};
  request.progress = python::CheckPythonSignals;  // ^C stops between runs (KeyboardInterrupt)
  std::vector<studies::RunOutcome> outcomes;      // every run, for the run table
  request.consumer_for = [&outcomes](const Scenario&) -> RunBatchConsumer {
    return [&outcomes](const std::vector<studies::RunOutcome>& batch) {
      outcomes.insert(outcomes.end(), batch.begin(), batch.end());
    };
  };
  std::optional<MonteCarloOutcome> outcome;
  {
    py::gil_scoped_release release;  // the runs touch no Python object
    // The command line's pipeline (app/montecarlo_run.hpp), in this process.
    outcome = MonteCarloScenario(request);
  }
  const Scenario& scenario = outcome->scenario;
  py::dict dict = ToPython(MonteCarloJson(*outcome, ""));
  const auto n = static_cast<py::ssize_t>(outcomes.size());
  const auto column = [&](auto value) {
    py::array_t<double> array(n);
    for (py::ssize_t i = 0; i < n; ++i) array.mutable_at(i) = value(outcomes[static_cast<std::size_t>(i)]);
    return array;
  };
  py::dict table;
  table["run"] = column([&](const studies::RunOutcome& o) { return double(&o - outcomes.data()); });
  for (std::size_t d = 0; d < scenario.dispersions.size(); ++d) {
    table[py::str(scenario.dispersions[d].key)] = column([d](const studies::RunOutcome& o) { return o.values[d]; });
  }
  table["corrections_supported"] = column([](const studies::RunOutcome& o) { return double(o.corrections_supported); });
  table["residual_gas_kg"] = column([](const studies::RunOutcome& o) { return o.residual_gas_kg; });
  table["end_pressure_Pa"] = column([](const studies::RunOutcome& o) { return o.end_pressure_Pa; });
  table["max_correction_error_deg"] = column([](const studies::RunOutcome& o) { return o.max_correction_error_deg; });
  table["dropout_correction"] = column([](const studies::RunOutcome& o) { return double(o.dropout_correction); });
  table["termination"] = column([](const studies::RunOutcome& o) { return double(static_cast<int>(o.termination)); });
  table["max_supported_correction_error_deg"] =
      column([](const studies::RunOutcome& o) { return o.max_supported_correction_error_deg; });
  if (!scenario.timeline.empty()) {  // a timeline's /runs/ datasets, by the same names
    table["failed_entry"] = column([](const studies::RunOutcome& o) { return double(o.failed_entry); });
    for (std::size_t i = 0; i < studies::TimelineOutputNames().size(); ++i) {
      table[py::str(studies::TimelineOutputNames()[i])] =
          column([i](const studies::RunOutcome& o) { return studies::TimelineOutcomeValues(o)[i]; });
    }
  }
  dict["run_table"] = table;
  return dict;
}

py::dict SweepGrid(const py::object& scenario_arg, const py::object& vary_arg, const py::object& set,
                   const py::object& threads_arg) {
  const auto threads = static_cast<int>(python::IntegerArgumentValue(threads_arg, kThreadsArgument));
  std::vector<std::string> vary;
  const auto refuse = [&vary_arg]() {
    return ScenarioError(fmt::format("vary={}: expected 'KEY=LO:HI:N' or a list of one or two", python::Repr(vary_arg)));
  };
  if (py::isinstance<py::str>(vary_arg)) {
    vary.push_back(python::EncodedText(vary_arg));
  } else if (py::isinstance<py::list>(vary_arg) || py::isinstance<py::tuple>(vary_arg)) {
    for (const auto& item : vary_arg) {
      if (!py::isinstance<py::str>(item)) throw refuse();
      vary.push_back(python::EncodedText(item));
    }
  } else {
    throw refuse();
  }
  (void)SweepAxesOf(vary);  // the axes refused before the scenario argument is read, as ever
  SweepRequest request{SourceOf(scenario_arg, Overrides(set)), vary, threads, python::CheckPythonSignals, "sweep"};
  std::optional<Sweep> sweep;
  {
    py::gil_scoped_release release;  // the points run on worker threads, no Python object touched
    // The command line's pipeline (app/sweep_run.hpp), in this process; ^C stops it.
    sweep = std::move(SweepScenario(request).sweep);
  }
  const std::vector<SweepAxis>& axes = sweep->axes;
  py::dict dict = ToPython(SweepSummaryJson(*sweep, ""));
  // The grid as the sweep file's columns: the axes' values, solved, feasible, the sizing fields
  // (NaN where a point has no solution).
  const auto n = static_cast<py::ssize_t>(sweep->points.size());
  py::dict grid;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    py::array_t<double> values(n);
    for (py::ssize_t i = 0; i < n; ++i) values.mutable_at(i) = sweep->points[static_cast<std::size_t>(i)].values[a];
    grid[py::str(axes[a].name)] = values;
  }
  py::array_t<bool> solved(n), feasible(n);
  for (py::ssize_t i = 0; i < n; ++i) {
    solved.mutable_at(i) = sweep->points[static_cast<std::size_t>(i)].solved;
    feasible.mutable_at(i) = sweep->points[static_cast<std::size_t>(i)].feasible;
  }
  grid["solved"] = solved;
  grid["feasible"] = feasible;
  for (const SizingField& field : SizingFields()) {
    py::array_t<double> values(n);
    for (py::ssize_t i = 0; i < n; ++i) {
      const SweepPoint& point = sweep->points[static_cast<std::size_t>(i)];
      values.mutable_at(i) = point.solved ? field.value(point.design) : std::nan("");
    }
    if (!grid.contains(field.name)) grid[field.name] = values;
  }
  dict["grid"] = grid;
  return dict;
}

/// Thrust, mass flow and Isp of one nozzle at the tank states (p, T), as the replay feeds it. p and
/// T are numbers or arrays (numpy's broadcasting: a number with an array, arrays of one shape); the
/// results have their shape, floats for two numbers. A state that is not a finite number > 0 is
/// refused as the command line refuses it (coldgas properties, app/arguments.hpp).
py::dict JetFlow(const py::object& scenario_arg, const py::object& pressure_arg, const py::object& temperature_arg,
                 const py::object& set) {
  const py::module_ numpy = py::module_::import("numpy");
  const auto as_array = [&numpy](const py::object& value, const char* keyword) {
    if (py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value)) {
      throw ScenarioError(fmt::format("jet_flow: {}={}: expected a number > 0 or an array of them", keyword,
                                      python::Repr(value)));
    }
    try {
      return numpy.attr("asarray")(value, py::arg("dtype") = "float64");
    } catch (const py::error_already_set&) {
      throw ScenarioError(fmt::format("jet_flow: {}={}: expected a number > 0 or an array of them", keyword,
                                      python::Repr(value)));
    }
  };
  py::object pressure = as_array(pressure_arg, "tank_pressure_Pa");
  py::object temperature = as_array(temperature_arg, "tank_temperature_K");
  try {
    const py::tuple both = numpy.attr("broadcast_arrays")(pressure, temperature);
    pressure = both[0];  // views; ravel below copies them into contiguous arrays
    temperature = both[1];
  } catch (const py::error_already_set&) {
    throw ScenarioError(fmt::format("jet_flow: tank_pressure_Pa of shape {} and tank_temperature_K of shape {}: "
                                    "expected one shape (or a number with an array)",
                                    python::Repr(pressure.attr("shape")), python::Repr(temperature.attr("shape"))));
  }
  const auto dimensions = pressure.attr("ndim").cast<int>();
  const bool scalar = dimensions == 0;
  const py::tuple shape_tuple = pressure.attr("shape");
  const auto p = numpy.attr("ravel")(pressure).cast<py::array_t<double>>();
  const auto t = numpy.attr("ravel")(temperature).cast<py::array_t<double>>();
  const auto n = static_cast<std::size_t>(p.size());
  // Every state checked before any work; an element named by its index (flat, past one dimension).
  const auto named = [&](const char* keyword, std::size_t i) {
    return scalar ? fmt::format("{}=", keyword)
                  : dimensions == 1 ? fmt::format("{}[{}]=", keyword, i) : fmt::format("{}.flat[{}]=", keyword, i);
  };
  for (std::size_t i = 0; i < n; ++i) CheckPositiveNumber("jet_flow", named("tank_pressure_Pa", i), p.data()[i]);
  for (std::size_t i = 0; i < n; ++i) CheckPositiveNumber("jet_flow", named("tank_temperature_K", i), t.data()[i]);
  const Scenario scenario = ReadScenario(scenario_arg, Overrides(set));
  const std::vector<JetPerformance> jets = SizedJetFlow(scenario, {p.data(), n}, {t.data(), n});
  std::vector<py::ssize_t> shape;
  for (const auto& extent : shape_tuple) shape.push_back(extent.cast<py::ssize_t>());
  py::array_t<double> thrust(shape), mass_flow(shape), isp(shape);
  for (std::size_t i = 0; i < n; ++i) {
    const JetPerformance& jet = jets[i];
    thrust.mutable_data()[i] = jet.thrust_N;
    mass_flow.mutable_data()[i] = jet.mass_flow_kg_per_s;
    isp.mutable_data()[i] = jet.isp_s;
  }
  py::dict dict;
  const auto result = [scalar](const py::array_t<double>& values) -> py::object {
    return scalar ? py::object(py::float_(values.data()[0])) : py::object(values);
  };
  dict["thrust_N"] = result(thrust);
  dict["mass_flow_kg_per_s"] = result(mass_flow);
  dict["isp_s"] = result(isp);
  return dict;
}

/// `coldgas properties GAS --pressure-Pa P --temperature-K T --json` as a dict.
py::dict Properties(const py::object& gas_arg, const py::object& pressure_arg, const py::object& temperature_arg) {
  if (!py::isinstance<py::str>(gas_arg)) {
    throw ScenarioError(fmt::format("properties: gas={}: expected nitrogen, helium or argon", python::Repr(gas_arg)));
  }
  const std::string gas = python::EncodedText(gas_arg);
  const double pressure_Pa = python::NumberArgument(pressure_arg, "properties", "pressure_Pa");
  const double temperature_K = python::NumberArgument(temperature_arg, "properties", "temperature_K");
  nlohmann::json json;
  {
    py::gil_scoped_release release;  // the equation of state touches no Python object
    json = PropertiesJson(gas, pressure_Pa, temperature_K);
  }
  return ToPython(json);
}

// ---------------------------------------------------------------------------------------------
// assess, optimize, report, export (issue 26): the command line's pipelines (app/), the same
// objects as their JSON.

/// free= as optimize's --free: a list of "KEY=LO:HI", or a dict {key: (lo, hi)}; None: the default box.
std::vector<std::string> FreeSpecs(const py::object& free) {
  std::vector<std::string> specs;
  if (free.is_none()) return specs;
  if (py::isinstance<py::str>(free)) return {python::EncodedText(free)};
  if (py::isinstance<py::dict>(free)) {
    for (const auto& [key, bounds] : free.cast<py::dict>()) {
      const py::tuple pair(py::reinterpret_borrow<py::object>(bounds));  // any sequence of two
      if (pair.size() != 2) {
        throw ScenarioError(fmt::format("optimize: free={{{}: {}}}: expected (LO, HI)", python::Repr(key),
                                        python::Repr(bounds)));
      }
      const double low = python::NumberArgument(pair[0], "optimize", "free"),
                   high = python::NumberArgument(pair[1], "optimize", "free");
      specs.push_back(fmt::format("{}={}:{}", python::EncodedText(py::str(key)), python::Repr(py::float_(low)),
                                  python::Repr(py::float_(high))));
    }
    return specs;
  }
  for (const auto& item : free) specs.push_back(python::EncodedText(py::str(item)));
  return specs;
}

py::dict Assess(const py::object& scenario_arg, const py::object& set) {
  const ScenarioSource source = SourceOf(scenario_arg, Overrides(set));
  std::optional<AssessOutcome> outcome;
  {
    py::gil_scoped_release release;  // the replays touch no Python object
    outcome = AssessScenario(source);
  }
  return ToPython(AssessJson(*outcome));
}

py::dict OptimizeDesign(const py::object& scenario_arg, const py::object& free, const py::object& objective,
                        const py::object& set, const py::object& grid, const py::object& starts,
                        const py::object& threads) {
  // The integer arguments checked as the command line checks them (app/arguments.hpp).
  OptimizeRequest request{SourceOf(scenario_arg, Overrides(set)), FreeSpecs(free),
                          python::EncodedText(py::str(objective)),
                          static_cast<int>(python::IntegerArgumentValue(threads, kThreadsArgument)),
                          static_cast<int>(python::IntegerArgumentValue(grid, kGridArgument)),
                          static_cast<int>(python::IntegerArgumentValue(starts, kStartsArgument))};
  nlohmann::json json;
  {
    py::gil_scoped_release release;  // the sizings run on worker threads, no Python object touched
    json = OptimizeOutcomeJson(OptimizeScenario(request));
  }
  return ToPython(json);
}

py::str Report(const py::object& scenario_arg, const py::object& path_arg, const py::object& set,
               const py::object& runs, const py::object& seed, const py::object& threads, bool studies,
               const py::object& free) {
  ReportRequest request{SourceOf(scenario_arg, Overrides(set)),
                        static_cast<long long>(python::IntegerArgumentValue(runs, kReportRunsArgument)),
                        python::IntegerArgumentValue(seed, kSeedArgument),
                        static_cast<int>(python::IntegerArgumentValue(threads, kThreadsArgument)), studies,
                        FreeSpecs(free)};
  const std::string output_path = python::OptionalPathArgument(path_arg, "path");
  CheckOutputPath(output_path);
  std::string html;
  {
    py::gil_scoped_release release;
    html = HtmlReport(RunReport(request));
  }
  if (!output_path.empty()) {
    TemporaryFile file(output_path);  // as coldgas report writes it: complete or absent
    WriteTextFile(file, html);
    file.Commit();
  }
  return python::Text(html);
}

/// `coldgas export TARGET SCENARIO [-o PATH]`: the text it prints (or writes to path=, as the command does).
py::str Export(const std::string& target, const py::object& scenario_arg, const py::object& set,
               const py::object& path_arg) {
  if (target != "gmat" && target != "basilisk") {
    throw ScenarioError(fmt::format("export: target '{}': expected \"gmat\" or \"basilisk\"", target));
  }
  const ScenarioSource source = SourceOf(scenario_arg, Overrides(set));
  if (source.text) throw py::type_error("export: give a scenario file (a path), as coldgas export takes");
  const std::string output_path = python::OptionalPathArgument(path_arg, "path");
  CheckOutputPath(output_path);
  // The command's own export (with a path, in the form its name asks for) and writer.
  const ExportRequest request{target, source.path, source.overrides, output_path, ""};
  const std::string text = ExportText(RunExport(request));
  if (!output_path.empty()) WriteWholeTextFile(request.output_path, text);
  return python::Text(text);
}

}  // namespace
}  // namespace coldgas

PYBIND11_MODULE(coldgas, m) {
  using namespace coldgas;
  m.doc() = "coldgas: sizing (report INPE-3638) and time-domain replay of cold-gas attitude-control systems.\n"
            "A scenario or file path is a str, bytes or os.PathLike (any file name; a str's bytes are\n"
            "os.fsencode's); a scenario may also be TOML text. Bad arguments raise ScenarioError with the\n"
            "command line's message.";
  m.attr("__version__") = COLDGAS_VERSION;

  static py::exception<PythonError> base(m, "Error");
  static py::exception<ScenarioError> scenario_error(m, "ScenarioError", base.ptr());
  static py::exception<NoSolutionError> no_solution_error(m, "NoSolutionError", base.ptr());
  static py::exception<NumericalError> numerical_error(m, "NumericalError", base.ptr());
  // The messages as str with surrogateescape: a file name that is not UTF-8 keeps its bytes.
  static const auto raise = [](PyObject* type, const char* what) {
    PyObject* message = PyUnicode_DecodeUTF8(what, static_cast<Py_ssize_t>(std::strlen(what)), "surrogateescape");
    if (message == nullptr) return;  // the decoding error is raised instead
    PyErr_SetObject(type, message);
    Py_DECREF(message);
  };
  py::register_exception_translator([](std::exception_ptr thrown) {
    try {
      if (thrown) std::rethrow_exception(thrown);
    } catch (const ScenarioError& e) {
      raise(scenario_error.ptr(), e.what());
    } catch (const OutputPathError& e) {  // bad input too: exit status 2 on the command line
      raise(scenario_error.ptr(), e.what());
    } catch (const NoSolutionError& e) {
      raise(no_solution_error.ptr(), e.what());
    } catch (const NumericalError& e) {
      raise(numerical_error.ptr(), e.what());
    } catch (const FileWriteError& e) {
      raise(PyExc_OSError, e.what());
    }
  });

  m.def("blowdown", &Blowdown, py::arg("scenario"), py::arg("set") = py::none(), py::arg("calibrate") = py::none(),
        py::arg("path") = py::none(),
        "A ground-test blowdown ([blowdown] scenario) as `coldgas blowdown --json` does; calibrate= a\n"
        "measured pressure series (CSV time_s,pressure_Pa) to fit the discharge coefficient to first.\n"
        "Returns the blowdown JSON object as a dict, plus 'timeseries': numpy arrays named as the\n"
        "/timeseries/ datasets of the blowdown file, written only when path= is given.");
  m.def("size", &Size, py::arg("scenario"), py::arg("set") = py::none(),
        "Size a scenario (a path, or TOML text) as `coldgas size --json` does; set= a dict of\n"
        "--set overrides, {'design.thrust_N': 1.2}. Returns the size JSON object as a dict.");
  m.def("simulate", &Simulate, py::arg("scenario"), py::arg("set") = py::none(), py::arg("output") = "corrections",
        py::arg("path") = py::none(),
        "Size and replay a scenario as `coldgas simulate --json` does. Returns the simulate JSON\n"
        "object as a dict, plus 'corrections', 'closed_form' and 'event_table' (and 'timeseries'\n"
        "with output='full'): dicts of numpy arrays named as the HDF5 datasets. Writes the HDF5\n"
        "result file only when path= is given. The GIL is released during the replay.");
  m.def("jet_flow", &JetFlow, py::arg("scenario"), py::arg("tank_pressure_Pa"), py::arg("tank_temperature_K"),
        py::arg("set") = py::none(),
        "Thrust [N], mass flow [kg/s] and Isp [s] of one nozzle of the sized design at each tank state\n"
        "(pressure, temperature), fed as the replay feeds it: regulated at or above p_f, from the tank below.\n"
        "Numbers or arrays (broadcast as numpy does); floats for two numbers. A state that is not a finite\n"
        "number > 0 raises ScenarioError, as `coldgas properties` refuses it.");
  m.def("montecarlo", &MonteCarlo, py::arg("scenario"), py::arg("runs"), py::arg("seed") = 1,
        py::arg("set") = py::none(), py::arg("threads") = 0,
        "Monte Carlo of the as-built system as `coldgas montecarlo --json` does (the scenario's\n"
        "[[dispersion]] entries). Returns the summary as a dict, plus 'run_table': numpy arrays named as\n"
        "the /runs/ datasets of the Monte Carlo file. The GIL is released during the runs; ^C stops them\n"
        "between runs (KeyboardInterrupt). runs, seed and threads are checked as --runs, --seed and\n"
        "--threads are (ScenarioError).");
  m.def("properties", &Properties, py::arg("gas"), py::arg("pressure_Pa"), py::arg("temperature_K"),
        "The reference equation of state's properties of nitrogen, helium or argon at (p [Pa], T [K]) as\n"
        "`coldgas properties GAS --pressure-Pa P --temperature-K T --json` prints them, as a dict.\n"
        "A state outside the equation's validity raises NoSolutionError; an unknown gas or a p or T\n"
        "that is not a positive number, ScenarioError. The GIL is released during the computation.");
  m.def("assess", &Assess, py::arg("scenario"), py::arg("set") = py::none(),
        "What each of the report's assumptions costs, as `coldgas assess --json` does: the sized design\n"
        "replayed under each departure from the report's physics. Returns the assess JSON object as a dict.\n"
        "The GIL is released during the replays.");
  m.def("optimize", &OptimizeDesign, py::arg("scenario"), py::arg("free") = py::none(),
        py::arg("objective") = "total_cost", py::arg("set") = py::none(), py::arg("grid") = 0, py::arg("starts") = 4,
        py::arg("threads") = 0,
        "The design of least objective that passes every criterion in force, as `coldgas optimize --json`\n"
        "does; free= a list of 'KEY=LO:HI' (or a dict {key: (lo, hi)}) as --free, None for its default box.\n"
        "Returns the optimize JSON object as a dict; no passing design raises NoSolutionError.");
  m.def("report", &Report, py::arg("scenario"), py::arg("path") = py::none(), py::arg("set") = py::none(),
        py::arg("runs") = 200, py::arg("seed") = 1, py::arg("threads") = 0, py::arg("studies") = true,
        py::arg("free") = py::none(),
        "The design report of `coldgas report` as one HTML string (written to path= when given, as -o);\n"
        "runs=, seed=, studies=False (--no-studies) and free= (the optimum's box, as --free) as its options.");
  m.def("export", &Export, py::arg("target"), py::arg("scenario"), py::arg("set") = py::none(),
        py::arg("path") = py::none(),
        "`coldgas export gmat|basilisk SCENARIO`: the text it prints, or with path= the file it writes\n"
        "(written, then returned).");
  m.def("sweep", &SweepGrid, py::arg("scenario"), py::arg("vary"), py::arg("set") = py::none(),
        py::arg("threads") = 0,
        "Size a grid of designs as `coldgas sweep --json` does; vary= 'KEY=LO:HI:N' or a list of\n"
        "one or two. Returns the sweep JSON object as a dict, plus 'grid': numpy arrays of the\n"
        "axes' values, solved, feasible and every sizing field (NaN where unsolved), row-major.\n"
        "The GIL is released during the sweep.");
}
