// libFuzzer harness: any bytes as the text of a ground-test scenario with a [blowdown] section,
// through `coldgas blowdown`'s loader (coldgas::ParseBlowdownScenario, scenario/scenario.hpp), then
// resolved into the numbers of a run as the command does before it (coldgas::ResolveBlowdown,
// scenario/blowdown_scenario.hpp: the sized sphere, or the sphere or cylinder given). The loader
// accepts or throws ScenarioError; the sizing of a sized sphere may find no solution
// (NoSolutionError, exit 3); an accepted vessel is finite and of positive size, with a finite
// positive initial state. Anything else is a finding. Seeds: scenarios/validation/,
// fuzz/corpus/blowdown/.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "models/errors.hpp"
#include "scenario/blowdown_scenario.hpp"
#include "scenario/scenario.hpp"

namespace {

bool Positive(double value) { return std::isfinite(value) && value > 0.0; }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  coldgas::Scenario scenario;
  try {
    scenario = coldgas::ParseBlowdownScenario(text, "fuzz.toml");
  } catch (const coldgas::ScenarioError&) {
    return 0;
  }
  try {
    const coldgas::BlowdownParams params = coldgas::ResolveBlowdown(scenario);
    const coldgas::VesselGeometry& v = params.vessel;
    const bool vessel = Positive(v.volume_m3) && Positive(v.inner_area_m2) && Positive(v.outer_area_m2) &&
                        Positive(v.convection_length_m) && std::isfinite(v.wall_volume_m3) && v.wall_volume_m3 >= 0.0;
    const bool state = Positive(params.initial_pressure_Pa) && Positive(params.initial_temperature_K) &&
                       Positive(params.ambient_temperature_K) && Positive(params.end_time_s) &&
                       Positive(params.output_interval_s);
    if (!vessel || !state) {
      std::fprintf(stderr, "blowdown_fuzzer: an accepted scenario resolves to volume %g m3, areas %g/%g m2, wall %g m3, "
                   "L %g m, p %g Pa, T %g K\n", v.volume_m3, v.inner_area_m2, v.outer_area_m2, v.wall_volume_m3,
                   v.convection_length_m, params.initial_pressure_Pa, params.initial_temperature_K);
      std::abort();
    }
  } catch (const coldgas::NoSolutionError&) {  // a sized sphere whose design has no solution
  }
  return 0;
}
