// Verification against the report's printed Table 5.3 (the ten designs of Table 5.1), field by
// field, with the 1985 program's equations ("report-program"). The expected values are read from
// tests/data/table53_printed.json (its provenance: tests/data/README.md), never copied by hand.
// Each printed value must be matched within its `expected_residual` (how far a faithful
// re-implementation of the 1985 program lands, in units of the last printed digit; the JSON says
// why where it is not zero) plus one unit of the last printed digit (the rounding of the printout
// itself).

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/sizing.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {
namespace table53_test {

nlohmann::json ReadTable53() {
  std::ifstream in(std::string(COLDGAS_SOURCE_DIR) + "/tests/data/table53_printed.json");
  if (!in) throw std::runtime_error("cannot open " COLDGAS_SOURCE_DIR "/tests/data/table53_printed.json");
  return nlohmann::json::parse(in);
}

std::string CaseFile(int table51_case) {
  return fmt::format("{}/scenarios/inpe3638/case{:02d}.toml", COLDGAS_SOURCE_DIR, table51_case);
}

// One unit of the last printed digit: "387.00" -> 0.01, "1000" -> 1.
double LastDigitUnit(const std::string& printed) {
  const auto dot = printed.find('.');
  return dot == std::string::npos ? 1.0 : std::pow(10.0, -static_cast<double>(printed.size() - dot - 1));
}

// The printout's fields in its own units (Table 5.3 "units": L, daN/cm2 = 1e5 Pa, mm, g, g/s, %).
std::map<std::string, double> PrintoutFields(const SizingResult& r) {
  constexpr double kDaNcm2 = 1e5;
  std::map<std::string, double> f{
      {"VOL", r.tank_volume_m3 * 1e3},       {"PI", r.initial_pressure_Pa / kDaNcm2},
      {"MT", r.total_mass_kg},               {"EP", r.tank_wall_thickness_m * 1e3},
      {"CT", r.total_cost},                  {"XM", r.residual_fraction * 100.0},
      {"MI", r.initial_gas_mass_kg},         {"MF", r.residual_gas_mass_kg},
      {"MS", r.gas_per_correction_kg * 1e3}, {"DM", r.mass_flow_kg_per_s * 1e3},
      {"T1", r.firing_time_s},               {"TD", r.coast_time_s},
      {"TF", r.correction_time_s},           {"FE", r.thrust_N},
      {"POB", r.stagnation_pressure_Pa / kDaNcm2},
      {"DG", r.throat_diameter_m * 1e3},     {"DS", r.exit_diameter_m * 1e3},
      {"L", r.divergent_length_m * 1e3},
  };
  const std::map<std::string, const Station*> stations{
      {"R", &r.tank}, {"SR", &r.tank_outlet}, {"E", &r.nozzle_inlet}, {"G", &r.throat}, {"S", &r.exit}};
  for (const auto& [name, s] : stations) {
    f["M." + name] = s->mach;
    f["V." + name] = s->velocity_m_per_s;
    f["C." + name] = s->sound_speed_m_per_s;
    f["D." + name] = s->diameter_m * 1e3;
    f["P." + name] = s->pressure_Pa / kDaNcm2;
    f["T." + name] = s->temperature_K;
    f["RO." + name] = s->density_kg_per_m3;
    f["P0." + name] = s->stagnation_pressure_Pa / kDaNcm2;
    f["T0." + name] = s->stagnation_temperature_K;
    f["RO0." + name] = s->stagnation_density_kg_per_m3;
  }
  return f;
}

class Table53 : public ::testing::TestWithParam<int> {};

TEST_P(Table53, EveryPrintedValueWithinItsExpectedResidualPlusOneDigit) {
  const int table51_case = GetParam();
  const nlohmann::json printed = ReadTable53().at("cases").at(std::to_string(table51_case));
  const Scenario scenario = LoadScenario(CaseFile(table51_case));
  ASSERT_EQ(scenario.model.equations, EquationSet::kReportProgram);
  const SizingResult design = SizeDesign(scenario);
  const std::map<std::string, double> computed = PrintoutFields(design);

  int compared = 0;
  for (const auto& [field, entry] : printed.at("table53").items()) {
    ASSERT_TRUE(computed.count(field)) << "no computed value for printed field " << field;
    const std::string printed_str = entry.at("printed_str");
    const double unit = LastDigitUnit(printed_str);
    const double tolerance = (std::fabs(entry.at("expected_residual").get<double>()) + 1.0) * unit;
    const double value = computed.at(field);
    EXPECT_NEAR(value, entry.at("printed").get<double>(), tolerance)
        << "case " << table51_case << " (" << printed.at("printout").get<std::string>() << ") field " << field
        << ": printed " << printed_str << ", computed " << fmt::format("{:.6g}", value)
        << ", off by " << fmt::format("{:.2f}", (value - entry.at("printed").get<double>()) / unit)
        << " units of the last digit; " << entry.at("note").get<std::string>();
    ++compared;
  }
  EXPECT_EQ(compared, 68) << "Table 5.3 prints 68 values per case";
}

// Table 5.1's verdict on the five criteria, case by case, and the report's choice: case 8 is the
// cheapest design that passes them all.
TEST(Table51, CriteriaVerdictsAndTheCheapestPassingDesignIsCase8) {
  const nlohmann::json cases = ReadTable53().at("cases");
  const std::map<std::string, std::string> criterion_of{
      {"p_i<=190", "max_initial_pressure"}, {"t1>=0.4", "min_firing_time"}, {"D_r<=280mm", "max_tank_diameter"},
      {"D_r/e_p<=102", "max_diameter_to_thickness"}, {"0.8<=D_g<=2.0mm", "throat_diameter"}};
  int cheapest = 0;
  double cheapest_cost = INFINITY;
  for (int n = 1; n <= 10; ++n) {
    const SizingResult design = SizeDesign(LoadScenario(CaseFile(n)));
    ASSERT_EQ(design.criteria.size(), 5u);
    for (const auto& [printed_name, verdict] : cases.at(std::to_string(n)).at("passes_criteria").items()) {
      const auto& name = criterion_of.at(printed_name);
      const auto it = std::find_if(design.criteria.begin(), design.criteria.end(),
                                   [&](const Criterion& c) { return c.name == name; });
      ASSERT_NE(it, design.criteria.end()) << name;
      EXPECT_EQ(it->pass, verdict.get<bool>()) << "case " << n << " criterion " << printed_name
                                               << ": value " << it->value << ", limit " << it->limit;
      EXPECT_EQ(it->pass, it->margin >= 0.0) << "case " << n << " " << name << ": pass and margin disagree";
    }
    if (design.passes_all() && design.total_cost < cheapest_cost) {
      cheapest = n;
      cheapest_cost = design.total_cost;
    }
  }
  EXPECT_EQ(cheapest, 8);
}

INSTANTIATE_TEST_SUITE_P(AllTenCases, Table53, ::testing::Range(1, 11),
                         [](const auto& info) { return fmt::format("case{:02d}", info.param); });

}  // namespace
}  // namespace coldgas
