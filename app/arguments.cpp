// The arguments the commands and the Python functions share (app/arguments.hpp).
#include "app/arguments.hpp"

#include <charconv>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "scenario/scenario.hpp"

namespace coldgas {

std::string ArgumentText(const IntegerArgument& argument, ArgumentSource source, std::string_view shown) {
  return source == ArgumentSource::kCommandLine ? fmt::format("{} {}", argument.option, shown)
                                                : fmt::format("{}={}", argument.keyword, shown);
}

std::uint64_t CheckIntegerArgument(const IntegerArgument& argument, ArgumentSource source, std::string_view text,
                                   std::string_view shown) {
  const auto refuse = [&]() -> std::uint64_t {
    throw ScenarioError(fmt::format("{}: expected an integer in [{}, {}]",
                                    ArgumentText(argument, source, shown.empty() ? text : shown), argument.min,
                                    argument.max));
  };
  const bool negative = text.starts_with('-');
  const std::string_view digits = negative ? text.substr(1) : text;
  if (digits.empty() || digits.find_first_not_of("0123456789") != std::string_view::npos) return refuse();
  std::uint64_t magnitude = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), magnitude);
  if (error != std::errc() || end != digits.data() + digits.size()) return refuse();  // above 2^64 - 1
  if (negative && magnitude != 0) return refuse();  // every range starts at 0 or above
  if (magnitude < argument.min || magnitude > argument.max) return refuse();
  return magnitude;
}

void CheckIntegerArgument(const IntegerArgument& argument, ArgumentSource source, long long value) {
  CheckIntegerArgument(argument, source, std::to_string(value));
}

void CheckPositiveNumber(std::string_view command, std::string_view argument, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw ScenarioError(fmt::format("{}: {}{}: expected a number > 0", command, argument, value));
  }
}

}  // namespace coldgas
