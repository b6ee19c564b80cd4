#pragma once
/// A thin RAII wrapper over CVODE (SUNDIALS 6.4): the only place that includes SUNDIALS.
///
/// Method: CVODE's variable-order Adams-Moulton with fixed-point (functional) iteration.
/// - The problem is non-stiff: during a jet the tank state changes by about 1e-3 of itself per
///   correction and the attitude is a polynomial in t; the only time constant, the re-warming tau,
///   is integrated over a rest of a few tau. No eigenvalue asks for an implicit method.
/// - It is smooth inside every phase and restarted at every phase end (4 restarts a correction):
///   Adams raises its order quickly on smooth data and takes few, long steps at tight tolerance,
///   and fixed-point iteration needs no Jacobian, no matrix, no linear solver.
/// - Order: up to 12 (CVODE's Adams maximum): at rtol = 1e-12 the high orders are what keep the
///   steps per phase low; the attitude (linear/quadratic in t) is integrated exactly from order 2.
/// - Tolerances: the scenario's relative tolerance (1e-12 by default) and a vector absolute
///   tolerance, each state's natural scale times absolute_tolerance_scale, so that a gas mass of
///   grams and an angle of milliradians are both held to the same relative accuracy.
/// Measured against BDF (dense direct solver) on the default mission: see bench/mission_bench.cpp.

#include <array>
#include <cstdint>
#include <string>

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

enum class IntegrationMethod { kAdams, kBdf };

struct IntegratorOptions {
  double relative_tolerance = 1e-12;
  StateVector absolute_tolerance{};   // per component
  IntegrationMethod method = IntegrationMethod::kAdams;
  int max_order = 12;                 // capped at 5 for BDF
  long max_steps = 100000;            // per integrate-to call
};

/// Why IntegrateTo returned.
struct StepOutcome {
  enum class Kind { kStopTime, kRoot, kStep } kind = Kind::kStopTime;
  double t = 0.0;      // the time reached
  int root = -1;       // with kRoot: the witness that crossed (the first one, by index)
};

class CvodeIntegrator {
 public:
  CvodeIntegrator(OdeSystem& system, const IntegratorOptions& options);
  ~CvodeIntegrator();
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  /// Restarts at (t0, y0) at order 1: used after every discontinuity of the right-hand side.
  void Reinit(double t0, const StateVector& y0);
  /// The phase end: CVODE never steps past it and returns exactly there.
  void SetStopTime(double t_stop);
  /// Registers `count` witnesses (0 disables root finding) with their directions (-1 falling,
  /// +1 rising, 0 both). The witnesses are OdeSystem::Witnesses. The registration survives
  /// Reinit: register once, and let a mode without events return a constant witness (CVODE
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
  void* cvode_ = nullptr;
  StateVector y_{};
  double t_ = 0.0;
  int root_count_ = 0;
  IntegratorCounters done_{};  // counters of the finished (reinitialised) segments
  std::string last_error_;     // CVODE's own message for the last failure
  friend struct CvodeCallbacks;
};

}  // namespace coldgas::sim
