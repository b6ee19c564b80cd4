#pragma once
/// Bracketed scalar root finding. Every iterative solve of the sizing goes through here: the
/// root must be bracketed, and it converges to a relative tolerance of 1e-12 or throws.

#include <cmath>
#include <functional>
#include <optional>
#include <string>

namespace coldgas {

struct RootOptions {
  double relative_tolerance = 1e-12;
  int max_iterations = 200;
};

/// Brent's method on [lo, hi]; f(lo) and f(hi) must differ in sign (or one be zero), otherwise a
/// NoSolutionError naming `equation` is thrown with both end values. Non-convergence within
/// max_iterations throws a NumericalError with the last bracket.
double FindRoot(const std::function<double(double)>& f, double lo, double hi,
                const std::string& equation, const RootOptions& options = {});

/// Scans [lo, hi] in `samples` geometric (lo > 0) steps for the first sign change of f and
/// returns that sub-bracket, or nothing when f keeps one sign on every sample.
struct Bracket { double lo; double hi; };
std::optional<Bracket> ScanForBracket(const std::function<double(double)>& f, double lo, double hi,
                                      int samples);

/// The minimum of f on [lo, hi] by golden-section search (Kiefer 1953), to `relative_tolerance`
/// of |lo| + |hi|: for a function with one minimum on the bracket (a convex cost), its
/// argument; an end of the bracket is returned exactly when f there is no larger than inside (the
/// minimum on the bound). A value that is not finite throws NumericalError naming `what`.
double MinimiseOnBracket(const std::function<double(double)>& f, double lo, double hi, const std::string& what,
                         double relative_tolerance = 1e-10);

/// The minimum of f on [lo, hi] by golden-section search (Kiefer 1953) until the bracket is narrower
/// than `tolerance` (absolute, in x): deterministic, for a unimodal f (+inf allowed where f has no
/// value; a minimum at an end returns that end's neighbourhood).
double MinimizeGolden(const std::function<double(double)>& f, double lo, double hi, double tolerance);

/// The root of f on [lo, hi], f monotone there with f(lo) and f(hi) of opposite signs (or f(hi) =
/// 0), df its derivative: Newton's step where it stays inside the bracket, else bisection. It ends
/// when `converged(step, x, lo, hi)` holds (the last step and the bracket against the caller's
/// scale: the coasts' closed forms, models/hold_coast.cpp and models/rigid_coast.cpp, stop at the
/// last bits of a double), at an exact zero, or after 200 iterations, with the last iterate.
template <typename F, typename D, typename Converged>
double SafeguardedNewton(F f, D df, double lo, double hi, Converged converged) {
  const bool rising = f(lo) < 0.0;
  double x = 0.5 * (lo + hi);
  for (int i = 0; i < 200; ++i) {
    const double fx = f(x);
    if (fx == 0.0) return x;
    if ((fx < 0.0) == rising) {
      lo = x;
    } else {
      hi = x;
    }
    double next = x - fx / df(x);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - x);
    x = next;
    if (converged(step, x, lo, hi)) return x;
  }
  return x;
}

}  // namespace coldgas
