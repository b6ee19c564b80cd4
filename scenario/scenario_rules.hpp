#pragma once
/// The rules that join several keys of a scenario, once. The loader cites the file's line of the
/// first key (scenario/scenario.cpp); a sweep point, a Monte Carlo run and an optimiser's point
/// (typed scenarios changed in code) print the same message without it.

#include <optional>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace coldgas {

/// A rule joining keys that a scenario breaks.
struct BrokenRule {
  /// The keys the rule joins, dotted ("thrusters.count"); the first is the one whose line the
  /// loader cites (a section alone, "design", cites its header).
  std::vector<std::string> keys;
  /// The first key's value as the typed scenario holds it ("3"), when the message is about that one
  /// value ("key 'K' = V: " then `message`; the loader shows the file's text of V instead). Empty
  /// when `message` is the whole message.
  std::string value;
  std::string message;

  /// The message without a file or line: "key 'K' = V: message", or the message.
  std::string Text() const;
};

/// The first rule joining keys that `scenario` breaks, or empty: an even thrusters.count;
/// thrusters.axes 1 or 3; gas.model = "reference" with a gas the reference equations know and its
/// R within 1 %; tank.heat_transfer = "wall" with a gas with transport correlations and without
/// simulation.rewarming = "relaxation"; satellite.max_temperature_K with a reference gas; two or
/// three of the nozzle variables of [design]; limits.min_throat_diameter_m below the max.
std::optional<BrokenRule> BrokenScenarioRule(const Scenario& scenario);

}  // namespace coldgas
