#pragma once
// The [verify] section: its keys, units and ranges, and the options they make.
#include <vector>

#include "params.h"
#include "verify.h"

namespace isolayer::verify {

std::vector<ParamSpec> param_specs();

// @param params  the resolved [verify] section
// @param process the resolved [process] section (s_d, the filament, τ0, the HT threshold)
// @param machine the machine: its printhead, plate and collision tolerances
// @throw InputError when verify.outside_tolerance_mm is below 0.87 verify.voxel_mm (the
//        voxel rule that decides inside or outside would then not be exact)
VerifyOptions options_from(const Params& params, const Params& process, const machine::Machine& machine);

}  // namespace isolayer::verify
