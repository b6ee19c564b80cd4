// coldgas blowdown: the command (cli/blowdown_command.hpp); the run and its JSON are
// app/blowdown_run.hpp.
#include "cli/blowdown_command.hpp"
#include "cli/progress_bar.hpp"

#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "io/blowdown_file.hpp"
#include "io/blowdown_json.hpp"
#include "scenario/choices.hpp"
#include "scenario/blowdown_scenario.hpp"
#include "scenario/scenario.hpp"
#include "io/json_text.hpp"

namespace coldgas {
namespace {

/// The command's progress bars, on standard error where it is a terminal.
Progress BarOnTerminal(std::string label, std::string unit, int decimals) {
  auto bar = std::make_shared<ProgressBar>(std::move(label), std::move(unit), decimals);
  return {[bar](double done, double total) { bar->Update(done, total); }, [bar] { bar->Finish(); }};
}

}  // namespace

int RunBlowdownCommand(const BlowdownArgs& args) {
  const Scenario scenario = LoadBlowdownScenario(args.scenario.path, args.scenario.overrides);
  const BlowdownRun run = RunScenarioBlowdown(scenario, args.calibrate_path, ReadPressureSeries,
                                            args.scenario.progress && StderrIsTerminal() ? ProgressFor(BarOnTerminal) : nullptr);
  const BlowdownParams& params = run.params;
  const sim::BlowdownResult& result = run.result;
  const std::optional<BlowdownCalibrationRecord>& calibration = run.calibration;
  const auto coldest = std::min_element(result.samples.begin(), result.samples.end(),
                                        [](const auto& a, const auto& b) { return a.gas_temperature_K < b.gas_temperature_K; });
  if (!args.output_path.empty()) {
    WriteBlowdownHdf5({&scenario, &params, &result, calibration}, args.output_path);
  }
  if (args.scenario.json) {
    std::cout << JsonText(BlowdownJson(scenario, run, args.output_path), 2) << "\n";
    return 0;
  }
  std::cout << fmt::format("coldgas blowdown: {}\n", scenario.title);
  std::cout << fmt::format("  {} ({} gas, {}), {} vessel of {:.6g} m3, wall {:.4g} kg\n", FluidOf(params.gas).name,
                           GasModelName(params.gas_model), HeatTransferName(params.heat_transfer),
                           VesselName(scenario.blowdown.vessel), params.vessel.volume_m3, WallMass_kg(params));
  if (params.heat_transfer == TankHeatTransfer::kWall) {
    std::string layers;
    for (const WallLayer& layer : params.wall_layers) {
      layers += fmt::format("{}{} {:.4g} mm", layers.empty() ? "" : ", ", layer.name.empty() ? "layer" : layer.name,
                            layer.thickness_m * 1e3);
    }
    std::cout << fmt::format("  wall: {} ({}{}), {} convection inside, {}\n",
                             ChoiceWord(params.wall_model), layers,
                             params.wall_model == TankWallModel::kConduction
                                 ? fmt::format("; {} cells a layer", params.wall_cells_per_layer)
                                 : "",
                             params.inner_convection == InnerConvection::kGeankoplis ? "Geankoplis" : "Churchill-Chu",
                             BlowdownIntegratorName(params.integrator));
  }
  std::cout << fmt::format("  orifice {:.6g} mm{}, back pressure {:.6g} bar\n", params.orifice_diameter_m * 1e3,
                           params.orifice == BlowdownOrifice::kRealGas ? " (the real gas's isentropic nozzle)" : "",
                           params.back_pressure_Pa * 1e-5);
  if (calibration) {
    std::cout << fmt::format("  calibrated on {} ({} points, {} runs): C_d = {:.7f}, RMS pressure error {:.4f} % of reading\n",
                             calibration->measured_path, calibration->points, calibration->runs,
                             calibration->discharge_coefficient, 100.0 * calibration->rms_relative_error);
  } else {
    std::cout << fmt::format("  C_d = {:.6g}\n", params.discharge_coefficient);
  }
  const sim::BlowdownSample& first = result.initial;
  const sim::BlowdownSample& last = result.samples.back();
  std::cout << fmt::format("  start: {:.6g} bar, {:.2f} K, {:.6g} kg\n", first.pressure_Pa * 1e-5, first.gas_temperature_K,
                           first.gas_mass_kg);
  std::cout << fmt::format("  end ({} at {:.4g} s): {:.6g} bar, gas {:.2f} K, wall {:.2f} K, {:.6g} kg\n",
                           sim::BlowdownEndName(result.end), result.end_time_s, last.pressure_Pa * 1e-5,
                           last.gas_temperature_K, last.wall_temperature_K, last.gas_mass_kg);
  if (params.wall_model == TankWallModel::kConduction && params.heat_transfer == TankHeatTransfer::kWall) {
    std::cout << fmt::format("  wall at the end: inner {:.2f} K, outer {:.2f} K (mean {:.2f} K)\n",
                             last.wall_inner_temperature_K, last.wall_outer_temperature_K, last.wall_temperature_K);
  }
  std::cout << fmt::format("  coldest gas: {:.2f} K at {:.4g} s\n", coldest->gas_temperature_K, coldest->time_s);
  std::cout << fmt::format("  integrator: {} steps, {} right-hand sides ({} more for the Jacobian)\n",
                           result.counters.steps, result.counters.rhs_evaluations,
                           result.counters.jacobian_rhs_evaluations);
  if (!args.output_path.empty()) std::cout << fmt::format("  written: {}\n", args.output_path);
  return 0;
}

}  // namespace coldgas
