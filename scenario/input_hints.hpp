#pragma once
/// Hints about values the loader accepts but an engineer rarely means: a number far outside the
/// range engineers use for its key, where a unit slip is the likely cause (880 for a yield strength
/// in Pa: MPa meant). They warn and never refuse: the key's range (docs/scenario-format.md) decides
/// what is bad input.

#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace coldgas {

/// One warning per suspicious key, naming the key, its value and the likely slip.
std::vector<std::string> UnitSlipWarnings(const Scenario& scenario);

}  // namespace coldgas
