// optimize's study: the cheapest passing design of a box of scenario keys (app/optimize_study.hpp).

#include "app/optimize_study.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "models/errors.hpp"
#include "scenario/scenario_rules.hpp"
#include "scenario/scenario_schema.hpp"
#include "io/sizing_report.hpp"
#include "scenario/suggestions.hpp"
#include "io/json_text.hpp"

namespace coldgas {

namespace {

/// The default box of each nozzle variable (`optimize --help` in main.cpp says the same): Table 5.1's
/// thrusts (0.5-2 N) and pressures (3-5 bar) widened, the throat range of the criteria, and exit
/// diameters around the report's 46.61 mm.
struct DefaultRange {
  const char* key;
  double low;
  double high;
};
constexpr DefaultRange kDefaultRanges[] = {
    {"design.thrust_N", 0.4, 2.0},
    {"design.stagnation_pressure_Pa", 2e5, 8e5},
    {"design.throat_diameter_m", 0.8e-3, 2.0e-3},
    {"design.exit_diameter_m", 0.01, 0.1},
};

double ParseNumber(const std::string& text, const std::string& spec, const char* what) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    throw ScenarioError(fmt::format("--free {}: {} \"{}\" is not a number", spec, what, text));
  }
  return value;
}

/// The shortest text that reads back as the same double, so the loader sees x exactly.
std::string FormatValue(double value) {
  if (value == std::floor(value) && std::abs(value) < 1e15) return fmt::format("{:.0f}", value);
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

/// The key and its bounds, each the shortest text that reads back as its double: what the user
/// gave, up to its spelling ("1e-320", not "9.99989e-321").
std::string Spec(const FreeKey& free) { return fmt::format("{}={}:{}", free.key, free.low, free.high); }

/// The schema's row of a free key (scenario/scenario_schema.hpp): a key that varies
/// continuously, both bounds in its range; otherwise a ScenarioError saying why not.
const ScenarioKey& FreeScenarioKey(const FreeKey& free) {
  const ScenarioKey* key = FindScenarioKey(free.key);
  if (key == nullptr) {
    std::vector<std::string> known;
    for (const ScenarioKey& k : ScenarioKeys()) {
      if (k.numeric()) known.emplace_back(k.key);
    }
    throw ScenarioError(fmt::format("--free {}: unknown key '{}'{}", Spec(free), free.key,
                                    DidYouMean(free.key, known, false)));
  }
  if (!key->numeric() || key->type == KeyType::kInteger) {
    throw ScenarioError(fmt::format("--free {}: key '{}' takes {}, and optimize varies its keys continuously: only "
                                    "real-valued keys can be free", Spec(free), free.key, key->Expectation()));
  }
  for (const double bound : {free.low, free.high}) {
    if (const auto refused = CheckKeyValue(*key, bound)) {
      throw ScenarioError(fmt::format("--free {}: the bound {} is outside the range of {}: {}", Spec(free), bound,
                                      free.key, *refused));
    }
  }
  return *key;
}

/// The unit of a key, from its name's suffix ("_Pa", "_N", "_m", "_s", "_kg").
std::string UnitOfKey(const std::string& key) {
  for (const char* unit : {"Pa", "N", "m", "s", "kg", "K", "kgm2", "deg", "days"}) {
    if (key.ends_with(std::string("_") + unit)) return unit;
  }
  return "";
}

std::string ObjectiveUnit(OptimizeObjective objective) {
  return objective == OptimizeObjective::kTotalMass ? "kg" : "";  // the cost unit of [costs]
}

nlohmann::json Values(const ScenarioStudy& study, const std::vector<double>& x) {
  nlohmann::json values = nlohmann::json::object();
  for (std::size_t j = 0; j < x.size(); ++j) values[study.free()[j].key] = x[j];
  return values;
}

/// The scenario's own design, for the comparison: sized as given, or why not.
struct OwnDesign {
  bool solved = false;
  SizingResult design;
  std::string error;
};

OwnDesign SizeOwnDesign(const Scenario& scenario) {
  OwnDesign own;
  try {
    own.design = SizeDesign(scenario);
    own.solved = true;
  } catch (const NoSolutionError& error) {
    own.error = error.what();
  } catch (const NumericalError& error) {
    own.error = error.what();
  }
  return own;
}

std::string ValueWithUnit(double value, const std::string& unit) {
  return unit.empty() ? fmt::format("{:.10g}", value) : fmt::format("{:.10g} {}", value, unit);
}

/// The criteria a point fails, worst first: "max_tank_diameter by 10.14 %, ...".
std::string Failures(const Evaluation& e) {
  std::vector<Margin> failing;
  for (const Margin& m : e.margins) {
    if (m.value < 0.0) failing.push_back(m);
  }
  std::stable_sort(failing.begin(), failing.end(), [](const Margin& a, const Margin& b) { return a.value < b.value; });
  std::string text;
  for (const Margin& m : failing) text += fmt::format("{}{} by {:.3g} %", text.empty() ? "" : ", ", m.name, -100.0 * m.value);
  return text;
}

/// The sized design at the optimum (it was sized once already; this is the same computation).
SizingResult SizeAt(const ScenarioStudy& study, const std::vector<double>& x, Scenario& scenario) {
  scenario = study.ScenarioAt(x);
  return SizeDesign(scenario);
}

}  // namespace

std::string OptimizeText(const ScenarioStudy& study, const OptimizeResult& result) {
  const std::string objective = ObjectiveName(study.objective());
  const std::string objective_unit = ObjectiveUnit(study.objective());
  Scenario at_optimum;
  const SizingResult design = SizeAt(study, result.optimum.x, at_optimum);
  const double best = result.optimum.evaluation.objective;
  std::string out;
  const auto line = [&out](const std::string& text) { out += text + "\n"; };

  line(fmt::format("coldgas optimize {}: the least {} of the box that passes all {} design criteria in force",
                   study.scenario().path, objective, design.criteria.size()));
  line(study.scenario().title);
  line("");
  line("BOX");
  for (const FreeKey& free : study.free()) {
    line(fmt::format("  {:<34} {:g} to {:g} {}", free.key, free.low, free.high, UnitOfKey(free.key)));
  }
  line("");
  line("OPTIMUM");
  for (std::size_t j = 0; j < study.free().size(); ++j) {
    const int side = result.bound_side[j];
    line(fmt::format("  {:<34} {}{}", study.free()[j].key,
                     ValueWithUnit(result.optimum.x[j], UnitOfKey(study.free()[j].key)),
                     side < 0 ? "   on the box's lower bound" : side > 0 ? "   on the box's upper bound" : ""));
  }
  line(fmt::format("  {:<34} {}", objective, ValueWithUnit(best, objective_unit)));
  if (study.objective() != OptimizeObjective::kTotalCost) {
    line(fmt::format("  {:<34} {:.10g}", "total_cost", design.total_cost));
  }
  line("");
  line(fmt::format("CRITERIA AT THE OPTIMUM (active: margin within {:g} of zero)", 1e-6));
  const std::vector<LimitPrice> prices = LimitPrices(result, design);
  for (const Criterion& c : design.criteria) {
    const auto price = std::find_if(prices.begin(), prices.end(),
                                    [&](const LimitPrice& p) { return p.criterion == c.name; });
    const CriterionLimit limit = LimitOf(c);
    line(fmt::format("  {:<27} margin {:+.3e}  {}  {} = {}", c.name, c.margin,
                     price != prices.end() ? "ACTIVE" : "      ", limit.key, ValueWithUnit(limit.limit, limit.unit)));
    if (price != prices.end()) {
      line(fmt::format("      shadow price: d {}/d limit = {:+.6g} per {}; {} the limit by 1 % saves {:.4g}",
                       objective, price->d_objective_d_limit, limit.unit.empty() ? "unit" : limit.unit,
                       limit.relax_direction > 0 ? "raising" : "lowering",
                       price->objective_fall_per_unit * 0.01 * std::abs(limit.limit)));
    }
  }
  const bool on_bound = std::any_of(result.bound_side.begin(), result.bound_side.end(), [](int s) { return s != 0; });
  if (result.active.empty()) {
    line(on_bound ? "  no criterion is active: the box's bounds hold the optimum; widen the box to go further"
                  : "  no criterion is active: the optimum is a minimum of the objective inside the feasible region");
  } else {
    line(fmt::format("  {} active: {} hold{} the optimum{}", result.active.size(), fmt::join(result.active, ", "),
                     result.active.size() == 1 ? "s" : "", on_bound ? ", with the box's bounds" : ""));
  }
  line("");
  line("AGAINST THE SCENARIO'S OWN DESIGN");
  const OwnDesign own = SizeOwnDesign(study.scenario());
  if (own.solved) {
    const double own_objective = ObjectiveOf(study.objective(), own.design);
    std::string given;
    for (const std::string& key : own.design.given) {
      const double value = key == "thrust_N" ? own.design.thrust_N
                           : key == "stagnation_pressure_Pa" ? own.design.stagnation_pressure_Pa
                           : key == "throat_diameter_m" ? own.design.throat_diameter_m
                                                        : own.design.exit_diameter_m;
      given += fmt::format("{}design.{} = {:g} {}", given.empty() ? "" : ", ", key, value, UnitOfKey(key));
    }
    line(fmt::format("  the scenario's design ({}): {} = {}, {}", given, objective,
                     ValueWithUnit(own_objective, objective_unit),
                     own.design.passes_all() ? fmt::format("passes all {} criteria", own.design.criteria.size())
                                             : std::string("fails a criterion")));
    line(fmt::format("  the optimum:                {} = {}, {:+.6g} ({:+.2f} %)", objective,
                     ValueWithUnit(best, objective_unit), best - own_objective,
                     100.0 * (best - own_objective) / own_objective));
  } else {
    line(fmt::format("  the scenario's own design has no solution: {}", own.error));
  }
  line("");
  line("THE DESIGN AT THE OPTIMUM (as coldgas size prints it)");
  out += SizingReport(at_optimum, design);
  line("");
  line(fmt::format("method: {}-point grid ({} per axis, {} feasible), NLopt COBYLA from {} start{}, polished to "
                   "{:g} relative; shadow prices by re-optimisation with the limit relaxed and tightened by "
                   "{:g} of itself", result.grid.size(), result.grid_points_per_axis, result.grid_feasible,
                   result.start_points.size(), result.start_points.size() == 1 ? "" : "s", 1e-9,
                   result.shadow_prices.empty() ? 1e-4 : result.shadow_prices.front().margin_step));
  line(fmt::format("{} evaluations ({} grid, {} optimisation, {} shadow prices) in {:.2f} s on {} thread{}",
                   result.evaluations, result.grid.size(),
                   result.evaluations - result.grid.size() - result.shadow_evaluations, result.shadow_evaluations,
                   result.wall_time_s, result.threads, result.threads == 1 ? "" : "s"));
  return out;
}

/// "no design passes": the least violated point of the box and the criteria it fails.
std::string InfeasibleMessage(const ScenarioStudy& study, const OptimizeResult& result) {
  const EvaluatedPoint& point = result.least_violated;
  std::string where;
  for (std::size_t j = 0; j < point.x.size(); ++j) {
    where += fmt::format("{}{} = {:.6g}", j == 0 ? "" : ", ", study.free()[j].key, point.x[j]);
  }
  if (!point.evaluation.solved) {
    return fmt::format("no point of the box ({} grid points) has a solution of the model", result.grid.size());
  }
  return fmt::format(
      "no design in the box passes every design criterion in force; the least violated one (the least worst margin, at {}) "
      "fails {}", where, Failures(point.evaluation));
}


FreeKey ParseFreeKey(const std::string& spec) {
  const std::size_t equals = spec.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw ScenarioError(fmt::format("--free {}: expected KEY=LO:HI, e.g. design.thrust_N=0.4:2.0", spec));
  }
  FreeKey free;
  free.key = spec.substr(0, equals);
  const std::string range = spec.substr(equals + 1);
  const std::size_t colon = range.find(':');
  if (colon == std::string::npos || range.find(':', colon + 1) != std::string::npos) {
    throw ScenarioError(fmt::format("--free {}: the range of {} must be LO:HI", spec, free.key));
  }
  const std::string low_text = range.substr(0, colon), high_text = range.substr(colon + 1);
  free.low = ParseNumber(low_text, spec, "LO");
  free.high = ParseNumber(high_text, spec, "HI");
  if (!(free.low < free.high)) {
    throw ScenarioError(fmt::format("--free {}: LO {} of {} must be below HI {}", spec, low_text, free.key, high_text));
  }
  return free;
}

std::vector<FreeKey> DefaultFreeKeys(const Scenario& scenario) {
  const DesignVariables& d = scenario.design;
  const bool given[] = {d.thrust_N.has_value(), d.stagnation_pressure_Pa.has_value(),
                        d.throat_diameter_m.has_value(), d.exit_diameter_m.has_value()};
  std::vector<FreeKey> free;
  for (std::size_t i = 0; i < std::size(kDefaultRanges); ++i) {
    if (given[i]) free.push_back({kDefaultRanges[i].key, kDefaultRanges[i].low, kDefaultRanges[i].high});
  }
  return free;
}

OptimizeObjective ParseObjective(const std::string& name) {
  if (name == "total_cost") return OptimizeObjective::kTotalCost;
  if (name == "total_mass_kg") return OptimizeObjective::kTotalMass;
  throw ScenarioError(fmt::format("--objective {}: expected total_cost or total_mass_kg", name));
}

std::string ObjectiveName(OptimizeObjective objective) {
  return objective == OptimizeObjective::kTotalMass ? "total_mass_kg" : "total_cost";
}

double ObjectiveOf(OptimizeObjective objective, const SizingResult& design) {
  return objective == OptimizeObjective::kTotalMass ? design.total_mass_kg : design.total_cost;  // eq. 4.56, 4.49
}

ScenarioStudy::ScenarioStudy(const std::string& path, std::vector<std::string> overrides,
                             std::vector<FreeKey> free, OptimizeObjective objective)
    : ScenarioStudy(LoadScenario(path, overrides), overrides, std::move(free), objective) {}

ScenarioStudy::ScenarioStudy(Scenario scenario, std::vector<std::string> overrides, std::vector<FreeKey> free,
                             OptimizeObjective objective)
    : overrides_(std::move(overrides)), free_(std::move(free)), objective_(objective), scenario_(std::move(scenario)) {
  RequireNoTimeline(scenario_, "optimisation (coldgas optimize, coldgas assess's design)");
  const std::string& path = scenario_.path;
  if (free_.empty()) free_ = DefaultFreeKeys(scenario_);
  if (free_.empty()) {
    throw ScenarioError(fmt::format("{}: the scenario gives no nozzle variable to free; give --free KEY=LO:HI", path));
  }
  std::set<std::string> seen;
  for (const FreeKey& f : free_) {
    if (!seen.insert(f.key).second) throw ScenarioError(fmt::format("--free {}: the key is freed twice", f.key));
    keys_.push_back(&FreeScenarioKey(f));
  }
  // The keys' other rules (two or three nozzle variables, say) hold everywhere in the box or
  // nowhere: checked once, mid-box.
  std::vector<double> middle;
  for (const FreeKey& f : free_) middle.push_back(0.5 * (f.low + f.high));
  ScenarioAt(middle);
  RequireEachKeyMovesTheSizing(middle);
}

void ScenarioStudy::RequireEachKeyMovesTheSizing(const std::vector<double>& middle) const {
  // A key that does not enter the sizing ([as_built], [simulation], [blowdown], the replay's tank
  // wall, gas.cp_J_per_kgK which is reported only) leaves the objective and every margin the same
  // at both its bounds, the other keys mid-box: the optimiser could not move on it, and would
  // report the flat optimum on one bound. Refused, saying why. (Where either end has no
  // solution, the key does something: it stays.)
  for (std::size_t j = 0; j < free_.size(); ++j) {
    std::vector<double> at_low = middle, at_high = middle;
    at_low[j] = free_[j].low;
    at_high[j] = free_[j].high;
    const Evaluation low = Evaluate(at_low), high = Evaluate(at_high);
    if (!low.solved || !high.solved || low.objective != high.objective || low.margins.size() != high.margins.size()) {
      continue;
    }
    bool same = true;
    for (std::size_t m = 0; m < low.margins.size(); ++m) same = same && low.margins[m].value == high.margins[m].value;
    if (!same) continue;
    throw ScenarioError(fmt::format("--free {}: key '{}' does not enter the sizing: {} and every criterion's margin are "
                                    "the same at {} and at {}, so optimize cannot move on it (only the replay reads "
                                    "[as_built], [simulation] and the tank wall's keys; gas.cp_J_per_kgK is reported "
                                    "only)",
                                    Spec(free_[j]), free_[j].key, ObjectiveName(objective_), free_[j].low,
                                    free_[j].high));
  }
}

Box ScenarioStudy::box() const {
  Box box;
  for (const FreeKey& f : free_) {
    box.names.push_back(f.key);
    box.lower.push_back(f.low);
    box.upper.push_back(f.high);
  }
  return box;
}

std::vector<std::string> ScenarioStudy::OverridesAt(const std::vector<double>& x) const {
  std::vector<std::string> overrides = overrides_;
  for (std::size_t j = 0; j < free_.size(); ++j) overrides.push_back(free_[j].key + "=" + FormatValue(x[j]));
  return overrides;
}

Scenario ScenarioStudy::ScenarioAt(const std::vector<double>& x) const {
  std::vector<KeyValue> set;  // as the sweep sets its points (studies/sweep.cpp): through the schema
  for (std::size_t j = 0; j < free_.size(); ++j) {
    if (const auto refused = CheckKeyValue(*keys_[j], x[j])) {
      throw ScenarioError(fmt::format("{}: --free {}: {}", scenario_.path, free_[j].key, *refused));
    }
    set.push_back({free_[j].key, x[j]});
  }
  Scenario point = WithValues(scenario_, set);
  if (const auto broken = BrokenScenarioRule(point)) {
    throw ScenarioError(fmt::format("{}: --free: {}", scenario_.path, broken->Text()));
  }
  return point;
}

Evaluation ScenarioStudy::Evaluate(const std::vector<double>& x) const {
  Evaluation evaluation;
  try {
    const SizingResult design = SizeDesign(ScenarioAt(x));
    evaluation.objective = ObjectiveOf(objective_, design);
    for (const Criterion& c : design.criteria) evaluation.margins.push_back({c.name, c.margin});
    evaluation.solved = true;
  } catch (const ScenarioError&) {   // the loader refuses this combination
  } catch (const NoSolutionError&) {  // the model has none here
  } catch (const NumericalError&) {
  }
  return evaluation;
}

CriterionLimit LimitOf(const Criterion& c) {
  // From the criteria table (models/criteria.hpp); a range's limit is the bound that binds
  // (models/sizing.cpp: the nearer one, equal to `limit`).
  const CriterionSpec& spec = SpecOf(c.id);
  const bool lower = spec.sense == CriterionSense::kMinimum ||
                     (spec.sense == CriterionSense::kRange && c.limit == c.lower_limit);
  const std::string_view key = spec.sense == CriterionSense::kRange && lower ? spec.lower_limit_key : spec.limit_key;
  return {std::string(key), spec.unit == "1" ? "" : std::string(spec.unit), lower ? -1 : +1, c.limit};
}

std::vector<LimitPrice> LimitPrices(const OptimizeResult& result, const SizingResult& optimum) {
  std::vector<LimitPrice> prices;
  for (const ShadowPrice& shadow : result.shadow_prices) {
    const auto c = std::find_if(optimum.criteria.begin(), optimum.criteria.end(),
                                [&](const Criterion& k) { return k.name == shadow.name; });
    if (c == optimum.criteria.end()) continue;
    LimitPrice price;
    price.criterion = shadow.name;
    price.limit = LimitOf(*c);
    price.objective_fall_per_unit = shadow.price / std::abs(price.limit.limit);
    price.d_objective_d_limit = -price.limit.relax_direction * price.objective_fall_per_unit;
    price.margin_price = shadow;
    prices.push_back(price);
  }
  return prices;
}

nlohmann::json OptimizeJson(const ScenarioStudy& study, const OptimizeResult& result) {
  Scenario at_optimum;
  const SizingResult design = SizeAt(study, result.optimum.x, at_optimum);
  nlohmann::json box = nlohmann::json::array();
  for (const FreeKey& f : study.free()) box.push_back({{"key", f.key}, {"low", f.low}, {"high", f.high}});
  nlohmann::json shadow_prices = nlohmann::json::object();
  for (const LimitPrice& p : LimitPrices(result, design)) {
    shadow_prices[p.criterion] = {
        {"limit_key", p.limit.key},
        {"limit", p.limit.limit},
        {"limit_unit", p.limit.unit.empty() ? "1" : p.limit.unit},
        {"relax", p.limit.relax_direction > 0 ? "raise" : "lower"},
        {"objective_fall_per_unit", p.objective_fall_per_unit},
        {"d_objective_d_limit", p.d_objective_d_limit},
        {"relative_step", p.margin_price.margin_step},
        {"relaxed_objective", p.margin_price.relaxed_objective},
        {"tightened_objective", std::isnan(p.margin_price.tightened_objective)
                                    ? nlohmann::json(nullptr) : nlohmann::json(p.margin_price.tightened_objective)},
    };
  }
  nlohmann::json starts = nlohmann::json::array();
  for (const auto& x : result.start_points) starts.push_back(Values(study, x));
  nlohmann::json on_bound = nlohmann::json::object();
  for (std::size_t j = 0; j < result.bound_side.size(); ++j) {
    if (result.bound_side[j] != 0) on_bound[study.free()[j].key] = result.bound_side[j] < 0 ? "lower" : "upper";
  }
  nlohmann::json margins = nlohmann::json::object();
  for (const Margin& m : result.optimum.evaluation.margins) margins[m.name] = m.value;

  const OwnDesign own = SizeOwnDesign(study.scenario());
  nlohmann::json comparison = {{"solved", own.solved}};
  if (own.solved) {
    const double own_objective = ObjectiveOf(study.objective(), own.design);
    comparison.update({{"objective", own_objective},
                       {"passes_all", own.design.passes_all()},
                       {"objective_change", result.optimum.evaluation.objective - own_objective}});
  } else {
    comparison["error"] = own.error;
  }
  return {
      {"scenario", study.scenario().path},
      {"objective_name", ObjectiveName(study.objective())},
      {"objective", result.optimum.evaluation.objective},
      {"optimum", Values(study, result.optimum.x)},
      {"box", box},
      {"active_criteria", result.active},
      {"on_box_bound", on_bound},
      {"margins", margins},
      {"criteria_in_force", design.criteria.size()},
      {"shadow_prices", shadow_prices},
      {"scenario_design", comparison},
      {"design", SizingJson(at_optimum, design)},
      {"evaluations", result.evaluations},
      {"grid_evaluations", result.grid.size()},
      {"shadow_evaluations", result.shadow_evaluations},
      {"grid_points_per_axis", result.grid_points_per_axis},
      {"grid_feasible", result.grid_feasible},
      {"start_points", starts},
      {"method", "NLopt LN_COBYLA"},
      {"threads", result.threads},
      {"wall_time_s", result.wall_time_s},
  };
}

}  // namespace coldgas
