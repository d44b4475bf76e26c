#pragma once
// The [contours] parameters, shared by the contours stage and the slice stage.
#include <vector>

#include "contours.h"
#include "params.h"

namespace isolayer::contours {

std::vector<ParamSpec> param_specs();
ContoursOptions options_from(const Params& contours, const Params& process);
// Explicit levels must increase and lie inside (0, δ*max); throws InputError otherwise.
void check_levels(const std::vector<double>& levels, double delta_max);

}  // namespace isolayer::contours
