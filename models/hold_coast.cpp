#include "models/hold_coast.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "models/roots.hpp"

namespace coldgas {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
/// A bracketed Newton root ends when its step is below this fraction of the time since the
/// coast's start (or of a second): the last bits of a double.
constexpr double kRootRelativeStep = 1e-15;

/// The coast from t0 as functions of s = t - t0 (models/hold_coast.hpp), the sinusoid's phase at
/// t0 taken once.
class Coast {
 public:
  Coast(const DisturbedAxis& axis, const AxisPhase& start, double t0_s) : start_(start) {
    bias_ = axis.bias_Nm / axis.inertia_kgm2;
    if (axis.amplitude_Nm != 0.0 && axis.period_s > 0.0) {
      w_ = kTwoPi / axis.period_s;
      amplitude_ = axis.amplitude_Nm / axis.inertia_kgm2;
      phase0_ = std::fmod(w_ * t0_s, kTwoPi);
      c0_ = std::cos(phase0_);
      s0_ = std::sin(phase0_);
    }
  }

  double Acceleration(double s) const {
    if (w_ == 0.0) return bias_;
    return bias_ + amplitude_ * (s0_ * std::cos(w_ * s) + c0_ * std::sin(w_ * s));
  }
  double Rate(double s) const {
    double rate = start_.rate_rad_per_s + bias_ * s;
    if (w_ == 0.0) return rate;
    const double x = w_ * s, half = std::sin(0.5 * x);
    // cos w t0 - cos w t = c0 (1 - cos x) + s0 sin x
    return rate + amplitude_ / w_ * (c0_ * 2.0 * half * half + s0_ * std::sin(x));
  }
  double Angle(double s) const {
    double angle = start_.angle_rad + start_.rate_rad_per_s * s + 0.5 * bias_ * s * s;
    if (w_ == 0.0) return angle;
    const double x = w_ * s, half = std::sin(0.5 * x);
    // s cos w t0 - (sin w t - sin w t0)/w = c0 (x - sin x)/w + s0 (1 - cos x)/w
    double x_minus_sin = x - std::sin(x);
    if (std::abs(x) < 0.1) {  // the series, without the cancellation: x^3/6 - x^5/120 + x^7/5040 - x^9/362880
      const double x2 = x * x;
      x_minus_sin = x * x2 * (1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0 - x2 / 362880.0)));
    }
    return angle + amplitude_ / (w_ * w_) * (c0_ * x_minus_sin + s0_ * 2.0 * half * half);
  }
  AxisPhase State(double s) const { return {Angle(s), Rate(s)}; }

  /// The first zero of alpha after s where it changes sign (infinity: none).
  double NextAccelerationZero(double s) const {
    if (w_ == 0.0 || !(std::abs(amplitude_) > std::abs(bias_))) return kInfinity;
    const double first = std::asin(-bias_ / amplitude_);  // sin(phase) = -b/a
    double next = kInfinity;
    for (const double zero : {first, std::numbers::pi - first}) {
      double ahead = std::fmod(zero - phase0_ - w_ * s, kTwoPi);
      if (ahead <= 0.0) ahead += kTwoPi;
      next = std::min(next, s + ahead / w_);
    }
    return next;
  }

 private:
  AxisPhase start_;
  double bias_ = 0.0, amplitude_ = 0.0, w_ = 0.0, phase0_ = 0.0, c0_ = 1.0, s0_ = 0.0;
};

/// The root of f on [lo, hi] (f monotone, of opposite signs at the ends), df its derivative, to
/// the last bits of the time since the coast's start (or of a second).
template <typename F, typename D>
double BracketedRoot(F f, D df, double lo, double hi) {
  return SafeguardedNewton(f, df, lo, hi, [](double step, double x, double bracket_lo, double bracket_hi) {
    return step <= kRootRelativeStep * std::max(1.0, std::abs(x)) ||
           bracket_hi - bracket_lo <= kRootRelativeStep * std::max(1.0, std::abs(bracket_hi));
  });
}

}  // namespace

double CoastAcceleration(const DisturbedAxis& axis, double t_s) {
  double torque_Nm = axis.bias_Nm;
  if (axis.amplitude_Nm != 0.0 && axis.period_s > 0.0) torque_Nm += axis.amplitude_Nm * std::sin(kTwoPi * t_s / axis.period_s);
  return torque_Nm / axis.inertia_kgm2;
}

AxisPhase CoastState(const DisturbedAxis& axis, const AxisPhase& start, double t0_s, double t_s) {
  return Coast(axis, start, t0_s).State(t_s - t0_s);
}

int PulseCommand(const DeadbandLaw& law, const AxisPhase& state) {
  const double theta = state.angle_rad, omega = state.rate_rad_per_s;
  if ((theta >= law.deadband_rad && omega > 0.0) || omega > law.rate_limit_rad_per_s) return -1;
  if ((theta <= -law.deadband_rad && omega < 0.0) || omega < -law.rate_limit_rad_per_s) return 1;
  return 0;
}

namespace {
/// The four branches of FiringRegionWitness: [0], [1] command -1; [2], [3] command +1.
std::array<double, 4> RegionBranches(const DeadbandLaw& law, const AxisPhase& state) {
  const double theta = state.angle_rad / law.deadband_rad, omega = state.rate_rad_per_s / law.rate_limit_rad_per_s;
  return {std::min(theta - 1.0, omega), omega - 1.0, std::min(-theta - 1.0, -omega), -omega - 1.0};
}
}  // namespace

double FiringRegionWitness(const DeadbandLaw& law, const AxisPhase& state) {
  const std::array<double, 4> branches = RegionBranches(law, state);
  return *std::max_element(branches.begin(), branches.end());
}

int FiringRegionCommand(const DeadbandLaw& law, const AxisPhase& state, double tolerance) {
  const std::array<double, 4> branches = RegionBranches(law, state);
  const auto largest = std::max_element(branches.begin(), branches.end());
  if (!(*largest > -tolerance)) return 0;
  return largest - branches.begin() < 2 ? -1 : 1;
}

CoastToPulse CoastUntilPulse(const DisturbedAxis& axis, const DeadbandLaw& law, const AxisPhase& start, double t0_s,
                             double t_max_s) {
  const Coast coast(axis, start, t0_s);
  const double theta_d = law.deadband_rad, omega_l = law.rate_limit_rad_per_s;
  const double s_end = t_max_s - t0_s;
  const auto angle = [&](double s) { return coast.Angle(s); };
  const auto rate = [&](double s) { return coast.Rate(s); };
  const auto acceleration = [&](double s) { return coast.Acceleration(s); };
  CoastToPulse out;
  out.max_abs_angle_rad = std::abs(start.angle_rad);
  // The statistics of [a, b], theta monotone on it.
  const auto account = [&](double a, double b) {
    const double theta_a = angle(a), theta_b = angle(b);
    out.max_abs_angle_rad = std::max({out.max_abs_angle_rad, std::abs(theta_a), std::abs(theta_b)});
    for (const double edge : {theta_d, -theta_d}) {
      const auto beyond = [&](double theta) { return edge > 0.0 ? theta > edge : theta < edge; };
      const bool in_a = beyond(theta_a), in_b = beyond(theta_b);
      if (in_a && in_b) {
        out.time_outside_deadband_s += b - a;
      } else if (in_a != in_b) {
        const double cross = BracketedRoot([&](double s) { return angle(s) - edge; }, rate, a, b);
        out.time_outside_deadband_s += in_a ? cross - a : b - cross;
      }
    }
  };
  const auto finish = [&](double s, int command) {
    out.end_s = t0_s + s;
    out.command = command;
    out.end = coast.State(s);
    return out;
  };
  for (double s = 0.0; s < s_end;) {
    const double piece_end = std::min(s_end, coast.NextAccelerationZero(s));
    // omega monotone on [s, piece_end]: cut at its zero, if it changes sign.
    const double omega_s = rate(s), omega_end = rate(piece_end);
    double cuts[3] = {s, piece_end, piece_end};
    int count = 2;
    if ((omega_s < 0.0 && omega_end > 0.0) || (omega_s > 0.0 && omega_end < 0.0)) {
      cuts[1] = BracketedRoot(rate, acceleration, s, piece_end);
      count = 3;
    }
    for (int i = 0; i + 1 < count; ++i) {
      const double a = cuts[i], b = cuts[i + 1];
      if (!(b > a)) continue;
      const double omega_mid = rate(0.5 * (a + b));
      const double theta_a = angle(a), omega_a = rate(a), theta_b = angle(b), omega_b = rate(b);
      // In the region at a (the coast's start, or a zero of omega or alpha).
      if ((omega_mid > 0.0 && theta_a >= theta_d) || omega_a > omega_l) return finish(a, -1);
      if ((omega_mid < 0.0 && theta_a <= -theta_d) || omega_a < -omega_l) return finish(a, 1);
      // The lines crossed inside (a, b]: the first of them.
      double first = kInfinity;
      int command = 0;
      const auto candidate = [&](double at, int sign) {
        if (at < first) first = at, command = sign;
      };
      if (omega_mid > 0.0 && theta_a < theta_d && theta_b >= theta_d) {
        candidate(BracketedRoot([&](double x) { return angle(x) - theta_d; }, rate, a, b), -1);
      }
      if (omega_mid < 0.0 && theta_a > -theta_d && theta_b <= -theta_d) {
        candidate(BracketedRoot([&](double x) { return angle(x) + theta_d; }, rate, a, b), 1);
      }
      if (omega_a <= omega_l && omega_b > omega_l) {
        candidate(BracketedRoot([&](double x) { return rate(x) - omega_l; }, acceleration, a, b), -1);
      }
      if (omega_a >= -omega_l && omega_b < -omega_l) {
        candidate(BracketedRoot([&](double x) { return rate(x) + omega_l; }, acceleration, a, b), 1);
      }
      if (command != 0) {
        account(a, first);
        return finish(first, command);
      }
      account(a, b);
    }
    s = piece_end;
  }
  return finish(s_end, 0);
}

}  // namespace coldgas
