#pragma once
/// "Did you mean": the known name a user most likely meant by a wrong one.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace coldgas {

/// The known name closest to `wrong`: a small edit distance (typos), a known name that extends
/// it (a unit suffix left out: "length" -> "length_m"), or the same key in another section
/// ("thrusters.thrust_N" -> "design.thrust_N"); empty when none is close.
std::optional<std::string> Suggest(std::string_view wrong, const std::vector<std::string>& known);

/// ": did you mean 'design.thrust_N'?" (or "[design]" for a section), or "".
std::string DidYouMean(std::string_view wrong, const std::vector<std::string>& known, bool as_section);

}  // namespace coldgas
