// The CVODE / ARKODE wrapper: the one file of coldgas that includes SUNDIALS (6.4 API).
#include "sim/ode_integrator.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cstdlib>

#include <fmt/format.h>

#include "models/errors.hpp"

namespace coldgas::sim {

namespace {
SUNContext Context(void* p) { return static_cast<SUNContext>(p); }
N_Vector Vector(void* p) { return static_cast<N_Vector>(p); }

/// The explicit pair of "arkode-erk": Dormand-Prince 5(4), 7 stages, first same as last. Given
/// the phase as its first step it crosses a jet of the default mission in one step at rtol 1e-12
/// (local error ~ (h / (m/mdot))^6), and takes a few where m/mdot shrinks (end of life, a
/// single-correction design), so its error still follows the tolerance. Measured against it on
/// the default mission (before the vector-operation tuning below): Fehlberg 8(7) (13 stages) the
/// same 3 steps a correction at 2.1x the CPU time, but its replay at rtol 1e-14 equals the one at
/// 1e-12 (StagnationMassFlow wants it better); Verner 6(5) (8 stages) 1.3x, and in 6.4 it accepts
/// whole-phase steps ~1e-8 off where m/mdot ~ t_1 (Events.SingleCorrection) and fails the error
/// test after a dropout (Events.RegulatorDropoutAtItsExactTime).
constexpr ARKODE_ERKTableID kErkTable = ARKODE_DORMAND_PRINCE_7_4_5;
/// N_VLinearCombination for a short serial vector: z = sum c_i X_i, element by element in one
/// pass (z may be one of the X_i). The serial library's version was a quarter of the ERK replay's
/// time on a 4-vector, mostly call and loop overhead; this one takes 20% off the replay's
/// instructions (callgrind, default mission). The sum is formed in the library's order.
int ShortLinearCombination(int nvec, realtype* c, N_Vector* X, N_Vector z) {
  const sunindextype n = N_VGetLength_Serial(z);
  realtype* zd = N_VGetArrayPointer_Serial(z);
  realtype* xd[32];
  if (nvec < 1 || nvec > 32) return -1;
  for (int i = 0; i < nvec; ++i) xd[i] = N_VGetArrayPointer_Serial(X[i]);
  for (sunindextype j = 0; j < n; ++j) {
    realtype sum = c[0] * xd[0][j];
    for (int i = 1; i < nvec; ++i) sum += c[i] * xd[i][j];
    zd[j] = sum;
  }
  return 0;
}

/// Consecutive retries, each from the last accepted step with a 4x smaller step, after a
/// right-hand side refused a trial stage (ERKStep 6.4 cannot recover from it by itself).
constexpr int kMaxRhsRetries = 10;
}  // namespace

/// The C callbacks SUNDIALS calls; user_data is the wrapper.
struct CvodeCallbacks {
  static int Rhs(realtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<OdeIntegrator*>(user_data);
    return self->system_.Derivatives(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }
  static int Roots(realtype t, N_Vector y, realtype* g, void* user_data) {
    auto* self = static_cast<OdeIntegrator*>(user_data);
    ++self->root_evaluations_;
    return self->system_.Witnesses(t, N_VGetArrayPointer(y), g);
  }
  // Keeps the solver's message for the exception instead of letting it print to stderr.
  static void Error(int, const char* module, const char* function, char* msg, void* user_data) {
    auto* self = static_cast<OdeIntegrator*>(user_data);
    self->last_error_ = fmt::format("{} {}: {}", module ? module : "", function ? function : "", msg ? msg : "");
  }
};

OdeIntegrator::OdeIntegrator(OdeSystem& system, const IntegratorOptions& options)
    : system_(system), options_(options) {
  SUNContext context = nullptr;
  if (SUNContext_Create(nullptr, &context) != 0) throw NumericalError("SUNDIALS: SUNContext_Create failed");
  context_ = context;
  N_Vector y = N_VNew_Serial(StateIndex::kSize, context);
  N_Vector atol = N_VNew_Serial(StateIndex::kSize, context);
  vector_ = y;
  atol_ = atol;
  if (!y || !atol) {
    Release();
    throw NumericalError("SUNDIALS: out of memory creating the integrator vectors");
  }
  // The fused vector operations (one pass for a linear combination of the RK stages, instead of
  // one N_VLinearSum each): ~15% of the ERK replay on a 4-vector.
  N_VEnableFusedOps_Serial(y, SUNTRUE);
  N_VEnableFusedOps_Serial(atol, SUNTRUE);
  y->ops->nvlinearcombination = &ShortLinearCombination;  // the solvers' own vectors are clones of y
  std::fill_n(N_VGetArrayPointer(y), StateIndex::kSize, 0.0);
  std::copy(options.absolute_tolerance.begin(), options.absolute_tolerance.end(), N_VGetArrayPointer(atol));
  try {
    if (options.method == IntegratorMethod::kArkodeErk) {
      arkode_ = ERKStepCreate(&CvodeCallbacks::Rhs, 0.0, y, context);
      if (!arkode_) throw NumericalError("ARKODE: out of memory creating the integrator");
      Check(ERKStepSetErrHandlerFn(arkode_, &CvodeCallbacks::Error, this), "ERKStepSetErrHandlerFn");
      Check(ERKStepSetUserData(arkode_, this), "ERKStepSetUserData");
      Check(ERKStepSVtolerances(arkode_, options.relative_tolerance, atol), "ERKStepSVtolerances");
      // The default Hermite dense output (degree 5) for root location: a cubic would save one RHS
      // a step but puts the dropout ~1e-8 s off (Events.RegulatorDropoutAtItsExactTime: 1e-9 s).
      Check(ERKStepSetTableNum(arkode_, kErkTable), "ERKStepSetTableNum");
      Check(ERKStepSetMaxNumSteps(arkode_, options.max_steps), "ERKStepSetMaxNumSteps");
      return;
    }
    const bool adams = options.method == IntegratorMethod::kCvodeAdams;
    cvode_ = CVodeCreate(adams ? CV_ADAMS : CV_BDF, context);
    if (!cvode_) throw NumericalError("CVODE: out of memory creating the integrator");
    Check(CVodeSetErrHandlerFn(cvode_, &CvodeCallbacks::Error, this), "CVodeSetErrHandlerFn");
    Check(CVodeInit(cvode_, &CvodeCallbacks::Rhs, 0.0, y), "CVodeInit");
    Check(CVodeSetUserData(cvode_, this), "CVodeSetUserData");
    Check(CVodeSVtolerances(cvode_, options.relative_tolerance, atol), "CVodeSVtolerances");
    Check(CVodeSetMaxOrd(cvode_, std::min(options.max_order, adams ? 12 : 5)), "CVodeSetMaxOrd");
    Check(CVodeSetMaxNumSteps(cvode_, options.max_steps), "CVodeSetMaxNumSteps");
    Check(CVodeSetNoInactiveRootWarn(cvode_), "CVodeSetNoInactiveRootWarn");
    if (adams) {
      // Fixed-point (functional) iteration: no Jacobian, no linear solver.
      SUNNonlinearSolver solver = SUNNonlinSol_FixedPoint(y, 0, context);
      solver_ = solver;
      if (!solver) throw NumericalError("CVODE: SUNNonlinSol_FixedPoint failed");
      Check(CVodeSetNonlinearSolver(cvode_, solver), "CVodeSetNonlinearSolver");
    } else {
      // BDF with Newton iteration and a dense difference-quotient Jacobian, for comparison only.
      SUNMatrix matrix = SUNDenseMatrix(StateIndex::kSize, StateIndex::kSize, context);
      matrix_ = matrix;
      SUNLinearSolver linear = SUNLinSol_Dense(y, matrix, context);
      linear_ = linear;
      if (!matrix || !linear) throw NumericalError("CVODE: dense linear solver creation failed");
      Check(CVodeSetLinearSolver(cvode_, linear, matrix), "CVodeSetLinearSolver");
    }
  } catch (...) {
    Release();
    throw;
  }
}

OdeIntegrator::~OdeIntegrator() { Release(); }

void OdeIntegrator::Release() {
  if (arkode_) ERKStepFree(&arkode_);
  if (cvode_) CVodeFree(&cvode_);
  if (solver_) SUNNonlinSolFree(static_cast<SUNNonlinearSolver>(solver_));
  if (linear_) SUNLinSolFree(static_cast<SUNLinearSolver>(linear_));
  if (matrix_) SUNMatDestroy(static_cast<SUNMatrix>(matrix_));
  if (atol_) N_VDestroy(Vector(atol_));
  if (vector_) N_VDestroy(Vector(vector_));
  if (context_) {
    SUNContext context = Context(context_);
    SUNContext_Free(&context);
  }
  arkode_ = cvode_ = solver_ = linear_ = matrix_ = atol_ = vector_ = context_ = nullptr;
}

void OdeIntegrator::Check(int flag, const char* function) const {
  if (flag >= 0) return;
  const bool arkode = options_.method == IntegratorMethod::kArkodeErk;
  char* name = arkode ? ERKStepGetReturnFlagName(flag) : CVodeGetReturnFlagName(flag);  // malloc'ed
  const std::string flag_name = name ? name : std::to_string(flag);
  std::free(name);
  throw NumericalError(fmt::format(
      "{} {} failed with {} at t = {:.17g} s, state m = {:.17g} kg, T = {:.17g} K, psi = {:.17g} rad, "
      "omega = {:.17g} rad/s{}{}",
      arkode ? "ARKODE" : "CVODE", function, flag_name, t_, y_[StateIndex::kGasMass], y_[StateIndex::kGasTemperature],
      y_[StateIndex::kAngle], y_[StateIndex::kRate], last_error_.empty() ? "" : ": ", last_error_));
}

namespace {
/// The solver's own step and RHS counters (since its last CVodeReInit; ERKStepReset keeps them).
IntegratorCounters SolverCounters(void* cvode, void* arkode) {
  long steps = 0, rhs = 0;
  if (arkode) {
    ERKStepGetNumSteps(arkode, &steps);
    ERKStepGetNumRhsEvals(arkode, &rhs);
  } else {
    CVodeGetNumSteps(cvode, &steps);
    CVodeGetNumRhsEvals(cvode, &rhs);
  }
  return {steps, rhs, 0, 0};
}
}  // namespace

void OdeIntegrator::AccumulateCounters() {
  const IntegratorCounters now = SolverCounters(cvode_, arkode_);
  done_.steps += now.steps - base_.steps;
  done_.rhs_evaluations += now.rhs_evaluations - base_.rhs_evaluations;
}

IntegratorCounters OdeIntegrator::counters() const {
  IntegratorCounters total = done_;
  const IntegratorCounters now = SolverCounters(cvode_, arkode_);
  total.steps += now.steps - base_.steps;
  total.rhs_evaluations += now.rhs_evaluations - base_.rhs_evaluations;
  total.root_evaluations = root_evaluations_;  // counted here: ERKStepReset restarts ARKODE's own count
  return total;
}

void OdeIntegrator::Reinit(double t0, const StateVector& y0, double first_step, double max_step) {
  AccumulateCounters();
  ++done_.reinitialisations;
  t_ = t0;
  y_ = y0;
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(Vector(vector_)));
  last_error_.clear();
  if (arkode_) {
    // ERKStepReset: a one-step method has no history to rebuild; it keeps every option and the
    // root functions, and costs less than ERKStepReInit (which also reallocates nothing here).
    Check(ERKStepReset(arkode_, t0, Vector(vector_)), "ERKStepReset");
    Check(ERKStepSetInitStep(arkode_, first_step), "ERKStepSetInitStep");
    Check(ERKStepSetMaxStep(arkode_, max_step), "ERKStepSetMaxStep");
  } else {
    Check(CVodeReInit(cvode_, t0, Vector(vector_)), "CVodeReInit");
  }
  base_ = SolverCounters(cvode_, arkode_);
}

void OdeIntegrator::SetStopTime(double t_stop) {
  t_stop_ = t_stop;
  if (arkode_) {
    Check(ERKStepSetStopTime(arkode_, t_stop), "ERKStepSetStopTime");
  } else {
    Check(CVodeSetStopTime(cvode_, t_stop), "CVodeSetStopTime");
  }
}

void OdeIntegrator::SetRoots(int count, const int* directions) {
  int dirs[8] = {};
  std::copy_n(directions, std::min(count, 8), dirs);
  if (arkode_) {
    Check(ERKStepRootInit(arkode_, count, count > 0 ? &CvodeCallbacks::Roots : nullptr), "ERKStepRootInit");
    if (count > 0) {
      Check(ERKStepSetRootDirection(arkode_, dirs), "ERKStepSetRootDirection");
      Check(ERKStepSetNoInactiveRootWarn(arkode_), "ERKStepSetNoInactiveRootWarn");  // needs the root memory
    }
  } else {
    Check(CVodeRootInit(cvode_, count, count > 0 ? &CvodeCallbacks::Roots : nullptr), "CVodeRootInit");
    if (count > 0) Check(CVodeSetRootDirection(cvode_, dirs), "CVodeSetRootDirection");
  }
  root_count_ = count;
  base_ = SolverCounters(cvode_, arkode_);
}

StepOutcome OdeIntegrator::IntegrateTo(double tout) { return Advance(tout, false); }
StepOutcome OdeIntegrator::Step(double tout) { return Advance(tout, true); }

StepOutcome OdeIntegrator::Advance(double tout, bool one_step) {
  N_Vector y = Vector(vector_);
  realtype t = t_;
  int found[8] = {};
  bool root = false, stop = false;
  if (arkode_) {
    // Step by step, so that the last accepted step is at hand when a trial stage is refused.
    double t_good = t_;
    StateVector y_good = y_;
    int flag = ARK_SUCCESS;
    long steps = 0;
    for (int retries = 0;;) {
      if (++steps > options_.max_steps) {  // ERKStepSetMaxNumSteps counts per call: one step here
        last_error_ = fmt::format("more than {} steps towards t = {:.17g} s", options_.max_steps, tout);
        Check(ARK_TOO_MUCH_WORK, "ERKStepEvolve");
      }
      flag = ERKStepEvolve(arkode_, tout, y, &t, ARK_ONE_STEP);
      if (flag == ARK_UNREC_RHSFUNC_ERR && retries < kMaxRhsRetries) {
        // A stage left the domain (m <= 0 past an exhaustion): CVODE's recovery, by hand.
        ++retries;
        realtype h = 0.0;
        ERKStepGetCurrentStep(arkode_, &h);
        std::copy(y_good.begin(), y_good.end(), N_VGetArrayPointer(y));
        Check(ERKStepReset(arkode_, t_good, y), "ERKStepReset");
        Check(ERKStepSetInitStep(arkode_, 0.25 * h), "ERKStepSetInitStep");
        Check(ERKStepSetStopTime(arkode_, t_stop_), "ERKStepSetStopTime");
        continue;
      }
      if (flag < 0) Check(flag, "ERKStepEvolve");  // y_, t_ still hold the last good state: it goes in the message
      retries = 0;
      t_good = t;
      std::copy_n(N_VGetArrayPointer(y), StateIndex::kSize, y_good.begin());
      t_ = t;
      y_ = y_good;
      if (one_step || flag != ARK_SUCCESS) break;
      if (t >= tout) {  // (forward in time) at or past tout with no stop time there: as ARK_NORMAL
        if (t > tout) {
          Check(ERKStepGetDky(arkode_, tout, 0, y), "ERKStepGetDky");
          t = tout;
          t_ = t;
          std::copy_n(N_VGetArrayPointer(y), StateIndex::kSize, y_.begin());
        }
        break;
      }
    }
    root = flag == ARK_ROOT_RETURN;
    stop = flag == ARK_TSTOP_RETURN || (!one_step && flag == ARK_SUCCESS);
    if (root) Check(ERKStepGetRootInfo(arkode_, found), "ERKStepGetRootInfo");
  } else {
    const int flag = CVode(cvode_, tout, y, &t, one_step ? CV_ONE_STEP : CV_NORMAL);
    if (flag < 0) Check(flag, "CVode");
    root = flag == CV_ROOT_RETURN;
    stop = flag == CV_TSTOP_RETURN || (!one_step && flag == CV_SUCCESS);
    if (root) Check(CVodeGetRootInfo(cvode_, found), "CVodeGetRootInfo");
  }
  t_ = t;
  std::copy_n(N_VGetArrayPointer(y), StateIndex::kSize, y_.begin());
  StepOutcome outcome;
  outcome.t = t;
  if (root) {
    outcome.kind = StepOutcome::Kind::kRoot;
    for (int i = 0; i < root_count_; ++i) {
      if (found[i] != 0) {
        outcome.root = i;
        break;
      }
    }
  } else if (stop) {
    outcome.kind = StepOutcome::Kind::kStopTime;
  } else {
    outcome.kind = StepOutcome::Kind::kStep;
  }
  return outcome;
}

}  // namespace coldgas::sim
