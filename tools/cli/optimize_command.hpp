#pragma once
/// coldgas optimize: the cheapest design of a box of scenario keys that passes the five design
/// criteria (studies/optimize.hpp does the optimising). This is the scenario side: the free keys
/// and their bounds, the evaluator (each point loaded, validated and sized as
/// `coldgas size --set KEY=value` would), the report and the JSON (docs/results-format.md,
/// "optimize --json").

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "models/sizing.hpp"
#include "studies/optimize.hpp"
#include "tools/cli/commands.hpp"
#include "tools/io/scenario.hpp"

namespace coldgas {

/// One free key and its bounds, from "KEY=LO:HI".
struct FreeKey {
  std::string key;  // the full scenario key, "design.thrust_N"
  double low = 0.0;
  double high = 0.0;
};

/// Reads "KEY=LO:HI" (LO < HI, both finite). Throws ScenarioError naming the key and value.
FreeKey ParseFreeKey(const std::string& spec);

/// Without --free: the nozzle variables the scenario gives (design.thrust_N,
/// design.stagnation_pressure_Pa, design.throat_diameter_m, design.exit_diameter_m), each over
/// its default range (the --help text states them).
std::vector<FreeKey> DefaultFreeKeys(const Scenario& scenario);

enum class OptimizeObjective { kTotalCost, kTotalMass };

/// "total_cost" or "total_mass_kg"; anything else is a ScenarioError.
OptimizeObjective ParseObjective(const std::string& name);
std::string ObjectiveName(OptimizeObjective objective);

/// A scenario with some keys free: evaluates designs at values of those keys through the
/// scenario loader, exactly as `coldgas size --set` would size them.
class ScenarioStudy {
 public:
  /// Reads the scenario once and checks every bound through the loader (a bound outside a key's
  /// range, or a key that takes only whole numbers or words, is a ScenarioError).
  ScenarioStudy(const std::string& path, std::vector<std::string> overrides, std::vector<FreeKey> free,
                OptimizeObjective objective);

  const Scenario& scenario() const { return scenario_; }  // with the --set overrides
  const std::vector<FreeKey>& free() const { return free_; }
  OptimizeObjective objective() const { return objective_; }
  Box box() const;

  /// The scenario with the free keys at x (throws ScenarioError where the loader refuses it).
  Scenario ScenarioAt(const std::vector<double>& x) const;

  /// The sized design at x: objective and the five criteria's margins, or not solved where the
  /// loader or the model refuses it. Safe to call from several threads at once.
  Evaluation Evaluate(const std::vector<double>& x) const;

  /// The overrides that put the free keys at x ("design.thrust_N=0.95", ...), after the user's.
  std::vector<std::string> OverridesAt(const std::vector<double>& x) const;

 private:
  std::string path_;
  std::string text_;
  std::vector<std::string> overrides_;
  std::vector<FreeKey> free_;
  OptimizeObjective objective_;
  Scenario scenario_;
};

/// The objective the study minimises, read from a sized design.
double ObjectiveOf(OptimizeObjective objective, const SizingResult& design);

/// Where a criterion's limit lives: the limits.* key, its unit, and which way relaxes it (+1:
/// raising it, for a maximum; -1: lowering it, for a minimum). For the throat range, the bound
/// that binds in `criterion`.
struct CriterionLimit {
  std::string key;
  std::string unit;
  int relax_direction = 1;
  double limit = 0.0;
};
CriterionLimit LimitOf(const Criterion& criterion);

/// One active criterion's shadow price in the units of its limit.
struct LimitPrice {
  std::string criterion;
  CriterionLimit limit;
  double objective_fall_per_unit = 0.0;  // how much the objective falls per unit relaxation of the limit
  double d_objective_d_limit = 0.0;      // = -relax_direction * objective_fall_per_unit
  ShadowPrice margin_price;              // as the optimiser measured it, per unit of relative margin
};

/// The optimiser's margin prices turned into limit units: the constraint margin >= -t is exactly
/// the limit relaxed by t times itself (v <= L (1 + t) for a maximum, v >= L (1 - t) for a
/// minimum), so the fall per unit of limit is the fall per unit of margin divided by L.
std::vector<LimitPrice> LimitPrices(const OptimizeResult& result, const SizingResult& optimum);

/// The `coldgas optimize --json` object of a feasible result (docs/results-format.md).
nlohmann::json OptimizeJson(const ScenarioStudy& study, const OptimizeResult& result);

struct OptimizeArgs {
  ScenarioArgs scenario;
  std::vector<std::string> free;       // KEY=LO:HI, repeatable; empty: DefaultFreeKeys
  std::string objective = "total_cost";
  int threads = 0;                     // 0: all cores
  int grid_points = 0;                 // per axis; 0: by dimension
  int starts = 4;
};

/// The command: optimise, then print the report or the JSON. No passing design in the box is a
/// NoSolutionError naming the least violated point and criterion (exit 3).
int RunOptimize(const OptimizeArgs& args);

/// The help text of the default box (main.cpp shows it).
extern const char* const kOptimizeDefaultBox;

}  // namespace coldgas
