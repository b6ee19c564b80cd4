#pragma once
/// The design criteria, once (issue 26 item 3): each criterion's identity, its name in the
/// formats, the scenario key of its limit, the unit of its value and limit, and its sense. The
/// sizing (models/sizing.cpp) evaluates them; every reader and writer (the size JSON and report,
/// the sweep file's pass_/margin_ columns, optimize's shadow prices, the HTML report) names and
/// describes a criterion from this table. A test checks every limit key against the scenario
/// loader's key table (scenario/scenario_schema.hpp): the key exists, in this unit.

#include <cstdint>
#include <span>
#include <string_view>

namespace coldgas {

/// The criteria in the order the sizing lists them. The first five are the report's (ch. 4,
/// sec. 4.2 list and ch. 5); the others are in force only when their key is given.
enum class CriterionId : std::uint8_t {
  kMaxInitialPressure,      // p_i <= limits.max_initial_pressure_Pa
  kMinFiringTime,           // t_1 >= limits.min_firing_time_s
  kMaxTankDiameter,         // D_r <= limits.max_tank_diameter_m
  kMaxDiameterToThickness,  // D_r / e_p <= limits.max_diameter_to_thickness (0.2 E / sigma_ad when left out)
  kThroatDiameter,          // limits.min_throat_diameter_m <= D_g <= limits.max_throat_diameter_m
  kMaxCorrectionTime,       // t_f <= mission.max_correction_time_s, when given
  kMaxOperatingPressure,    // the real gas's pressure at satellite.max_temperature_K <= limits.max_initial_pressure_Pa, when given
  kMinBurstFactor,          // a COPV, in kMaxDiameterToThickness's place: p_b / p_i >= limits.min_burst_factor (AIAA S-081)
};

/// Which way a criterion's value must lie from its limit.
enum class CriterionSense : std::uint8_t {
  kMaximum,  // value <= limit; relaxed by raising the limit
  kMinimum,  // value >= limit; relaxed by lowering it
  kRange,    // lower <= value <= upper (the margin is the nearer bound's)
};

struct CriterionSpec {
  CriterionId id;
  std::string_view name;             // in the formats: "max_initial_pressure"
  CriterionSense sense;
  std::string_view limit_key;        // the scenario key of the limit; a range: its upper bound's
  std::string_view lower_limit_key;  // a range: its lower bound's key; "" otherwise
  std::string_view unit;             // of the value and the limit, SI as inside: "Pa", "s", "m", "1"
  std::string_view value;            // what is compared, one line
};

/// Every criterion, in CriterionId order.
std::span<const CriterionSpec> CriterionSpecs();

/// The row of `id`.
const CriterionSpec& SpecOf(CriterionId id);

/// The row named `name`, or null.
const CriterionSpec* FindCriterionSpec(std::string_view name);

}  // namespace coldgas
