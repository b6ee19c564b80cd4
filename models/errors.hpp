#pragma once
/// The two kinds of failure the physics can report (the third kind, bad input, belongs to the
/// scenario loader in tools/). Each becomes its own exit status at the command line.

#include <stdexcept>
#include <string>

namespace coldgas {

/// The model has no solution for the given variables: names the equation and says why,
/// e.g. "eq. 4.6: the throat (5.0 mm) is wider than the nozzle inlet (4.0 mm)". Exit status 3.
class NoSolutionError : public std::runtime_error {
 public:
  NoSolutionError(std::string equation, const std::string& reason)
      : std::runtime_error(equation + ": " + reason), equation_(std::move(equation)) {}
  const std::string& equation() const { return equation_; }

 private:
  std::string equation_;
};

/// A numerical method failed (a root solver that does not converge, an integrator error): the
/// message carries the state it happened in. Never turned into a number. Exit status 4.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace coldgas
