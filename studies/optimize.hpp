#pragma once
/// The cheapest design of a box (`coldgas optimize`): minimise an objective over a box of free
/// variables subject to constraints "margin >= 0", where both come from a caller's evaluator.
/// This file knows nothing of scenarios or the sizing: the study (app/optimize_study.*)
/// supplies the evaluator, which sizes a design at x and returns its objective and the margins
/// of the design criteria.
///
/// The method, in four steps:
///  1. a coarse grid of the box (points per axis from the options), evaluated in parallel and
///     stored by index, so the result does not depend on the thread count;
///  2. starts: the feasible grid points that are local minima of the grid (no feasible
///     neighbour is cheaper), cheapest first, then the next cheapest feasible points, up to
///     `starts`; when no grid point is feasible, a first phase minimises the worst violation
///     from the least-violated grid points and starts from the feasible point it finds;
///  3. NLopt COBYLA (a derivative-free method with linear models of the objective and every
///     constraint) from each start, in variables normalised to [0, 1], each run polished: COBYLA
///     restarted from its best with a ten times smaller step until a restart improves the
///     objective by less than `objective_relative_tolerance` of it. The optimum is the best
///     evaluation that passes every constraint (margin >= 0 exactly) over every run, the earlier
///     start winning a tie;
///  4. shadow prices of the active constraints (|margin| <= active_tolerance): the problem
///     re-optimised from the optimum with that one constraint relaxed to margin >= -h and
///     tightened to margin >= +h, price = (f(tight) - f(relaxed)) / (2 h), the fall of the
///     objective per unit relaxation of the margin (a central difference, error O(h^2)).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace coldgas {

/// One constraint at one point: passes when value >= 0 (a relative margin, say).
struct Margin {
  std::string name;
  double value = 0.0;
};

/// What the evaluator says of one point. A point without a solution (`solved` false) counts
/// as failing every constraint; `margins` has the same names in the same order at every solved
/// point.
struct Evaluation {
  bool solved = false;
  double objective = 0.0;
  std::vector<Margin> margins;
};

/// Evaluates the point x (one value per free variable, in box order). Called from several
/// threads at once when threads > 1, so it must be safe to call concurrently; it must not throw
/// for a point without a solution (return solved = false), and whatever it throws ends the
/// optimisation and is rethrown by Optimize.
using Evaluator = std::function<Evaluation(const std::vector<double>& x)>;

/// The free variables and their bounds, lower < upper.
struct Box {
  std::vector<std::string> names;
  std::vector<double> lower;
  std::vector<double> upper;
};

/// The coarse grid's points in all, at most (issue 20 item 7): about a minute of sizings on two
/// cores and ~0.5 GB of evaluated points. 31 per axis for 4 free keys, 15 for 5, 10 for 6.
inline constexpr std::size_t kMaxGridPoints = 1'000'000;

/// points_per_axis^dimension, or SIZE_MAX when that overflows.
std::size_t GridPointCount(std::size_t dimension, int points_per_axis);

/// The grid's points per axis for `dimension` free variables when none are given (0).
int DefaultGridPoints(std::size_t dimension);

struct OptimizeOptions {
  int grid_points_per_axis = 0;  // >= 2; 0: by dimension, 33 / 13 / 7 / 5 / 4 / 3 points for 1 to 6+
  int starts = 4;                // COBYLA runs from the grid, >= 1
  double objective_relative_tolerance = 1e-9;
  double active_tolerance = 1e-6;       // |margin| at or below: active
  double shadow_margin_step = 1e-4;     // h of the shadow-price differences, in margin units
  int max_evaluations_per_run = 3000;   // per COBYLA run
  int threads = 1;                      // grid points and runs in parallel (studies/parallel_map.hpp); 0: all cores
};

/// One evaluated point.
struct EvaluatedPoint {
  std::vector<double> x;
  Evaluation evaluation;
};

/// The objective's response to one active constraint: relaxed and tightened by h.
struct ShadowPrice {
  std::string name;             // the constraint
  double price = 0.0;           // -d(objective)/d(relaxation of the margin), objective units
  double relaxed_objective = 0.0;    // the optimum with margin >= -h
  double tightened_objective = 0.0;  // with margin >= +h (NaN when no such design exists: then
                                     //   price is the one-sided (f - f(relaxed)) / h)
  double margin_step = 0.0;     // h
};

struct OptimizeResult {
  bool feasible = false;           // some evaluation passed every constraint
  EvaluatedPoint optimum;          // the best such evaluation (when feasible)
  std::vector<std::string> active; // constraints with |margin| <= active_tolerance there
  std::vector<int> bound_side;     // per variable: -1 on its lower bound, +1 on its upper, 0 inside
                                   //   (within 1e-9 of the box width): the box, not a criterion, holds it
  std::vector<ShadowPrice> shadow_prices;  // one per active constraint, in their order
  EvaluatedPoint least_violated;   // when not feasible: the point of least worst violation
  std::vector<std::vector<double>> start_points;  // where the COBYLA runs began
  std::vector<EvaluatedPoint> grid;               // the coarse grid, row-major (last axis fastest)
  int grid_points_per_axis = 0;
  std::size_t grid_feasible = 0;
  std::size_t evaluations = 0;          // every call of the evaluator
  std::size_t shadow_evaluations = 0;   // of which for the shadow prices
  int threads = 1;
  double wall_time_s = 0.0;
};

/// Runs the four steps above. Throws std::invalid_argument for a bad box or options, and
/// whatever the evaluator throws. Deterministic: the same result for any thread count.
OptimizeResult Optimize(const Box& box, const Evaluator& evaluate, const OptimizeOptions& options);

/// The worst violation of a point, max(-margin) over its constraints (<= 0: passes all);
/// +infinity without a solution.
double WorstViolation(const Evaluation& evaluation);

}  // namespace coldgas
