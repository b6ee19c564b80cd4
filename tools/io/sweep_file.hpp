#pragma once
/// The sweep file of `coldgas sweep -o` (docs/results-format.md, "Sweep file"): one column per
/// varied key, flag, sized quantity and criterion, as HDF5 (one 1-D dataset per column under
/// /points/, with a `unit` attribute) or CSV (one line per point). Both are written under a
/// temporary name and renamed, so the file is complete or absent. Both throw FileWriteError.

#include <string>
#include <vector>

#include "tools/cli/sweep.hpp"

namespace coldgas {

/// The columns of the sweep file in their order: the varied keys, `solved`, `feasible`, every
/// numeric field of the size JSON's top level and `design` block, `pass_<criterion>` and
/// `margin_<criterion>` per criterion, `error`.
std::vector<SweepColumn> SweepColumns(const Sweep& sweep);

void WriteSweepHdf5(const Sweep& sweep, const std::string& path);
void WriteSweepCsv(const Sweep& sweep, const std::string& path);

}  // namespace coldgas
