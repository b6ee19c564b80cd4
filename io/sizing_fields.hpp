#pragma once
/// The numeric fields of the sizing as the formats name them: the top level of the size JSON and
/// its `design` block (docs/results-format.md), each with its getter on SizingResult. The size
/// JSON and the sweep file's columns both come from this one list.

#include <span>

#include "models/sizing.hpp"

namespace coldgas {

struct SizingField {
  const char* name;  // "total_cost", "exit_mach"
  bool in_design_block;  // under "design" in the size JSON, else at its top level
  double (*value)(const SizingResult&);
};

std::span<const SizingField> SizingFields();

}  // namespace coldgas
