#pragma once
/// A thin RAII wrapper over CVODE and ARKODE (SUNDIALS 6.4): the only place that includes SUNDIALS.
///
/// Methods ([simulation] integrator):
/// - "arkode-erk" (default): ARKODE ERKStep, an explicit embedded Runge-Kutta pair (see
///   kErkTable in the .cpp), started at every phase with a first step of the whole phase.
/// - "cvode-adams": CVODE's variable-order Adams-Moulton (order <= 12), fixed-point iteration.
/// - "cvode-bdf": CVODE BDF (order <= 5), Newton with a dense direct solver; for comparison.
/// Why an explicit one-step method:
/// - The problem is non-stiff: during a jet the tank state changes by about 1e-3 of itself per
///   correction and the attitude is a polynomial in t; the only time constant, the re-warming tau,
///   is integrated over a rest of a few tau. No eigenvalue asks for an implicit method.
/// - It is extremely smooth inside every phase (m/mdot far longer than the 0.02-0.5 s phases) and
///   restarted at every phase end (3 restarts a correction). A multistep method restarts at order
///   1 with a tiny step (CVODE: ~1e-13 s, capped by the rate that starts each correction at 0) and
///   grows it at most 10x a step, so most of its steps are start-up. A one-step method has no
///   start-up: given the phase length as first step it crosses a jet in one step, at an error far
///   below rtol; the attitude (linear/quadratic in t) is integrated exactly by any RK of order >= 2.
/// - Tolerances: the scenario's relative tolerance (1e-12 by default) and a vector absolute
///   tolerance, each state's natural scale times absolute_tolerance_scale (for omega, which starts
///   every correction at 0, the peak rate alpha t_1), so that a gas mass of grams and an angle of
///   milliradians are both held to the same relative accuracy.
/// Measured on the default mission (1000 corrections, rtol 1e-12, ledger streamed;
/// bench/mission_bench.cpp, CPU time on the 2-core build machine, medians of 5 repetitions; the
/// machine was shared, runs under load were up to 1.4x slower, the ratios hold):
///   arkode-erk   3.5 ms (4.3-4.9 loaded)  3.0 steps, 24 RHS, 6 witness evaluations a correction
///   cvode-adams  24 ms                    26.6 steps, 45.7 RHS, 29.6 witness evaluations (~6.5x)
///   cvode-bdf    67 ms                    61.5 steps, 77.2 RHS, 64.5 witness evaluations (~19x)
/// (before this change: Adams alone, 23.5 ms), the closed-form recursion 26 us (ERK/closed ~130),
/// all linear in the corrections (10^5: ERK 0.44 s, Adams 1.9 s). The ERK's remaining cost is
/// SUNDIALS' per-step bookkeeping (error weights, norms, the dense output, the step controller)
/// and the reset per phase, not the right-hand side. What it changes: the correction error of
/// the default mission is 0 to the last digit printed (Adams 1.5e-12 deg); the relaxation rest
/// (tau = 3600 s over 63072 s) takes ~97 steps (Adams ~127 there). Its limits: ERKStep 6.4 cannot
/// retry a step whose stage the RHS refuses (m <= 0 past an exhaustion), so the wrapper does
/// (from the last accepted step, 4x smaller, as CVODE would); BDF misses Events.SingleCorrection
/// at rtol 1e-12 (1.6e-9 against 1e-9), Adams and ERK pass every test.

#include <array>
#include <cstdint>
#include <string>

#include "sim/simulation_params.hpp"
#include "sim/state.hpp"

namespace coldgas::sim {

/// The system the integrator advances: the right-hand side and the event witnesses of the
/// current mode. Return 0 on success, > 0 for a recoverable failure (the step is retried
/// smaller), < 0 to stop.
class OdeSystem {
 public:
  virtual ~OdeSystem() = default;
  virtual int Derivatives(double t, const double* y, double* ydot) = 0;
  virtual int Witnesses(double t, const double* y, double* g) = 0;
};

/// Cumulative work counters over every reinitialisation.
struct IntegratorCounters {
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
  std::int64_t root_evaluations = 0;
  std::int64_t reinitialisations = 0;
};

using StateVector = std::array<double, StateIndex::kSize>;

struct IntegratorOptions {
  double relative_tolerance = 1e-12;
  StateVector absolute_tolerance{};   // per component
  IntegratorMethod method = IntegratorMethod::kArkodeErk;
  int max_order = 12;                 // CVODE only; capped at 5 for BDF
  long max_steps = 100000;            // per IntegrateTo call
};

/// Why IntegrateTo returned.
struct StepOutcome {
  enum class Kind { kStopTime, kRoot, kStep } kind = Kind::kStopTime;
  double t = 0.0;      // the time reached
  int root = -1;       // with kRoot: the witness that crossed (the first one, by index)
};

class OdeIntegrator {
 public:
  OdeIntegrator(OdeSystem& system, const IntegratorOptions& options);
  ~OdeIntegrator();
  OdeIntegrator(const OdeIntegrator&) = delete;
  OdeIntegrator& operator=(const OdeIntegrator&) = delete;

  /// Restarts at (t0, y0): used after every discontinuity of the right-hand side. CVODE restarts
  /// at order 1 with its own first step. ARKODE ERK takes `first_step` as its first step and
  /// `max_step` as its largest (0: its own estimate / no limit); CVODE ignores both.
  void Reinit(double t0, const StateVector& y0, double first_step = 0.0, double max_step = 0.0);
  /// The phase end: the integrator never steps past it and returns exactly there.
  void SetStopTime(double t_stop);
  /// Registers `count` witnesses (0 disables root finding) with their directions (-1 falling,
  /// +1 rising, 0 both). The witnesses are OdeSystem::Witnesses. The registration survives
  /// Reinit: register once, and let a mode without events return a constant witness (SUNDIALS
  /// reallocates its root memory whenever the count changes).
  void SetRoots(int count, const int* directions);

  /// Integrates to the stop time (or tout); returns at the stop time or at the first root.
  StepOutcome IntegrateTo(double tout);
  /// One internal step towards tout (for per-step output): kStep, kStopTime or kRoot.
  StepOutcome Step(double tout);

  const StateVector& state() const { return y_; }
  double time() const { return t_; }
  IntegratorCounters counters() const;

 private:
  StepOutcome Advance(double tout, bool one_step);
  void Check(int flag, const char* function) const;
  void AccumulateCounters();
  void Release();

  OdeSystem& system_;
  IntegratorOptions options_;
  void* context_ = nullptr;   // SUNContext
  void* vector_ = nullptr;    // N_Vector
  void* atol_ = nullptr;      // N_Vector
  void* solver_ = nullptr;    // SUNNonlinearSolver
  void* matrix_ = nullptr;    // SUNMatrix (BDF only)
  void* linear_ = nullptr;    // SUNLinearSolver (BDF only)
  void* cvode_ = nullptr;      // CVODE memory (Adams, BDF)
  void* arkode_ = nullptr;     // ARKODE ERKStep memory
  StateVector y_{};
  double t_ = 0.0;
  int root_count_ = 0;
  IntegratorCounters done_{};  // counters of the finished (reinitialised) segments
  IntegratorCounters base_{};  // the solver's own counters at the last (re)initialisation
  std::int64_t root_evaluations_ = 0;  // witness calls, counted by the callback
  double t_stop_ = 0.0;        // the last SetStopTime (ERK retries restore it)
  std::string last_error_;     // SUNDIALS' own message for the last failure
  friend struct CvodeCallbacks;
};

}  // namespace coldgas::sim
