#pragma once
/// The [blowdown] section of a scenario resolved into the numbers a run needs
/// (models/blowdown.hpp): the sized sphere from the sizing (D_r, e_p, p_i, T_i,
/// tank.density_kg_per_m3), or the sphere or cylinder the section gives.

#include "models/blowdown.hpp"
#include "scenario/scenario.hpp"

namespace coldgas {

/// Sizes the design first when blowdown.vessel = "sized-sphere" (NoSolutionError when it has no
/// solution). The scenario must come from LoadBlowdownScenario (which checks what each vessel needs).
BlowdownParams ResolveBlowdown(const Scenario& scenario);

}  // namespace coldgas
