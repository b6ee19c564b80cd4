// The CVODE wrapper: the one file of coldgas that includes SUNDIALS (6.4 API).
#include "sim/cvode_integrator.hpp"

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
}  // namespace

/// The C callbacks CVODE calls; user_data is the wrapper.
struct CvodeCallbacks {
  static int Rhs(realtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<CvodeIntegrator*>(user_data);
    return self->system_.Derivatives(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  }
  static int Roots(realtype t, N_Vector y, realtype* g, void* user_data) {
    auto* self = static_cast<CvodeIntegrator*>(user_data);
    return self->system_.Witnesses(t, N_VGetArrayPointer(y), g);
  }
  // Keeps CVODE's message for the exception instead of letting it print to stderr.
  static void Error(int, const char* module, const char* function, char* msg, void* user_data) {
    auto* self = static_cast<CvodeIntegrator*>(user_data);
    self->last_error_ = fmt::format("{} {}: {}", module ? module : "", function ? function : "", msg ? msg : "");
  }
};

CvodeIntegrator::CvodeIntegrator(OdeSystem& system, const IntegratorOptions& options)
    : system_(system), options_(options) {
  SUNContext context = nullptr;
  if (SUNContext_Create(nullptr, &context) != 0) throw NumericalError("CVODE: SUNContext_Create failed");
  context_ = context;
  N_Vector y = N_VNew_Serial(StateIndex::kSize, context);
  N_Vector atol = N_VNew_Serial(StateIndex::kSize, context);
  vector_ = y;
  atol_ = atol;
  const bool adams = options.method == IntegrationMethod::kAdams;
  cvode_ = CVodeCreate(adams ? CV_ADAMS : CV_BDF, context);
  if (!y || !atol || !cvode_) {
    Release();
    throw NumericalError("CVODE: out of memory creating the integrator");
  }
  try {
    std::fill_n(N_VGetArrayPointer(y), StateIndex::kSize, 0.0);
    std::copy(options.absolute_tolerance.begin(), options.absolute_tolerance.end(), N_VGetArrayPointer(atol));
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

CvodeIntegrator::~CvodeIntegrator() { Release(); }

void CvodeIntegrator::Release() {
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
  cvode_ = solver_ = linear_ = matrix_ = atol_ = vector_ = context_ = nullptr;
}

void CvodeIntegrator::Check(int flag, const char* function) const {
  if (flag >= 0) return;
  char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by CVODE
  const std::string flag_name = name ? name : std::to_string(flag);
  std::free(name);
  throw NumericalError(fmt::format(
      "CVODE {} failed with {} at t = {:.17g} s, state m = {:.17g} kg, T = {:.17g} K, psi = {:.17g} rad, "
      "omega = {:.17g} rad/s{}{}",
      function, flag_name, t_, y_[StateIndex::kGasMass], y_[StateIndex::kGasTemperature],
      y_[StateIndex::kAngle], y_[StateIndex::kRate], last_error_.empty() ? "" : ": ", last_error_));
}

void CvodeIntegrator::AccumulateCounters() {
  long steps = 0, rhs = 0, roots = 0;
  CVodeGetNumSteps(cvode_, &steps);
  CVodeGetNumRhsEvals(cvode_, &rhs);
  if (root_count_ > 0) CVodeGetNumGEvals(cvode_, &roots);
  done_.steps += steps;
  done_.rhs_evaluations += rhs;
  done_.root_evaluations += roots;
}

IntegratorCounters CvodeIntegrator::counters() const {
  IntegratorCounters total = done_;
  long steps = 0, rhs = 0, roots = 0;
  CVodeGetNumSteps(cvode_, &steps);
  CVodeGetNumRhsEvals(cvode_, &rhs);
  if (root_count_ > 0) CVodeGetNumGEvals(cvode_, &roots);
  total.steps += steps;
  total.rhs_evaluations += rhs;
  total.root_evaluations += roots;
  return total;
}

void CvodeIntegrator::Reinit(double t0, const StateVector& y0) {
  // CVodeReInit zeroes CVODE's counters (and CVodeRootInit its root count): bank them first.
  AccumulateCounters();
  ++done_.reinitialisations;
  t_ = t0;
  y_ = y0;
  std::copy(y0.begin(), y0.end(), N_VGetArrayPointer(Vector(vector_)));
  last_error_.clear();
  Check(CVodeReInit(cvode_, t0, Vector(vector_)), "CVodeReInit");
}

void CvodeIntegrator::SetStopTime(double t_stop) { Check(CVodeSetStopTime(cvode_, t_stop), "CVodeSetStopTime"); }

void CvodeIntegrator::SetRoots(int count, const int* directions) {
  if (root_count_ > 0) {
    long roots = 0;
    CVodeGetNumGEvals(cvode_, &roots);
    done_.root_evaluations += roots;
  }
  Check(CVodeRootInit(cvode_, count, count > 0 ? &CvodeCallbacks::Roots : nullptr), "CVodeRootInit");
  root_count_ = count;
  if (count > 0) {
    int dirs[8] = {};
    std::copy_n(directions, std::min(count, 8), dirs);
    Check(CVodeSetRootDirection(cvode_, dirs), "CVodeSetRootDirection");
  }
}

StepOutcome CvodeIntegrator::IntegrateTo(double tout) { return Advance(tout, false); }
StepOutcome CvodeIntegrator::Step(double tout) { return Advance(tout, true); }

StepOutcome CvodeIntegrator::Advance(double tout, bool one_step) {
  N_Vector y = Vector(vector_);
  realtype t = t_;
  const int flag = CVode(cvode_, tout, y, &t, one_step ? CV_ONE_STEP : CV_NORMAL);
  if (flag < 0) Check(flag, "CVode");  // y_, t_ still hold the last good state: it goes in the message
  t_ = t;
  std::copy_n(N_VGetArrayPointer(y), StateIndex::kSize, y_.begin());
  StepOutcome outcome;
  outcome.t = t;
  if (flag == CV_ROOT_RETURN) {
    int found[8] = {};
    Check(CVodeGetRootInfo(cvode_, found), "CVodeGetRootInfo");
    outcome.kind = StepOutcome::Kind::kRoot;
    for (int i = 0; i < root_count_; ++i) {
      if (found[i] != 0) {
        outcome.root = i;
        break;
      }
    }
  } else if (flag == CV_TSTOP_RETURN || (!one_step && flag == CV_SUCCESS)) {
    outcome.kind = StepOutcome::Kind::kStopTime;
  } else {
    outcome.kind = StepOutcome::Kind::kStep;
  }
  return outcome;
}

}  // namespace coldgas::sim
