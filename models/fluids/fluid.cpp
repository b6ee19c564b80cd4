#include "models/fluids/fluid.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

namespace coldgas {

const Fluid& FluidOf(Gas gas) {
  switch (gas) {
    case Gas::kNitrogen: return Nitrogen();
    case Gas::kHelium: return Helium();
    case Gas::kArgon: return Argon();
  }
  return Nitrogen();  // not reached: every enumerator is handled above
}

std::optional<Gas> GasFromName(std::string_view name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower == "nitrogen" || lower == "n2") return Gas::kNitrogen;
  if (lower == "helium" || lower == "he" || lower == "helium-4") return Gas::kHelium;
  if (lower == "argon" || lower == "ar") return Gas::kArgon;
  return std::nullopt;
}

double EvaluateAncillary(const AncillaryCurve& curve, double temperature_K) {
  const double theta = std::max(0.0, 1.0 - temperature_K / curve.reducing_temperature_K);
  double sum = 0.0;
  for (const AncillaryTerm& term : curve.terms) sum += term.n * std::pow(theta, term.t);
  if (curve.form == AncillaryCurve::Form::kOnePlusSum) return curve.reducing_value * (1.0 + sum);
  return curve.reducing_value * std::exp(curve.reducing_temperature_K / temperature_K * sum);
}

}  // namespace coldgas
