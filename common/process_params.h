#pragma once
// The [process] section: nozzle and layer figures every stage shares (docs/DESIGN.md: nozzle 1 mm,
// step-over s_d = 1 mm, τ0 = Δδ0 = 0.5 mm, τ_u = s_d, HT threshold 1.5).
#include <vector>

#include "params.h"

namespace isolayer {

inline constexpr const char* kProcessSection = "process";

const std::vector<ParamSpec>& process_param_specs();

// Resolves [process] and checks the relations between its values (τ_l ≤ τ0 ≤ τ_u).
// The defaults are process_defaults.h's.
// @throw InputError naming config.source and the key: unknown, out of range, or τ0 outside [τ_l, τ_u]
Params resolve_process_params(const PipelineConfig& config);

}  // namespace isolayer
