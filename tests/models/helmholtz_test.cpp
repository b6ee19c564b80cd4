// The reference equations of state (models/helmholtz.hpp, models/real_gas.hpp) against the check
// values of their data files (models/fluids/data/*.json, read here, never copied by hand):
//  - CoolProp's states of each fluid (full double precision; computed by CoolProp from the same
//    coefficients), with the two caveats the files name;
//  - the published tables of Span et al. (2000) pp. 1403 and 1410 and Lemmon & Jacobsen (2004)
//    Table V, each value within half a unit of its last printed decimal;
// and against themselves: the derivatives of alpha and the thermodynamic identities by finite
// differences, the ideal-gas limit, inversions round trips, and the reporting of invalid states.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/errors.hpp"
#include "models/fluids/fluid.hpp"
#include "models/real_gas.hpp"
#include "models/roots.hpp"
#include "tests/models/fluid_data.hpp"

namespace coldgas {
namespace helmholtz_test {

using test_fluids::ReadData;

struct FluidData {
  const Fluid& fluid;
  const char* file;
};
const FluidData kFluids[] = {
    {Nitrogen(), "nitrogen_span2000.json"},
    {Helium(), "helium_eos.json"},
    {Argon(), "argon_eos.json"},
};

double M(const Fluid& fluid) { return fluid.molar_mass_kg_per_mol; }

// ---------------------------------------------------------------------------------------------
// The generated tables hold exactly the doubles of the JSON copies (tools/gen_fluid_tables.py).

void ExpectSameNumbers(const std::vector<double>& json, const std::vector<double>& cpp, const std::string& what) {
  ASSERT_EQ(json.size(), cpp.size()) << what;
  for (size_t i = 0; i < json.size(); ++i) EXPECT_EQ(json[i], cpp[i]) << what << " [" << i << "]";
}

TEST(FluidTables, GeneratedTablesMatchTheDataCopy) {
  for (const FluidData& data : kFluids) {
    const nlohmann::json d = ReadData(data.file);
    const Fluid& f = data.fluid;
    SCOPED_TRACE(data.file);
    EXPECT_EQ(f.molar_mass_kg_per_mol, d["molar_mass_kg_per_mol"].get<double>());
    EXPECT_EQ(f.gas_constant_J_per_molK, d["gas_constant_J_per_mol_K"].get<double>());
    EXPECT_EQ(f.reducing_temperature_K, d["reducing"]["T_K"].get<double>());
    EXPECT_EQ(f.reducing_density_mol_per_m3, d["reducing"]["rho_mol_per_m3"].get<double>());
    EXPECT_EQ(f.critical_pressure_Pa, d["critical"]["p_Pa"].get<double>());
    EXPECT_EQ(f.critical_density_mol_per_m3, d["critical"]["rho_mol_per_m3"].get<double>());
    EXPECT_EQ(f.minimum_temperature_K, d["validity"]["T_min_K"].get<double>());
    EXPECT_EQ(f.maximum_pressure_Pa, d["validity"]["p_max_Pa"].get<double>());
    const nlohmann::json& power = d["residual_part"]["power"];
    std::vector<double> n, dd, t, l;
    for (const ResidualPowerTerm& term : f.residual.power) {
      n.push_back(term.n);
      dd.push_back(term.d);
      t.push_back(term.t);
      l.push_back(term.l);
    }
    ExpectSameNumbers(power["n"].get<std::vector<double>>(), n, "power n");
    ExpectSameNumbers(power["d"].get<std::vector<double>>(), dd, "power d");
    ExpectSameNumbers(power["t"].get<std::vector<double>>(), t, "power t");
    ExpectSameNumbers(power["l"].get<std::vector<double>>(), l, "power l");
    const nlohmann::json& gauss = d["residual_part"]["gaussian"];
    std::vector<double> gn, geta, gbeta, ggamma, geps;
    for (const GaussianTerm& term : f.residual.gaussian) {
      gn.push_back(term.n);
      geta.push_back(term.eta);
      gbeta.push_back(term.beta);
      ggamma.push_back(term.gamma);
      geps.push_back(term.epsilon);
    }
    ExpectSameNumbers(gauss["n"].get<std::vector<double>>(), gn, "gaussian n");
    ExpectSameNumbers(gauss["eta"].get<std::vector<double>>(), geta, "gaussian eta");
    ExpectSameNumbers(gauss["beta"].get<std::vector<double>>(), gbeta, "gaussian beta");
    ExpectSameNumbers(gauss["gamma"].get<std::vector<double>>(), ggamma, "gaussian gamma");
    ExpectSameNumbers(gauss["epsilon"].get<std::vector<double>>(), geps, "gaussian epsilon");
    for (const nlohmann::json& term : d["ideal_gas_part"]["terms"]) {
      if (term["type"] == "lead") {
        EXPECT_EQ(f.ideal.lead_a1, term["a1"].get<double>());
        EXPECT_EQ(f.ideal.lead_a2, term["a2"].get<double>());
      } else if (term["type"] == "log_tau") {
        EXPECT_EQ(f.ideal.log_tau_a, term["a"].get<double>());
      } else if (term["type"] == "enthalpy_entropy_offset") {
        EXPECT_EQ(f.ideal.offset_a1, term["a1"].get<double>());
        EXPECT_EQ(f.ideal.offset_a2, term["a2"].get<double>());
      } else if (term["type"] == "planck_einstein") {
        ASSERT_EQ(f.ideal.planck_einstein.size(), 1u);
        EXPECT_EQ(f.ideal.planck_einstein[0].n, term["n"][0].get<double>());
        EXPECT_EQ(f.ideal.planck_einstein[0].theta, term["theta"][0].get<double>());
      } else if (term["type"] == "power") {
        ASSERT_EQ(f.ideal.power.size(), term["n"].size());
        for (size_t i = 0; i < f.ideal.power.size(); ++i) EXPECT_EQ(f.ideal.power[i].n, term["n"][i].get<double>());
      }
    }
    const nlohmann::json& anc = d["ancillaries_for_initial_guesses"];
    for (const auto& [key, curve] : {std::pair{"pS", &f.saturation_pressure},
                                     {"rhoL", &f.saturated_liquid_density},
                                     {"rhoV", &f.saturated_vapour_density}}) {
      std::vector<double> an, at;
      for (const AncillaryTerm& term : curve->terms) {
        an.push_back(term.n);
        at.push_back(term.t);
      }
      ExpectSameNumbers(anc[key]["n"].get<std::vector<double>>(), an, std::string(key) + " n");
      ExpectSameNumbers(anc[key]["t"].get<std::vector<double>>(), at, std::string(key) + " t");
      EXPECT_EQ(curve->reducing_value, anc[key]["reducing_value"].get<double>());
    }
    // Nitrogen's transport is in its EOS file, argon's in argon_transport.json; helium's own
    // forms are checked in tests/models/transport_test.cpp.
    if (f.helium_transport != nullptr) {
      EXPECT_EQ(f.transport, nullptr);
      continue;
    }
    const nlohmann::json transport =
        d.contains("transport") ? d["transport"] : ReadData(std::string(f.name) + "_transport.json")["transport"];
    ASSERT_NE(f.transport, nullptr);
    const nlohmann::json& v = transport["viscosity"];
    const nlohmann::json& k = transport["thermal_conductivity"];
    std::vector<double> vn, kn, b(f.transport->collision_b.begin(), f.transport->collision_b.end());
    for (const TransportTerm& term : f.transport->viscosity_residual) vn.push_back(term.n);
    for (const TransportTerm& term : f.transport->conductivity_residual) kn.push_back(term.n);
    ExpectSameNumbers(v["b"].get<std::vector<double>>(), b, "collision b");
    ExpectSameNumbers(v["N_Pa_s"].get<std::vector<double>>(), vn, "viscosity N");
    ExpectSameNumbers(k["N_W_per_m_K"].get<std::vector<double>>(), kn, "conductivity N");
    EXPECT_EQ(f.transport->dilute_conductivity_A0_W_per_mK, k["A_W_per_m_K"][0].get<double>());
    EXPECT_EQ(f.transport->xi0_m, k["critical_enhancement"]["xi0_m"].get<double>());
  }
}

TEST(FluidTables, GasLookupByName) {
  EXPECT_EQ(GasFromName("nitrogen"), Gas::kNitrogen);
  EXPECT_EQ(GasFromName("Helium"), Gas::kHelium);
  EXPECT_EQ(GasFromName("AR"), Gas::kArgon);
  EXPECT_EQ(GasFromName("N2"), Gas::kNitrogen);
  EXPECT_FALSE(GasFromName("hydrogen").has_value());
  EXPECT_EQ(FluidOf(Gas::kNitrogen).name, "nitrogen");
  EXPECT_EQ(FluidOf(Gas::kHelium).name, "helium");
  EXPECT_EQ(FluidOf(Gas::kArgon).name, "argon");
}

// ---------------------------------------------------------------------------------------------
// CoolProp's states: (T, rho) in, p, h, s out, printed to full double precision.

TEST(ReferenceEos, CoolPropStatesOfEachFluid) {
  for (const FluidData& data : kFluids) {
    const nlohmann::json d = ReadData(data.file);
    const Fluid& f = data.fluid;
    for (const nlohmann::json& st : d["check_values"]["coolprop_states"]["states"]) {
      const std::string name = st["name"];
      SCOPED_TRACE(std::string(f.name) + " " + name);
      const double t = st["T_K"], rho = st["rho_mol_per_m3"];
      const FluidState s = StateFromDensityTemperature(f, rho * M(f), t);
      // p: 1e-12 relative. Except: the 'critical' and 'reducing' p of nitrogen and argon are the
      // paper's p_c, not the equation's p at (T_c, rho_c), which is 1.31e-7 (N2) and 1.12e-7 (Ar)
      // higher (a 50-digit evaluation of the equation agrees): 2e-7 there. In the triple-point
      // liquid, 1 + delta alphar_d ~ 1e-3 is a difference of order-one sums and CoolProp's p carries
      // that rounding: argon's is 3.70e-10 from the 50-digit value (ours 8e-13 from it), nitrogen's
      // 8e-12: 1e-9 there. Argon's triple_vapor p is the liquid's; the equation gives 68892.770 Pa at
      // that rho (4.3e-6 higher; file caveat): 1e-5.
      double p_tolerance = 1e-12;
      if ((name == "critical" || name == "reducing") && f.name != "helium") p_tolerance = 2e-7;
      if (name == "triple_liquid") p_tolerance = 1e-9;
      if (name == "triple_vapor" && f.name == "argon") p_tolerance = 1e-5;
      EXPECT_NEAR(s.pressure_Pa / st["p_Pa"].get<double>(), 1.0, p_tolerance);
      if (name == "reducing" && f.name != "helium") continue;  // h, s not of this equation (file caveat)
      // h and s: 1e-12 relative, a few roundings of sums of order-one terms.
      EXPECT_NEAR(s.enthalpy_J_per_kg * M(f), st["h_J_per_mol"].get<double>(),
                  1e-12 * std::fabs(st["h_J_per_mol"].get<double>()) + 1e-12);
      EXPECT_NEAR(s.entropy_J_per_kgK * M(f), st["s_J_per_mol_K"].get<double>(),
                  1e-12 * std::fabs(st["s_J_per_mol_K"].get<double>()) + 1e-12);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Published tables. Each printed value must be met within half a unit of its last printed
// decimal (the rounding of the table), plus 1e-9 relative for the binary representation of the
// printed number. The table was computed by the authors from the same equation; the two
// constants CoolProp stores differently (rho_r 1.3e-7 relative, theta 6e-8) move the values far
// less than half a printed unit.

double MolarValue(const Fluid& f, const FluidState& s, const std::string& base) {
  if (base == "rho_mol_per_dm3") return s.density_kg_per_m3 / M(f) * 1e-3;
  if (base == "u_J_per_mol") return s.internal_energy_J_per_kg * M(f);
  if (base == "h_J_per_mol") return s.enthalpy_J_per_kg * M(f);
  if (base == "s_J_per_mol_K") return s.entropy_J_per_kgK * M(f);
  if (base == "cv_J_per_mol_K") return s.cv_J_per_kgK * M(f);
  if (base == "cp_J_per_mol_K") return s.cp_J_per_kgK * M(f);
  if (base == "w_m_per_s") return s.speed_of_sound_m_per_s;
  if (base == "p_MPa") return s.pressure_Pa * 1e-6;
  throw std::runtime_error("unknown property " + base);
}

double HalfUnit(int decimals) { return 0.5 * std::pow(10.0, -decimals); }

// How far `ours` is from `printed`, in half units of the last printed decimal (<= 1 passes).
double InHalfUnits(double ours, double printed, int decimals) {
  return std::fabs(ours - printed) / (HalfUnit(decimals) + 1e-9 * std::fabs(printed));
}

const nlohmann::json& Published() {
  static const nlohmann::json d = ReadData("nitrogen_span2000.json")["check_values"]["published"];
  return d;
}

TEST(ReferenceEos, Span2000SinglePhaseTable) {
  const Fluid& n2 = Nitrogen();
  double worst = 0.0;
  for (const nlohmann::json& row : Published()["span2000_single_phase_p1410"]["rows"]) {
    const double t = row["T_K"], p = row["p_MPa"].get<double>() * 1e6;
    SCOPED_TRACE(testing::Message() << t << " K, " << p * 1e-6 << " MPa");
    // Below T_c a state above the vapour pressure is the liquid root.
    const bool liquid = t < n2.critical_temperature_K && p > SaturationFromTemperature(n2, t).pressure_Pa;
    const double rho = DensityFromPressureTemperature(n2, p, t, liquid ? DensityRoot::kLiquid : DensityRoot::kGas);
    const FluidState s = StateFromDensityTemperature(n2, rho, t);
    for (const auto& [key, decimals] : row["decimals"].items()) {
      const double half_units = InHalfUnits(MolarValue(n2, s, key), row[key].get<double>(), decimals.get<int>());
      worst = std::max(worst, half_units);
      EXPECT_LE(half_units, 1.0) << key << ": ours " << MolarValue(n2, s, key) << ", printed " << row[key];
    }
  }
  std::printf(
      "Span (2000) p. 1410, 10 states x 7 properties: worst deviation %.3f half-units of the last printed digit\n",
      worst);
}

// "rhoL_mol_per_dm3" -> {"rho_mol_per_dm3", 'L'}
std::pair<std::string, char> SplitPhase(const std::string& key) {
  const size_t underscore = key.find('_');
  return {key.substr(0, underscore - 1) + key.substr(underscore), key[underscore - 1]};
}

void ExpectSaturationRow(const nlohmann::json& row, double t, double& worst) {
  const Fluid& n2 = Nitrogen();
  const SaturationState sat = SaturationFromTemperature(n2, t);
  const FluidState liquid = StateFromDensityTemperature(n2, sat.liquid_density_kg_per_m3, t);
  const FluidState vapour = StateFromDensityTemperature(n2, sat.vapour_density_kg_per_m3, t);
  for (const auto& [key, decimals] : row["decimals"].items()) {
    double ours = 0.0;
    if (key == "p_MPa") {
      ours = sat.pressure_Pa * 1e-6;
    } else {
      const auto [base, phase] = SplitPhase(key);
      ours = MolarValue(n2, phase == 'L' ? liquid : vapour, base);
    }
    const double half_units = InHalfUnits(ours, row[key].get<double>(), decimals.get<int>());
    worst = std::max(worst, half_units);
    EXPECT_LE(half_units, 1.0) << key << ": ours " << ours << ", printed " << row[key];
  }
}

TEST(ReferenceEos, Span2000SaturationTable) {
  double worst = 0.0;
  for (const nlohmann::json& row : Published()["span2000_saturation_p1403"]["rows"]) {
    SCOPED_TRACE(testing::Message() << row["T_K"] << " K");
    ExpectSaturationRow(row, row["T_K"].get<double>(), worst);
  }
  std::printf("Span (2000) p. 1403, 5 saturation states x 13 properties: worst %.3f half-units\n", worst);
}

TEST(ReferenceEos, Span2000NormalBoilingPoint) {
  const Fluid& n2 = Nitrogen();
  const nlohmann::json& nbp = Published()["span2000_normal_boiling_point_p1403"];
  const double p = nbp["p_MPa"].get<double>() * 1e6;
  const double t = FindRoot([&](double x) { return SaturationFromTemperature(n2, x).pressure_Pa - p; }, 70.0, 85.0,
                            "normal boiling point");
  const nlohmann::json& row = nbp["rows"][0];
  EXPECT_LE(InHalfUnits(t, row["T_K"].get<double>(), 3), 1.0) << "T_NBP = " << t;  // printed 77.355
  double worst = 0.0;
  ExpectSaturationRow(row, t, worst);
  std::printf("Span (2000) normal boiling point: T = %.5f K (printed 77.355), worst %.3f half-units\n", t, worst);
}

TEST(ReferenceEos, SaturationAtTheTriplePointMatchesTheExactSolve) {
  // The data file's caveat: an exact phase-equilibrium solve gives rho'' = 24.069564 mol/m3 and
  // p = 12519.7835 Pa (printed to 8 and 9 digits: half a unit of the last digit).
  const Fluid& n2 = Nitrogen();
  const SaturationState sat = SaturationFromTemperature(n2, 63.151);
  EXPECT_NEAR(sat.vapour_density_kg_per_m3 / M(n2), 24.069564, 5e-7);
  EXPECT_NEAR(sat.pressure_Pa, 12519.7835, 5e-5);
  EXPECT_NEAR(sat.liquid_density_kg_per_m3 / M(n2), 30957.310274698088, 1e-6);  // CoolProp triple_liquid
}

TEST(ReferenceEos, LemmonJacobsen2004TableV) {
  const Fluid& n2 = Nitrogen();
  double worst = 0.0;
  for (const nlohmann::json& row : Published()["lemmon2004_table5"]["rows"]) {
    const double t = row["T_K"], rho = row["rho_mol_per_dm3"].get<double>() * 1e3 * M(n2);
    SCOPED_TRACE(testing::Message() << t << " K, " << row["rho_mol_per_dm3"] << " mol/dm3");
    const TransportProperties tp = TransportFromDensityTemperature(n2, rho, t);
    const double eta = tp.viscosity_Pa_s * 1e6, lambda = tp.thermal_conductivity_W_per_mK * 1e3;
    const double eta_units = InHalfUnits(eta, row["eta_uPa_s"], row["decimals"]["eta_uPa_s"]);
    const double lambda_units = InHalfUnits(lambda, row["lambda_mW_per_m_K"], row["decimals"]["lambda_mW_per_m_K"]);
    EXPECT_LE(eta_units, 1.0) << "eta " << eta << " uPa s";
    EXPECT_LE(lambda_units, 1.0) << "lambda " << lambda << " mW/(m K)";
    worst = std::max({worst, eta_units, lambda_units});
    std::printf(
        "Lemmon & Jacobsen Table V %7.3f K %6.2f mol/dm3: eta %.6f uPa s (printed %s), lambda %.6f mW/(m K) (printed "
        "%s)\n",
        t, row["rho_mol_per_dm3"].get<double>(), eta, row["eta_uPa_s"].dump().c_str(), lambda,
        row["lambda_mW_per_m_K"].dump().c_str());
  }
  std::printf("Lemmon & Jacobsen (2004) Table V, 6 states x 2: worst %.3f half-units\n", worst);
}


// ---------------------------------------------------------------------------------------------
// alpha's derivatives by five-point differences in ln(tau) and ln(delta) (x d/dx = d/d ln x) of
// the value and of the first derivatives:
//   delta da/ddelta = d, tau da/dtau = t, delta dd/ddelta = d + dd, tau dt/dtau = t + tt,
//   tau dd/dtau = dt. The Gaussian terms vary on scales 1/sqrt(beta) ~ 0.03-0.06 in tau (at
// tau = 1.05 nitrogen's alphar has tau^3 d3/dtau3 ~ 3e4), so the step is small, 1e-4 in ln x:
// truncation ~4e6 h^4 ~ 1e-9, rounding ~1e-16/1e-4 of the term sizes (< 10) ~ 1e-11. Tolerance
// 1e-7 (1 + |value|).

struct ReducedPoint {
  double tau, delta;
};

// d/d(ln x) of g at x by the five-point stencil, h = 1e-4.
double LogDerivative(const std::function<double(double)>& g, double x) {
  const double h = 1e-4;
  return (-g(x * std::exp(2 * h)) + 8 * g(x * std::exp(h)) - 8 * g(x * std::exp(-h)) + g(x * std::exp(-2 * h))) /
         (12 * h);
}

void ExpectDerivativesMatch(const std::function<AlphaDerivatives(double, double)>& alpha, ReducedPoint at) {
  const AlphaDerivatives c = alpha(at.tau, at.delta);
  auto in_delta = [&](double AlphaDerivatives::*field) {
    return LogDerivative([&](double d) { return alpha(at.tau, d).*field; }, at.delta);
  };
  auto in_tau = [&](double AlphaDerivatives::*field) {
    return LogDerivative([&](double t) { return alpha(t, at.delta).*field; }, at.tau);
  };
  auto tol = [](double v) { return 1e-7 * (1.0 + std::fabs(v)); };
  EXPECT_NEAR(in_delta(&AlphaDerivatives::a), c.d, tol(c.d));
  EXPECT_NEAR(in_tau(&AlphaDerivatives::a), c.t, tol(c.t));
  EXPECT_NEAR(in_delta(&AlphaDerivatives::d), c.d + c.dd, tol(c.d + c.dd));
  EXPECT_NEAR(in_tau(&AlphaDerivatives::t), c.t + c.tt, tol(c.t + c.tt));
  EXPECT_NEAR(in_tau(&AlphaDerivatives::d), c.dt, tol(c.dt));
  EXPECT_NEAR(in_delta(&AlphaDerivatives::t), c.dt, tol(c.dt));
}

TEST(Helmholtz, DerivativesMatchFiniteDifferences) {
  const ReducedPoint points[] = {{0.3, 0.01}, {0.5, 0.4}, {0.9, 1.0}, {1.05, 1.2}, {1.5, 2.5}, {2.0, 2.8}};
  for (const FluidData& data : kFluids) {
    for (const ReducedPoint at : points) {
      SCOPED_TRACE(testing::Message() << data.fluid.name << " tau " << at.tau << " delta " << at.delta);
      ExpectDerivativesMatch([&](double t, double d) { return ResidualAlpha(data.fluid.residual, t, d); }, at);
      ExpectDerivativesMatch([&](double t, double d) { return IdealAlpha(data.fluid.ideal, t, d); }, at);
    }
  }
}

// ResidualAlpha sums the power terms in groups of one l (models/helmholtz.hpp): against the
// terms summed one by one, as the equations write them (n delta^d tau^t exp(-delta^l) and its
// derivatives, here with std::pow and std::exp). Only the order of the additions differs, and
// rounding in the sums of terms of both signs (each < ~10 here, the sums ~1): agreement to 1e-13
// of (1 + |value|), ~500 ulps.
AlphaDerivatives PowerTermsOneByOne(const ResidualPart& residual, double tau, double delta) {
  AlphaDerivatives r;
  for (const ResidualPowerTerm& term : residual.power) {
    const double f = term.l == 0 ? 1.0 : std::exp(-std::pow(delta, term.l));
    const double a = term.n * std::pow(delta, term.d) * std::pow(tau, term.t) * f;
    const double x = term.l == 0 ? 0.0 : std::pow(delta, term.l);
    const double g = term.d - term.l * x;  // delta d(ln a)/d(delta)
    r.a += a;
    r.d += a * g;
    r.dd += a * (g * (g - 1.0) - double(term.l) * term.l * x);
    r.t += a * term.t;
    r.tt += a * term.t * (term.t - 1.0);
    r.dt += a * term.t * g;
  }
  return r;
}

TEST(Helmholtz, GroupedPowerTermsEqualTheTermsOneByOne) {
  const ReducedPoint points[] = {{0.3, 0.01}, {0.5, 0.4}, {0.9, 1.0}, {1.05, 1.2}, {1.5, 2.5}, {2.0, 2.8}};
  for (const FluidData& data : kFluids) {
    // The Gaussian terms are summed as before: only the power terms (a part without Gaussians).
    const ResidualPart power_only(data.fluid.residual.power, {});
    for (const ReducedPoint at : points) {
      SCOPED_TRACE(testing::Message() << data.fluid.name << " tau " << at.tau << " delta " << at.delta);
      const AlphaDerivatives grouped = ResidualAlpha(power_only, at.tau, at.delta);
      const AlphaDerivatives single = PowerTermsOneByOne(power_only, at.tau, at.delta);
      auto tol = [](double v) { return 1e-13 * (1.0 + std::fabs(v)); };
      EXPECT_NEAR(grouped.a, single.a, tol(single.a));
      EXPECT_NEAR(grouped.d, single.d, tol(single.d));
      EXPECT_NEAR(grouped.dd, single.dd, tol(single.dd));
      EXPECT_NEAR(grouped.t, single.t, tol(single.t));
      EXPECT_NEAR(grouped.tt, single.tt, tol(single.tt));
      EXPECT_NEAR(grouped.dt, single.dt, tol(single.dt));
    }
    // The pressure's d alone is the full evaluation's, to the bit.
    for (const ReducedPoint at : points) {
      EXPECT_EQ(ResidualDeltaDerivative(data.fluid.residual, at.tau, at.delta),
                ResidualAlpha(data.fluid.residual, at.tau, at.delta).d);
    }
    // Every term is in one group, once.
    EXPECT_EQ(power_only.grouped_count, static_cast<int>(power_only.power.size()));
  }
}

// The replay's tank state without the entropy (models/real_gas.hpp StateWithoutEntropy): every
// other member is the full state's, to the bit; the entropy is NaN, not a number someone could
// take for one.
TEST(RealGas, StateWithoutEntropyIsTheFullStateToTheBit) {
  const std::pair<double, double> states[] = {{180.0, 273.0}, {1.2, 300.0}, {400.0, 150.0}, {20.0, 1000.0}};
  for (const FluidData& data : kFluids) {
    for (const auto& [density, temperature] : states) {
      SCOPED_TRACE(testing::Message() << data.fluid.name << " rho " << density << " T " << temperature);
      const FluidState full = StateFromDensityTemperature(data.fluid, density, temperature);
      const FluidState lean = StateWithoutEntropy(data.fluid, density, temperature);
      EXPECT_TRUE(std::isnan(lean.entropy_J_per_kgK));
      EXPECT_EQ(lean.pressure_Pa, full.pressure_Pa);
      EXPECT_EQ(lean.compressibility, full.compressibility);
      EXPECT_EQ(lean.internal_energy_J_per_kg, full.internal_energy_J_per_kg);
      EXPECT_EQ(lean.enthalpy_J_per_kg, full.enthalpy_J_per_kg);
      EXPECT_EQ(lean.cv_J_per_kgK, full.cv_J_per_kgK);
      EXPECT_EQ(lean.cp_J_per_kgK, full.cp_J_per_kgK);
      EXPECT_EQ(lean.speed_of_sound_m_per_s, full.speed_of_sound_m_per_s);
      EXPECT_EQ(lean.joule_thomson_K_per_Pa, full.joule_thomson_K_per_Pa);
      EXPECT_EQ(lean.dp_drho_at_constant_T_m2_per_s2, full.dp_drho_at_constant_T_m2_per_s2);
      EXPECT_EQ(lean.dp_dT_at_constant_rho_Pa_per_K, full.dp_dT_at_constant_rho_Pa_per_K);
      EXPECT_EQ(lean.du_drho_at_constant_T_J_m3_per_kg2, full.du_drho_at_constant_T_J_m3_per_kg2);
    }
  }
}

TEST(Helmholtz, ResidualVanishesAtZeroDensity) {
  for (const FluidData& data : kFluids) {
    const AlphaDerivatives r = ResidualAlpha(data.fluid.residual, 1.3, 0.0);
    EXPECT_EQ(r.a, 0.0);
    EXPECT_EQ(r.d, 0.0);
    EXPECT_EQ(r.dt, 0.0);
  }
}

// ---------------------------------------------------------------------------------------------
// Thermodynamic identities against finite differences of our own p(rho, T), u and h:
//   c_v = (du/dT)_rho
//   c_p - c_v = T (dp/dT)_rho^2 / (rho^2 (dp/drho)_T)
//   c_p = (dh/dT)_p = h_T - h_rho p_T / p_rho
//   w^2 = (dp/drho)_s = p_rho + T p_T^2 / (rho^2 c_v)
//   mu_JT = (dT/dp)_h = -h_rho / (h_T p_rho - h_rho p_T)
//   and the partial derivatives themselves: p_rho, p_T, u_rho = (p - T p_T)/rho^2
// Central differences with steps of 1e-5 relative; the second-order truncation is ~1e-10 and the
// rounding ~1e-16/1e-5 of the values. Tolerance 1e-6 relative; mu_JT also 1e-6 of the sum of the
// magnitudes of its two terms, as it passes through zero at the inversion curve.

struct StatePoint {
  double density_kg_per_m3, temperature_K;
};

TEST(RealGas, ThermodynamicIdentitiesAgainstFiniteDifferences) {
  const std::vector<std::pair<const Fluid*, std::vector<StatePoint>>> cases = {
      {&Nitrogen(), {{1.0, 80.0}, {50.0, 300.0}, {250.0, 273.0}, {600.0, 150.0}, {800.0, 90.0}, {900.0, 1000.0}}},
      {&Helium(), {{0.5, 4.0}, {30.0, 300.0}, {100.0, 20.0}, {140.0, 3.0}, {200.0, 1500.0}}},
      {&Argon(), {{2.0, 100.0}, {150.0, 300.0}, {800.0, 160.0}, {1300.0, 100.0}, {1000.0, 700.0}}},
  };
  const double h = 1e-5;
  for (const auto& [fluid, points] : cases) {
    for (const StatePoint pt : points) {
      SCOPED_TRACE(testing::Message() << fluid->name << " " << pt.density_kg_per_m3 << " kg/m3 " << pt.temperature_K
                                      << " K");
      const double rho = pt.density_kg_per_m3, t = pt.temperature_K;
      const double dr = h * rho, dt = h * t;
      const FluidState s = StateFromDensityTemperature(*fluid, rho, t);
      const Fluid& gas = *fluid;  // a lambda captures no structured binding under clang 14 (the sanitizer build)
      auto at = [&](double r, double tt) { return StateFromDensityTemperature(gas, r, tt); };
      const FluidState rp = at(rho + dr, t), rm = at(rho - dr, t), tp = at(rho, t + dt), tm = at(rho, t - dt);
      const double p_rho = (rp.pressure_Pa - rm.pressure_Pa) / (2 * dr);
      const double p_t = (tp.pressure_Pa - tm.pressure_Pa) / (2 * dt);
      const double u_t = (tp.internal_energy_J_per_kg - tm.internal_energy_J_per_kg) / (2 * dt);
      const double u_rho = (rp.internal_energy_J_per_kg - rm.internal_energy_J_per_kg) / (2 * dr);
      EXPECT_NEAR(s.dp_drho_at_constant_T_m2_per_s2, p_rho, 1e-6 * std::fabs(p_rho));
      EXPECT_NEAR(s.dp_dT_at_constant_rho_Pa_per_K, p_t, 1e-6 * std::fabs(p_t));
      // u_rho also by the identity; 1e-6 of its two terms, which nearly cancel in a dilute gas.
      const double u_rho_scale = (std::fabs(s.pressure_Pa) + std::fabs(t * p_t)) / (rho * rho);
      EXPECT_NEAR(s.du_drho_at_constant_T_J_m3_per_kg2, u_rho, 1e-6 * u_rho_scale);
      EXPECT_NEAR(s.du_drho_at_constant_T_J_m3_per_kg2, (s.pressure_Pa - t * p_t) / (rho * rho), 1e-6 * u_rho_scale);
      const double h_rho = (rp.enthalpy_J_per_kg - rm.enthalpy_J_per_kg) / (2 * dr);
      const double h_t = (tp.enthalpy_J_per_kg - tm.enthalpy_J_per_kg) / (2 * dt);
      EXPECT_NEAR(s.cv_J_per_kgK, u_t, 1e-6 * s.cv_J_per_kgK);
      EXPECT_NEAR(s.cp_J_per_kgK - s.cv_J_per_kgK, t * p_t * p_t / (rho * rho * p_rho), 1e-6 * s.cp_J_per_kgK);
      EXPECT_NEAR(s.cp_J_per_kgK, h_t - h_rho * p_t / p_rho, 1e-6 * s.cp_J_per_kgK);
      const double w2 = p_rho + t * p_t * p_t / (rho * rho * u_t);
      EXPECT_NEAR(s.speed_of_sound_m_per_s, std::sqrt(w2), 1e-6 * s.speed_of_sound_m_per_s);
      const double denominator = h_t * p_rho - h_rho * p_t;
      EXPECT_NEAR(s.joule_thomson_K_per_Pa, -h_rho / denominator,
                  1e-6 * (std::fabs(h_rho) + std::fabs(h_t * p_rho / p_t)) / std::fabs(denominator));
      // And the two the others rest on: p = rho^2 (da/drho)_T is implied by Z; s = -(da/dT)_rho:
      // (ds/dT)_rho = c_v/T.
      EXPECT_NEAR((tp.entropy_J_per_kgK - tm.entropy_J_per_kgK) / (2 * dt), s.cv_J_per_kgK / t,
                  1e-6 * s.cv_J_per_kgK / t);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The ideal-gas limit: at 1e-7 of the critical density Z - 1 and c_p/c_p0 - 1 are of order
// B rho ~ 1e-7; tolerance 1e-5. c_p0 is computed here from the ideal-gas terms of the data file
// (c_p0/R = 1 + c - sum n t (t-1) tau^t + sum n x^2 e^x/(e^x - 1)^2, x = theta tau); for the
// monatomic gases it is 5/2 R exactly. For nitrogen it is also near the JANAF value at 298.15 K,
// 29.124 J/(mol K) (Chase 1998).

double IdealCp_J_per_molK(const nlohmann::json& d, double temperature_K) {
  const double r = d["gas_constant_J_per_mol_K"], tau = d["reducing"]["T_K"].get<double>() / temperature_K;
  double cv_over_r = 0.0;
  for (const nlohmann::json& term : d["ideal_gas_part"]["terms"]) {
    if (term["type"] == "log_tau") cv_over_r += term["a"].get<double>();
    if (term["type"] == "power") {
      for (size_t i = 0; i < term["n"].size(); ++i) {
        const double n = term["n"][i], t = term["t"][i];
        cv_over_r -= n * t * (t - 1) * std::pow(tau, t);
      }
    }
    if (term["type"] == "planck_einstein") {
      for (size_t i = 0; i < term["n"].size(); ++i) {
        const double x = term["v_K"][i].get<double>() / term["T_r_K"].get<double>() * tau;
        cv_over_r += term["n"][i].get<double>() * x * x * std::exp(x) / std::pow(std::expm1(x), 2);
      }
    }
  }
  return r * (1.0 + cv_over_r);
}

TEST(RealGas, IdealGasLimitAtLowDensity) {
  for (const FluidData& data : kFluids) {
    const nlohmann::json d = ReadData(data.file);
    const Fluid& f = data.fluid;
    const double rho = 1e-7 * f.critical_density_mol_per_m3 * M(f);
    for (const double t : {f.minimum_temperature_K * 1.5, 298.15, f.maximum_temperature_K}) {
      SCOPED_TRACE(testing::Message() << f.name << " " << t << " K");
      const FluidState s = StateFromDensityTemperature(f, rho, t);
      const double cp0 = IdealCp_J_per_molK(d, t);
      EXPECT_NEAR(s.compressibility, 1.0, 1e-5);
      EXPECT_NEAR(s.cp_J_per_kgK * M(f) / cp0, 1.0, 1e-5);
      if (f.name != "nitrogen") { EXPECT_NEAR(cp0, 2.5 * f.gas_constant_J_per_molK, 1e-12); }
      EXPECT_NEAR(s.speed_of_sound_m_per_s,
                  std::sqrt(cp0 / (cp0 - f.gas_constant_J_per_molK) * f.SpecificGasConstant_J_per_kgK() * t),
                  1e-5 * s.speed_of_sound_m_per_s);
    }
  }
  // JANAF and the equation's c_p0 are separate fits of the spectroscopic values: 1e-4 relative.
  EXPECT_NEAR(IdealCp_J_per_molK(ReadData("nitrogen_span2000.json"), 298.15), 29.124, 3e-3);
}

TEST(RealGas, ReferenceStatesOfEnthalpyAndEntropy) {
  // The ideal gas at 298.15 K and 101325 Pa (rho -> 0 of the ideal part alone):
  // nitrogen h0 = 8670 J/mol, s0 = 191.5 J/(mol K) (printed to 4 digits: +-0.5, +-0.05);
  // argon with CoolProp's offset h0 = 6197 J/mol, s0 = 154.737 J/(mol K) (+-0.5, +-5e-4).
  auto ideal_h_s = [](const Fluid& f) {
    const double t = 298.15, delta = 101325.0 / (f.gas_constant_J_per_molK * t) / f.reducing_density_mol_per_m3;
    const AlphaDerivatives a = IdealAlpha(f.ideal, f.reducing_temperature_K / t, delta);
    const double r = f.gas_constant_J_per_molK;
    return std::pair{r * t * (a.t + 1.0), r * (a.t - a.a)};
  };
  const auto [h_n2, s_n2] = ideal_h_s(Nitrogen());
  EXPECT_NEAR(h_n2, 8670.0, 0.5);
  EXPECT_NEAR(s_n2, 191.5, 0.05);
  const auto [h_ar, s_ar] = ideal_h_s(Argon());
  EXPECT_NEAR(h_ar, 6197.0, 0.5);
  EXPECT_NEAR(s_ar, 154.737, 5e-4);
  // Helium: h = 0 for the saturated liquid at 101325 Pa, T = 4.22381 K (data file caveat; s
  // there is 8.3e-4 J/(mol K)). 1e-3 J/mol for h: the caveat's T has 6 digits (dh/dT ~ 13 J/(mol K)
  // gives ~1e-4 J/mol).
  const SaturationState he = SaturationFromTemperature(Helium(), 4.22381);
  EXPECT_NEAR(he.pressure_Pa, 101325.0, 0.5);
  const FluidState liquid = StateFromDensityTemperature(Helium(), he.liquid_density_kg_per_m3, 4.22381);
  EXPECT_NEAR(liquid.enthalpy_J_per_kg * M(Helium()), 0.0, 1e-3);
  EXPECT_NEAR(liquid.entropy_J_per_kgK * M(Helium()), 8.3e-4, 2e-5);  // 2 digits, and T's 6
}

// ---------------------------------------------------------------------------------------------
// Inversions round trip to 1e-12 relative: rho -> p -> rho, T -> u -> T, T -> s -> T, over gas and
// supercritical states (and a guess far off, and none). Near the critical point rho(p) is
// ill-conditioned: p/(rho (dp/drho)_T) reaches 270 at nitrogen's 126.3 K, 313.3 kg/m3, so the
// rounding of p (~2e-15) becomes ~6e-13 in rho; there the tolerance is 1e-14 times that factor
// (when above 1e-12), and p itself must round-trip to 1e-13.

TEST(RealGas, InversionsRoundTripTo1e12) {
  const std::vector<std::pair<const Fluid*, std::vector<StatePoint>>> cases = {
      {&Nitrogen(),
       {{0.01, 70.0},
        {1.0, 100.0},
        {20.0, 120.0},
        {192.7, 273.0},
        {282.8, 273.0},
        {218.7, 293.0},
        {313.3, 126.3},
        {600.0, 200.0},
        {50.0, 999.0}}},
      {&Helium(), {{0.1, 3.0}, {10.0, 5.0}, {33.0, 293.0}, {72.6, 5.2}, {150.0, 100.0}, {5.0, 1400.0}}},
      {&Argon(), {{0.5, 90.0}, {100.0, 140.0}, {535.6, 151.0}, {300.0, 293.0}, {1000.0, 600.0}}},
  };
  double worst_rho = 0.0, worst_t_u = 0.0, worst_t_s = 0.0;
  for (const auto& [fluid, points] : cases) {
    for (const StatePoint pt : points) {
      SCOPED_TRACE(testing::Message() << fluid->name << " " << pt.density_kg_per_m3 << " kg/m3 " << pt.temperature_K
                                      << " K");
      const FluidState s = StateFromDensityTemperature(*fluid, pt.density_kg_per_m3, pt.temperature_K);
      ASSERT_FALSE(CheckDensityTemperature(*fluid, pt.density_kg_per_m3, pt.temperature_K).has_value());
      const double rho = DensityFromPressureTemperature(*fluid, s.pressure_Pa, pt.temperature_K);
      const double rho_error = std::fabs(rho / pt.density_kg_per_m3 - 1.0);
      const double dp_drho = s.speed_of_sound_m_per_s * s.speed_of_sound_m_per_s * s.cv_J_per_kgK / s.cp_J_per_kgK;
      const double condition = s.pressure_Pa / (pt.density_kg_per_m3 * dp_drho);
      EXPECT_LE(rho_error, std::max(1e-12, 1e-14 * condition)) << "condition " << condition;
      EXPECT_NEAR(PressureFromDensityTemperature(*fluid, rho, pt.temperature_K) / s.pressure_Pa, 1.0, 1e-13);
      for (const double guess : {0.0, pt.temperature_K * 1.1, fluid->maximum_temperature_K}) {
        const double t_u =
            TemperatureFromDensityEnergy(*fluid, pt.density_kg_per_m3, s.internal_energy_J_per_kg, guess);
        const double t_s = TemperatureFromDensityEntropy(*fluid, pt.density_kg_per_m3, s.entropy_J_per_kgK, guess);
        EXPECT_LE(std::fabs(t_u / pt.temperature_K - 1.0), 1e-12) << "from u, guess " << guess;
        EXPECT_LE(std::fabs(t_s / pt.temperature_K - 1.0), 1e-12) << "from s, guess " << guess;
        worst_t_u = std::max(worst_t_u, std::fabs(t_u / pt.temperature_K - 1.0));
        worst_t_s = std::max(worst_t_s, std::fabs(t_s / pt.temperature_K - 1.0));
      }
      worst_rho = std::max(worst_rho, rho_error);
    }
  }
  std::printf("round trips, worst relative error: rho(p, T) %.2g, T(rho, u) %.2g, T(rho, s) %.2g\n", worst_rho,
              worst_t_u, worst_t_s);
}

TEST(RealGas, DensityFromPressureTemperatureMatchesPressureTo1e12) {
  // p -> rho -> p, including states near the critical point where rho itself is ill-conditioned.
  const Fluid& n2 = Nitrogen();
  for (const auto& [p, t] : {std::pair{3.4e6, 126.3}, {3.39e6, 126.19}, {1e4, 63.2}, {2.2e9, 1000.0}, {1e9, 300.0}}) {
    const double rho = DensityFromPressureTemperature(n2, p, t);
    EXPECT_NEAR(PressureFromDensityTemperature(n2, rho, t) / p, 1.0, 1e-12) << p << " Pa, " << t << " K";
  }
}

TEST(RealGas, InversionsConvergeOverTheWholeRange) {
  // A 40 x 40 grid of (p, T) per fluid, geometric from 1 kPa to p_max and T_min to T_max: every
  // gas or supercritical state (the others are refused, as CheckPressureTemperature says) gives a
  // density whose p matches to 1e-12, and T(rho, u), T(rho, s) from a guess at the other end of
  // the range round-trip to 1e-12. The data files have no melting lines, so the grid reaches into
  // the solid region (helium above ~2.5 MPa at 2.2 K, ~100 MPa at 15 K, where its equation is
  // extrapolated); a state where the equation has c_v <= 0 is no fluid and is skipped (none is,
  // on this grid).
  int solved = 0, not_fluid = 0;
  for (const FluidData& data : kFluids) {
    const Fluid& f = data.fluid;
    for (int i = 0; i < 40; ++i) {
      const double t = f.minimum_temperature_K * std::pow(f.maximum_temperature_K / f.minimum_temperature_K, i / 39.0);
      for (int j = 0; j < 40; ++j) {
        const double p = 1e3 * std::pow(f.maximum_pressure_Pa / 1e3, j / 39.0);
        SCOPED_TRACE(testing::Message() << f.name << " " << p << " Pa " << t << " K");
        if (CheckPressureTemperature(f, p, t).has_value()) {
          EXPECT_THROW(DensityFromPressureTemperature(f, p, t), NoSolutionError);
          continue;
        }
        const double rho = DensityFromPressureTemperature(f, p, t);
        EXPECT_NEAR(PressureFromDensityTemperature(f, rho, t) / p, 1.0, 1e-12);
        const FluidState s = StateFromDensityTemperature(f, rho, t);
        if (!(s.cv_J_per_kgK > 0.0)) {
          ++not_fluid;
          continue;
        }
        const double far_guess = t > std::sqrt(f.minimum_temperature_K * f.maximum_temperature_K)
                                     ? f.minimum_temperature_K
                                     : f.maximum_temperature_K;
        EXPECT_NEAR(TemperatureFromDensityEnergy(f, rho, s.internal_energy_J_per_kg, far_guess) / t, 1.0, 1e-12);
        EXPECT_NEAR(TemperatureFromDensityEntropy(f, rho, s.entropy_J_per_kgK, far_guess) / t, 1.0, 1e-12);
        ++solved;
      }
    }
  }
  std::printf("whole-range grid: %d gas or supercritical (p, T) states inverted, %d with c_v <= 0 skipped\n", solved,
              not_fluid);
}

TEST(RealGas, TemperatureInversionsKeepToTheBranchWithPositiveCv) {
  // Helium at 339.435 kg/m3 (100 MPa at 5.95 K, beyond the melting line, where the equation is
  // extrapolated): c_v < 0 below 3.9 K, so u(T) has a second, spurious root near 2.4 K for the u
  // of 5.95 K. From a guess at 1500 K the inversion must find 5.95 K (to 1e-12), and refuse a u
  // below the minimum of u(T) on the c_v > 0 branch (about 54000 J/kg near 4 K).
  const Fluid& he = Helium();
  const double rho = 339.435, t = 5.94944;
  ASSERT_LT(StateFromDensityTemperature(he, rho, 2.5).cv_J_per_kgK, 0.0);
  const FluidState s = StateFromDensityTemperature(he, rho, t);
  EXPECT_NEAR(TemperatureFromDensityEnergy(he, rho, s.internal_energy_J_per_kg, 1500.0) / t, 1.0, 1e-12);
  EXPECT_NEAR(TemperatureFromDensityEntropy(he, rho, s.entropy_J_per_kgK, 1500.0) / t, 1.0, 1e-12);
  try {
    TemperatureFromDensityEnergy(he, rho, 50000.0, 1500.0);
    FAIL() << "expected NoSolutionError";
  } catch (const NoSolutionError& e) {
    EXPECT_NE(std::string(e.what()).find("c_v <= 0"), std::string::npos) << e.what();
  }
}

// ---------------------------------------------------------------------------------------------
// Out-of-validity states are reported, with the fluid and the state in the message.

void ExpectViolation(const std::optional<ValidityViolation>& v, Validity kind, const std::string& needle) {
  ASSERT_TRUE(v.has_value()) << "expected a violation containing " << needle;
  EXPECT_EQ(v->kind, kind) << v->message;
  EXPECT_NE(v->message.find(needle), std::string::npos) << v->message;
}

TEST(RealGas, OutOfValidityStatesAreReported) {
  const Fluid& n2 = Nitrogen();
  ExpectViolation(CheckPressureTemperature(n2, 1e5, 60.0), Validity::kBelowMinimumTemperature, "nitrogen at 60 K");
  ExpectViolation(CheckPressureTemperature(n2, 1e6, 100.0), Validity::kCondensed,
                  "nitrogen at 100 K and 1e+06 Pa (10 bar)");
  ExpectViolation(CheckPressureTemperature(n2, 2.5e9, 300.0), Validity::kAboveMaximumPressure, "nitrogen at 300 K");
  ExpectViolation(CheckPressureTemperature(n2, 1e5, 1100.0), Validity::kAboveMaximumTemperature, "1100 K");
  ExpectViolation(CheckPressureTemperature(n2, -1.0, 300.0), Validity::kNotPositive, "nitrogen");
  ExpectViolation(CheckDensityTemperature(n2, 100.0, 100.0), Validity::kTwoPhase, "nitrogen at 100 K and 100 kg/m3");
  ExpectViolation(CheckDensityTemperature(n2, 1400.0, 300.0), Validity::kAboveMaximumPressure,
                  "nitrogen at 300 K");  // 2.9 GPa
  ExpectViolation(CheckPressureTemperature(Helium(), 1e5, 2.0), Validity::kBelowMinimumTemperature, "lambda point");
  ExpectViolation(CheckPressureTemperature(Argon(), 5e6, 140.0), Validity::kCondensed, "argon at 140 K");

  // Valid: the tank states, a gas just under the vapour pressure (decided by the phase
  // equilibrium, the ancillary is within 1 % there), a compressed liquid as (rho, T).
  EXPECT_FALSE(CheckPressureTemperature(n2, 200e5, 293.0).has_value());
  EXPECT_FALSE(CheckPressureTemperature(n2, 0.7782e6, 100.0).has_value());  // p_sigma(100 K) = 0.77827 MPa
  ExpectViolation(CheckPressureTemperature(n2, 0.7783e6, 100.0), Validity::kCondensed, "saturation pressure");
  EXPECT_FALSE(CheckDensityTemperature(n2, 800.0, 90.0).has_value());
  // Just outside the dome on either side, decided by the phase equilibrium (2 % band):
  const SaturationState sat = SaturationFromTemperature(n2, 100.0);
  EXPECT_FALSE(CheckDensityTemperature(n2, sat.vapour_density_kg_per_m3 * (1 - 1e-6), 100.0).has_value());
  EXPECT_TRUE(CheckDensityTemperature(n2, sat.vapour_density_kg_per_m3 * (1 + 1e-6), 100.0).has_value());
  EXPECT_TRUE(CheckDensityTemperature(n2, sat.liquid_density_kg_per_m3 * (1 - 1e-6), 100.0).has_value());
  EXPECT_FALSE(CheckDensityTemperature(n2, sat.liquid_density_kg_per_m3 * (1 + 1e-6), 100.0).has_value());
}

TEST(RealGas, InversionsThrowForInvalidStates) {
  const Fluid& n2 = Nitrogen();
  auto expect_no_solution = [](auto&& call, const std::string& needle) {
    try {
      call();
      FAIL() << "expected NoSolutionError containing " << needle;
    } catch (const NoSolutionError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(e.equation().find("Span"), std::string::npos) << e.equation();
    }
  };
  expect_no_solution([&] { DensityFromPressureTemperature(n2, 10e5, 100.0); },
                     "nitrogen at 100 K and 1e+06 Pa (10 bar)");
  expect_no_solution([&] { DensityFromPressureTemperature(n2, 1e5, 60.0); }, "triple point");
  expect_no_solution([&] { DensityFromPressureTemperature(n2, 3e9, 500.0); }, "above the validity limit");
  expect_no_solution([&] { DensityFromPressureTemperature(n2, 1e5, 100.0, DensityRoot::kLiquid); }, "no liquid state");
  // u of a two-phase mixture at 100 K (mean of the saturated liquid and vapour, at the mean density)
  const SaturationState sat = SaturationFromTemperature(n2, 100.0);
  const double u_l = StateFromDensityTemperature(n2, sat.liquid_density_kg_per_m3, 100.0).internal_energy_J_per_kg;
  const double u_v = StateFromDensityTemperature(n2, sat.vapour_density_kg_per_m3, 100.0).internal_energy_J_per_kg;
  const double rho_mix = 2.0 / (1.0 / sat.liquid_density_kg_per_m3 + 1.0 / sat.vapour_density_kg_per_m3);
  try {
    TemperatureFromDensityEnergy(n2, rho_mix, 0.5 * (u_l + u_v));
    FAIL() << "expected NoSolutionError";
  } catch (const NoSolutionError& e) {
    EXPECT_NE(std::string(e.what()).find("nitrogen"), std::string::npos) << e.what();
  }
  // Energy below what the gas has at the triple point at 0.1 kg/m3 (the saturated vapour there has
  // 0.674 kg/m3); at 1 kg/m3 the gas meets the dome first, at 65.45 K.
  const double u_triple = StateFromDensityTemperature(n2, 0.1, n2.minimum_temperature_K).internal_energy_J_per_kg;
  expect_no_solution([&] { TemperatureFromDensityEnergy(n2, 0.1, u_triple - 1000.0); }, "below the triple point");
  expect_no_solution([&] { TemperatureFromDensityEnergy(n2, 1.0, u_triple - 1000.0); }, "two-phase dome");
  const double s_hot = StateFromDensityTemperature(n2, 1.0, 1000.0).entropy_J_per_kgK;
  expect_no_solution([&] { TemperatureFromDensityEntropy(n2, 1.0, s_hot + 100.0); }, "above the validity limit");
}

// ---------------------------------------------------------------------------------------------
// Compressibility at the states the sizing uses. The check of accuracy is Span's table (350 K,
// 20 MPa: Z = 1.0814 from the printed density); here only what the brief expected, within
// stated margins, and the figures printed:
//  - N2, 200 bar, 293 K: "about 1.0" -> within [1.0, 1.1];
//  - N2, 157-246 bar, 273 K (the report's tank states): within [1.0, 1.1];
//  - He, 200 bar, 293 K: "~1.1", and the second-virial estimate 1 + B p/(R T) with
//    B(293 K) = 11.8 cm3/mol (Dymond & Smith's compilation, 11.7-11.9): within 0.005.

TEST(RealGas, CompressibilityAtTheTankStates) {
  auto z = [](const Fluid& f, double p, double t) {
    return StateFromDensityTemperature(f, DensityFromPressureTemperature(f, p, t), t).compressibility;
  };
  const double z_n2_293 = z(Nitrogen(), 200e5, 293.0);
  std::printf("Z of N2 at 200 bar, 293 K: %.5f\n", z_n2_293);
  EXPECT_GT(z_n2_293, 1.0);
  EXPECT_LT(z_n2_293, 1.1);
  for (const double p_bar : {157.0, 180.0, 200.0, 220.0, 246.0}) {
    const double z_tank = z(Nitrogen(), p_bar * 1e5, 273.0);
    std::printf("Z of N2 at %.0f bar, 273 K: %.5f\n", p_bar, z_tank);
    EXPECT_GT(z_tank, 1.0);
    EXPECT_LT(z_tank, 1.1);
  }
  const double z_he = z(Helium(), 200e5, 293.0);
  std::printf("Z of He at 200 bar, 293 K: %.5f\n", z_he);
  EXPECT_NEAR(z_he, 1.0 + 11.8e-6 * 200e5 / (Helium().gas_constant_J_per_molK * 293.0), 0.005);
}

}  // namespace
}  // namespace coldgas
