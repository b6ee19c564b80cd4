#pragma once
/// Scenario loading (docs/scenario-format.md): TOML in, validated Scenario out.
/// Every rule of the format is kept here, at the door: unknown keys and sections are errors with
/// a "did you mean", required keys must be there, every value is type- and range-checked, and
/// --set KEY=VALUE overrides go through the same checks. Errors name file, key, line, value and
/// what was expected.

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "models/as_built.hpp"
#include "models/blowdown.hpp"
#include "models/parameters.hpp"
#include "sim/simulation_params.hpp"

namespace coldgas {

/// Bad input: the message names the file, the key, the line where known, the value and what
/// was expected. Exit status 2.
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One [[dispersion]] entry (a Monte Carlo input, studies/montecarlo.hpp): a numeric key of the
/// scenario and how it is drawn, in the key's unit in the file.
enum class Distribution { kNormal, kUniform, kLognormal };
struct DispersionSpec {
  std::string key;  // "as_built.regulated_pressure_scale"
  Distribution distribution = Distribution::kNormal;
  double sigma = 0.0;  // normal: mean = the scenario's value
  double low = 0.0;    // uniform in [low, high]
  double high = 0.0;
  double median = 0.0;    // lognormal: x = median exp(sigma_ln z), z standard normal
  double sigma_ln = 0.0;
  int line = 0;        // of its [[dispersion]] header, for messages
};

/// One scenario file as read: the system it describes (models/parameters.hpp), how to replay it
/// (sim/simulation_params.hpp), and where it came from. A Scenario is a SystemParams, so the
/// sizing takes it as it is.
struct Scenario : SystemParams {
  std::string path;   // the file it came from
  std::string text;   // the TOML as read, after --set overrides
  std::string title;
  SimulationParams simulation;
  AsBuiltParams as_built;                  // [as_built]: the replay's hardware (the sizing ignores it)
  std::vector<DispersionSpec> dispersions; // [[dispersion]]: read by coldgas montecarlo only
  BlowdownInputs blowdown;                 // [blowdown]: read by coldgas blowdown only
  std::optional<std::string> replay_not_yet;  // why the mission replay cannot fly it yet (file:line, key): exit 2
};

/// Reads and validates a scenario file, then applies the overrides ("section.key=value") in order.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The same from TOML text; `path` is used in messages and kept in Scenario::path.
Scenario ParseScenario(const std::string& toml_text, const std::string& path,
                       const std::vector<std::string>& overrides = {});

/// A blowdown scenario (coldgas blowdown, docs/scenario-format.md "[blowdown]"): the top-level
/// title and [blowdown]; with blowdown.vessel = "sized-sphere" (the default) also every section
/// of a mission scenario, whose sized tank is the vessel. The rules joining the [blowdown] keys
/// (what each vessel needs) are checked here, with the file and line.
Scenario LoadBlowdownScenario(const std::string& path, const std::vector<std::string>& overrides = {});
Scenario ParseBlowdownScenario(const std::string& toml_text, const std::string& path,
                               const std::vector<std::string>& overrides = {});

}  // namespace coldgas
