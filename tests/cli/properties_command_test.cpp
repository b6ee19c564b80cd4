// coldgas properties end to end: the real binary's JSON equals the library's reference equations
// at the same (p, T) to the last bit (the JSON is printed with round-trip precision), nitrogen has
// its transport properties and the others none, the reference state is named, and a state outside
// the equation's validity or a bad command line ends with its exit status and message.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "models/fluids/fluid.hpp"
#include "models/real_gas.hpp"

namespace coldgas {
namespace properties_command_test {

struct Outcome {
  int status = -1;
  std::string out;
  std::string errors;
};

Outcome Properties(const std::string& arguments) {
  const std::string base = (std::filesystem::temp_directory_path() / fmt::format("coldgas_properties_{}", getpid())).string();
  const int raw = std::system(fmt::format("'{}' properties {} >'{}.out' 2>'{}.err'", COLDGAS_BINARY, arguments, base, base).c_str());
  const auto read = [](const std::string& path) {
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    std::filesystem::remove(path);
    return text.str();
  };
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read(base + ".out"), read(base + ".err")};
}

TEST(PropertiesCommand, EqualsTheLibraryForEachGas) {
  struct Case { const char* name; const Fluid& fluid; double p; double T; };
  const Case cases[] = {{"nitrogen", Nitrogen(), 150e5, 288.0}, {"helium", Helium(), 1e6, 20.0}, {"Ar", Argon(), 1e5, 300.0}};
  for (const Case& c : cases) {
    const Outcome run = Properties(fmt::format("{} --pressure-Pa {} --temperature-K {} --json", c.name, c.p, c.T));
    ASSERT_EQ(run.status, 0) << run.errors;
    const nlohmann::json json = nlohmann::json::parse(run.out);
    const double rho = DensityFromPressureTemperature(c.fluid, c.p, c.T);
    const FluidState state = StateFromDensityTemperature(c.fluid, rho, c.T);
    EXPECT_EQ(json["gas"], std::string(c.fluid.name));
    EXPECT_EQ(json["reference_state"], std::string(c.fluid.reference_state));
    EXPECT_EQ(json["density_kg_per_m3"].get<double>(), state.density_kg_per_m3) << c.name;
    EXPECT_EQ(json["compressibility"].get<double>(), state.compressibility) << c.name;
    EXPECT_EQ(json["internal_energy_J_per_kg"].get<double>(), state.internal_energy_J_per_kg) << c.name;
    EXPECT_EQ(json["enthalpy_J_per_kg"].get<double>(), state.enthalpy_J_per_kg) << c.name;
    EXPECT_EQ(json["entropy_J_per_kgK"].get<double>(), state.entropy_J_per_kgK) << c.name;
    EXPECT_EQ(json["cv_J_per_kgK"].get<double>(), state.cv_J_per_kgK) << c.name;
    EXPECT_EQ(json["cp_J_per_kgK"].get<double>(), state.cp_J_per_kgK) << c.name;
    EXPECT_EQ(json["speed_of_sound_m_per_s"].get<double>(), state.speed_of_sound_m_per_s) << c.name;
    EXPECT_EQ(json["joule_thomson_K_per_Pa"].get<double>(), state.joule_thomson_K_per_Pa) << c.name;
    // Every gas has its transport correlations (issue 23): nitrogen and argon Lemmon & Jacobsen
    // (2004), helium Arp et al. (1998) and Hands & Arp (1981).
    const TransportProperties transport = TransportFromDensityTemperature(c.fluid, rho, c.T);
    EXPECT_EQ(json["viscosity_Pa_s"].get<double>(), transport.viscosity_Pa_s) << c.name;
    EXPECT_EQ(json["thermal_conductivity_W_per_mK"].get<double>(), transport.thermal_conductivity_W_per_mK) << c.name;
    // And the text output lists them.
    const Outcome text = Properties(fmt::format("{} --pressure-Pa {} --temperature-K {}", c.name, c.p, c.T));
    EXPECT_NE(text.out.find(fmt::format("viscosity_Pa_s                   {:.10g}", transport.viscosity_Pa_s)),
              std::string::npos) << text.out;
    EXPECT_NE(text.out.find(fmt::format("thermal_conductivity_W_per_mK    {:.10g}", transport.thermal_conductivity_W_per_mK)),
              std::string::npos) << text.out;
    // Real nitrogen at 150 bar, 288 K (the Haque I1 state): 1.6 % less dense than a perfect gas
    // (Z from the Span et al. equation), and it cools on throttling (mu_JT > 0).
    if (c.fluid.name == "nitrogen") {
      EXPECT_NEAR(state.compressibility, 1.0162, 1e-4);
      EXPECT_GT(state.joule_thomson_K_per_Pa, 0.0);
    }
  }
}

TEST(PropertiesCommand, ReadableReportNamesEveryFieldAndTheReferenceState) {
  const Outcome run = Properties("N2 --pressure-Pa 1e5 --temperature-K 300");
  ASSERT_EQ(run.status, 0) << run.errors;
  for (const char* name : {"density_kg_per_m3", "compressibility", "internal_energy_J_per_kg", "enthalpy_J_per_kg",
                           "entropy_J_per_kgK", "cv_J_per_kgK", "cp_J_per_kgK", "speed_of_sound_m_per_s",
                           "joule_thomson_K_per_Pa", "viscosity_Pa_s", "thermal_conductivity_W_per_mK",
                           "reference state no offset (OT0)"}) {
    EXPECT_NE(run.out.find(name), std::string::npos) << name << " in\n" << run.out;
  }
}

TEST(PropertiesCommand, InvalidStatesAndBadInput) {
  const Outcome condensed = Properties("nitrogen --pressure-Pa 1e6 --temperature-K 80");
  EXPECT_EQ(condensed.status, 3);
  EXPECT_NE(condensed.errors.find("nitrogen at 80 K and 1e+06 Pa"), std::string::npos) << condensed.errors;
  EXPECT_EQ(Properties("nitrogen --pressure-Pa 1e5 --temperature-K 50").status, 3);  // below the triple point
  const Outcome unknown = Properties("xenon --pressure-Pa 1e5 --temperature-K 300");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.errors.find("gas 'xenon': expected nitrogen, helium or argon"), std::string::npos) << unknown.errors;
  const Outcome negative = Properties("nitrogen --pressure-Pa -1 --temperature-K 300");
  EXPECT_EQ(negative.status, 2);
  EXPECT_NE(negative.errors.find("--pressure-Pa -1: expected a number > 0"), std::string::npos) << negative.errors;
  EXPECT_EQ(Properties("nitrogen --temperature-K 300").status, 2);  // --pressure-Pa is required
}

}  // namespace
}  // namespace coldgas
