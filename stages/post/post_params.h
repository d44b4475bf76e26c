#pragma once
// The [post] parameters: printing and travel, the printer's start and end, and the 5-axis
// machine the machine G-code is made for.
#include <optional>
#include <string>
#include <vector>

#include "gstar_code.h"
#include "machine_gcode.h"
#include "params.h"
#include "travel.h"

namespace isolayer::post {

std::vector<ParamSpec> param_specs();

struct PostOptions {
  TravelOptions travel;
  GStarSetup setup;
  double travel_feed = 6000;               // mm/min, for the time estimate and the machine file
  std::optional<MachineCodeOptions> machine;  // none: no machine file
  std::string kinematics;                  // "bc", "ac" or "none": names print.<kinematics>.gcode
  bool replay = true;                      // check the machine file by forward kinematics
};

// Throws InputError for values that the ranges alone cannot rule out.
PostOptions options_from(const Params& post);

}  // namespace isolayer::post
