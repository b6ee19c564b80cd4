// The transport correlations of helium and argon (models/helium_transport.hpp, models/real_gas.hpp)
// against the check values of their data files (models/fluids/data/helium_transport.json and
// argon_transport.json, read here, never copied by hand):
//  - argon: Lemmon & Jacobsen (2004) Table V, every value within half a unit of its last printed
//    decimal (the file's k_B = 1.380658e-23 J/K reproduces the near-critical conductivity);
//  - helium: the published values of Arp et al. (1998) and Hands & Arp (1981) at (T, p), each to
//    its printed digits where the file says an EOS of today reproduces it, and otherwise off by the
//    deviation the file's note states, to that note's printed digits; and the file's states
//    computed from its own formulas at given (T, rho), every term to 1e-12 relative;
//  - the generated table holds exactly the file's doubles.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/errors.hpp"
#include "models/fluids/fluid.hpp"
#include "models/helium_transport.hpp"
#include "models/real_gas.hpp"
#include "tests/models/fluid_data.hpp"

namespace coldgas {
namespace transport_test {

using test_fluids::ReadData;

/// |ours - printed| in half units of the printed value's last decimal (<= 1: the printed digits).
double InPrintedHalfUnits(double ours, double printed, int decimals) {
  return std::fabs(ours - printed) / (0.5 * std::pow(10.0, -decimals) + 1e-12 * std::fabs(printed));
}

/// The density of (p, T) as the authors' tables mean it: the gas root, or the liquid's where the
/// state is above the vapour pressure.
double DensityAt(const Fluid& fluid, double pressure_Pa, double temperature_K) {
  try {
    return DensityFromPressureTemperature(fluid, pressure_Pa, temperature_K, DensityRoot::kGas);
  } catch (const NoSolutionError&) {
    return DensityFromPressureTemperature(fluid, pressure_Pa, temperature_K, DensityRoot::kLiquid);
  }
}

// ---------------------------------------------------------------------------------------------
// Argon.

TEST(ArgonTransport, LemmonJacobsen2004TableV) {
  const Fluid& ar = Argon();
  const nlohmann::json rows =
      ReadData("argon_transport.json")["check_values"]["published"]["lemmon2004_table5"]["rows"];
  ASSERT_EQ(rows.size(), 6u);
  double worst = 0.0;
  for (const nlohmann::json& row : rows) {
    const double t = row["T_K"], rho = row["rho_mol_per_dm3"].get<double>() * 1e3 * ar.molar_mass_kg_per_mol;
    SCOPED_TRACE(testing::Message() << t << " K, " << row["rho_mol_per_dm3"] << " mol/dm3");
    const TransportProperties tp = TransportFromDensityTemperature(ar, rho, t);
    const double eta = tp.viscosity_Pa_s * 1e6, lambda = tp.thermal_conductivity_W_per_mK * 1e3;
    const double eta_units = InPrintedHalfUnits(eta, row["eta_uPa_s"], row["decimals"]["eta_uPa_s"]);
    const double lambda_units = InPrintedHalfUnits(lambda, row["lambda_mW_per_m_K"], row["decimals"]["lambda_mW_per_m_K"]);
    EXPECT_LE(eta_units, 1.0) << "eta " << eta << " uPa s";
    EXPECT_LE(lambda_units, 1.0) << "lambda " << lambda << " mW/(m K)";
    worst = std::max({worst, eta_units, lambda_units});
    std::printf("argon Table V %7.2f K %5.1f mol/dm3: eta %.5f uPa s (printed %s), lambda %.5f mW/(m K) (printed %s)\n",
                t, row["rho_mol_per_dm3"].get<double>(), eta, row["eta_uPa_s"].dump().c_str(), lambda,
                row["lambda_mW_per_m_K"].dump().c_str());
  }
  std::printf("argon Table V, 6 states x 2: worst %.3f half-units\n", worst);
}

TEST(ArgonTransport, GeneratedConstantsAreTheFilesCriticalTerm) {
  const nlohmann::json c =
      ReadData("argon_transport.json")["transport"]["thermal_conductivity"]["critical_enhancement"];
  const LemmonJacobsenTransport& tr = *Argon().transport;
  EXPECT_EQ(tr.boltzmann_J_per_K, c["k_B_J_per_K"].get<double>());
  EXPECT_EQ(tr.critical_pressure_Pa, c["p_c_Pa"].get<double>());
  EXPECT_EQ(tr.critical_density_mol_per_m3, c["rho_c_mol_per_m3"].get<double>());
  EXPECT_EQ(tr.qd_per_m, c["qD_per_m"].get<double>());
  EXPECT_EQ(tr.reference_temperature_K, c["T_ref_K"].get<double>());
  // Nitrogen keeps the SI k_B its form text names and its EOS's critical point.
  EXPECT_EQ(Nitrogen().transport->boltzmann_J_per_K, 1.380649e-23);
  EXPECT_EQ(Nitrogen().transport->critical_density_mol_per_m3, Nitrogen().critical_density_mol_per_m3);
}

// ---------------------------------------------------------------------------------------------
// Helium.

const nlohmann::json& HeliumData() {
  static const nlohmann::json d = ReadData("helium_transport.json");
  return d;
}

TEST(HeliumTransport, GeneratedTableHoldsTheFilesNumbers) {
  const HeliumTransport& he = *Helium().helium_transport;
  EXPECT_EQ(Helium().transport, nullptr);
  const nlohmann::json& v = HeliumData()["transport"]["viscosity"];
  const nlohmann::json& k = HeliumData()["transport"]["thermal_conductivity"];
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(he.L[i], v["L"][i].get<double>());
    EXPECT_EQ(he.B[i], v["B"][i].get<double>());
    EXPECT_EQ(he.C[i], v["C"][i].get<double>());
    EXPECT_EQ(he.D[i], v["D"][i].get<double>());
    EXPECT_EQ(he.x_powers[i], v["x_powers"][i].get<int>());
  }
  for (std::size_t j = 0; j < 11; ++j) {
    EXPECT_EQ(he.excess_n[j], k["excess"]["n"][j].get<double>());
    EXPECT_EQ(he.excess_t_thirds[j], k["excess"]["t_thirds"][j].get<int>());
  }
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(he.dilute_c[i], k["dilute"]["c"][i].get<double>());
  EXPECT_EQ(he.C1, k["critical_enhancement"]["C1"].get<double>());
  EXPECT_EQ(he.C2, k["critical_enhancement"]["C2"].get<double>());
  EXPECT_EQ(he.critical_rhoc_kg_per_m3, k["critical_enhancement"]["rhoc_kg_per_m3"].get<double>());
  EXPECT_EQ(HeliumData()["molar_mass_kg_per_mol"].get<double>(), Helium().molar_mass_kg_per_mol);
}

// The states computed from the file's own formulas with helium_eos.json at given (T, rho): every
// term to 1e-12 relative (what the file says an implementation should reproduce; double rounding
// through exp and pow of these sums is ~1e-15). A zero term (lambdac outside 3.5-12 K) exactly 0.
TEST(HeliumTransport, ComputedStatesOfTheDataFile) {
  const Fluid& he = Helium();
  const nlohmann::json& rows = HeliumData()["check_values"]["computed_from_this_file"]["rows"];
  ASSERT_EQ(rows.size(), 11u);
  const auto expect_relative = [](double ours, double theirs, const char* what) {
    if (theirs == 0.0) {
      EXPECT_EQ(ours, 0.0) << what;
    } else {
      EXPECT_NEAR(ours / theirs, 1.0, 1e-12) << what << ": " << ours << " against " << theirs;
    }
  };
  for (const nlohmann::json& row : rows) {
    const double t = row["T_K"], rho = row["rho_kg_per_m3"];
    SCOPED_TRACE(testing::Message() << t << " K, " << row["rho_mol_per_m3"] << " mol/m3");
    EXPECT_NEAR(rho / (row["rho_mol_per_m3"].get<double>() * he.molar_mass_kg_per_mol), 1.0, 1e-15);
    expect_relative(PressureFromDensityTemperature(he, rho, t), row["p_Pa_from_helium_eos"], "p");
    const HeliumTransportTerms terms = HeliumTransportFromDensityTemperature(he, rho, t);
    expect_relative(terms.viscosity_Pa_s, row["eta_Pa_s"], "eta");
    expect_relative(terms.dilute_conductivity_W_per_mK, row["lambda0_W_per_m_K"], "lambda0");
    expect_relative(terms.excess_conductivity_W_per_mK, row["lambdae_W_per_m_K"], "lambdae");
    expect_relative(terms.critical_conductivity_W_per_mK, row["lambdac_W_per_m_K"], "lambdac");
    expect_relative(terms.thermal_conductivity_W_per_mK, row["lambda_W_per_m_K"], "lambda");
    if (row.contains("W")) expect_relative(terms.crossover_W, row["W"], "W");
    const TransportProperties tp = TransportFromDensityTemperature(he, rho, t);
    EXPECT_EQ(tp.viscosity_Pa_s, terms.viscosity_Pa_s);
    EXPECT_EQ(tp.thermal_conductivity_W_per_mK, terms.thermal_conductivity_W_per_mK);
  }
}

/// The deviation a row's note states ("-0.54 %", "+2.1 %"), and its number of decimals.
struct StatedDeviation {
  double percent = 0.0;
  int decimals = 0;
};
StatedDeviation NoteDeviation(const std::string& note) {
  std::smatch match;
  EXPECT_TRUE(std::regex_search(note, match, std::regex(R"(([+-]?\d+)\.(\d+) %)"))) << note;
  return {std::stod(match[1].str() + "." + match[2].str()), static_cast<int>(match[2].str().size())};
}

/// One published row: to its printed digits when the file says today's EOS reproduces it; else
/// the deviation (ours - printed)/printed equals the note's to the note's printed digits.
void ExpectPublishedRow(const nlohmann::json& row, double ours, const std::string& key, double to_printed_unit) {
  const double printed = row[key].get<double>();
  const int decimals = row["decimals"].get<int>();
  const double value = ours * to_printed_unit;
  if (row["reproducible_with_helium_eos"].get<bool>()) {
    EXPECT_LE(InPrintedHalfUnits(value, printed, decimals), 1.0) << key << " " << value << " (printed " << printed << ")";
    std::printf("  %6.2f K %5.2f MPa: %s %.6g (printed %s)\n", row["T_K"].get<double>(), row["p_MPa"].get<double>(),
                key.c_str(), value, row[key].dump().c_str());
    return;
  }
  const StatedDeviation stated = NoteDeviation(row["note"].get<std::string>());
  const double percent = 100.0 * (value - printed) / printed;
  EXPECT_LE(InPrintedHalfUnits(percent, stated.percent, stated.decimals), 1.0)
      << key << " " << value << " is " << percent << " % off the printed " << printed << "; the note says "
      << stated.percent << " %";
  std::printf("  %6.2f K %5.2f MPa: %s %.6g (printed %s): %+.3f %% (note: %+.*f %%)\n", row["T_K"].get<double>(),
              row["p_MPa"].get<double>(), key.c_str(), value, row[key].dump().c_str(), percent, stated.decimals,
              stated.percent);
}

TEST(HeliumTransport, ArpMcCartyFriend1998Viscosity) {
  const Fluid& he = Helium();
  const nlohmann::json& rows = HeliumData()["check_values"]["published"]["arp1998_viscosity"]["rows"];
  ASSERT_EQ(rows.size(), 3u);
  for (const nlohmann::json& row : rows) {
    const double t = row["T_K"], p = row["p_MPa"].get<double>() * 1e6;
    SCOPED_TRACE(testing::Message() << t << " K, " << p << " Pa");
    const double rho = DensityAt(he, p, t);
    ExpectPublishedRow(row, TransportFromDensityTemperature(he, rho, t).viscosity_Pa_s, "eta_uPa_s", 1e6);
  }
}

TEST(HeliumTransport, HandsArp1981Table4Conductivity) {
  const Fluid& he = Helium();
  const nlohmann::json& rows = HeliumData()["check_values"]["published"]["hands1981_table4"]["rows"];
  ASSERT_EQ(rows.size(), 17u);
  for (const nlohmann::json& row : rows) {
    const double t = row["T_K"], p = row["p_MPa"].get<double>() * 1e6;
    SCOPED_TRACE(testing::Message() << t << " K, " << p << " Pa");
    const double rho = DensityAt(he, p, t);
    ExpectPublishedRow(row, TransportFromDensityTemperature(he, rho, t).thermal_conductivity_W_per_mK,
                       "lambda_W_per_m_K", 1.0);
  }
}

// The file's form note: at 100 K exp(L) = 97.650 and eta0_high = 95.682 micro-g/(cm s), so the
// dilute viscosity drops by 2.0 % across 100 K (as CoolProp and pychemqt switch).
TEST(HeliumTransport, ViscosityStepsDownAcross100K) {
  const Fluid& he = Helium();
  const double below = TransportFromDensityTemperature(he, 0.0, 100.0).viscosity_Pa_s;
  const double above = TransportFromDensityTemperature(he, 0.0, std::nextafter(100.0, 200.0)).viscosity_Pa_s;
  EXPECT_LE(InPrintedHalfUnits(below * 1e7, 97.650, 3), 1.0) << below * 1e7;
  EXPECT_LE(InPrintedHalfUnits(above * 1e7, 95.682, 3), 1.0) << above * 1e7;
  EXPECT_LE(InPrintedHalfUnits(100.0 * (above - below) / below, -2.0, 1), 1.0);
}

}  // namespace
}  // namespace coldgas
