#pragma once
/// The sweep file of `coldgas sweep -o` (docs/results-format.md, "Sweep file"): one column per
/// varied key, flag, sized quantity and criterion, as HDF5 (one 1-D dataset per column under
/// /points/, with a `unit` attribute) or CSV (one line per point). Both are written under a
/// temporary name and renamed, so the file is complete or absent. Both throw FileWriteError.

#include <string>
#include <vector>

#include "studies/sweep.hpp"

namespace coldgas {

/// One column of the sweep file: a varied key, a sized quantity, a flag, or the error text.
struct SweepColumn {
  std::string name;
  std::string unit;                // "1" for pure numbers and flags, "" for text
  std::string key;                 // the full scenario key, for a varied key only
  bool is_flag = false;            // 1/0, stored as integers
  bool is_text = false;            // `error`
  std::vector<double> numbers;     // one per point; NaN where not solved
  std::vector<std::string> texts;  // one per point, for is_text
};


/// The columns of the sweep file in their order: the varied keys, `solved`, `feasible`, every
/// numeric field of the size JSON's top level and `design` block, `pass_<criterion>` and
/// `margin_<criterion>` per criterion, `error`.
std::vector<SweepColumn> SweepColumns(const Sweep& sweep);

/// `objective`: what ranked the feasible points (sweep --objective), the root attribute `objective`.
void WriteSweepHdf5(const Sweep& sweep, const std::string& path, const std::string& objective = "total_cost");
void WriteSweepCsv(const Sweep& sweep, const std::string& path);

}  // namespace coldgas
