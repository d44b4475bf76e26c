#include "process_params.h"

#include "error.h"
#include "process_defaults.h"

namespace isolayer {

const std::vector<ParamSpec>& process_param_specs() {
  static const std::vector<ParamSpec> specs = {
      number_param("nozzle_mm", process_defaults::nozzle_mm, 0.0, 10.0, "mm",
                   "nozzle diameter, recorded with the plan (no stage reads it: the bead width is step_over_mm)", true),
      number_param("step_over_mm", process_defaults::step_over_mm, 0.0, 10.0, "mm", "step-over s_d between neighbouring beads", true),
      number_param("tau0_mm", process_defaults::tau0_mm, 0.0, 10.0, "mm", "initial layer thickness τ0 = Δδ0", true),
      number_param("tau_min_mm", process_defaults::tau_min_mm, 0.0, 10.0, "mm", "smallest printable thickness τ_l", true),
      number_param("tau_max_mm", process_defaults::tau_max_mm, 0.0, 10.0, "mm", "largest printable thickness τ_u (the step-over by default)",
                   true),
      number_param("filament_diameter_mm", process_defaults::filament_diameter_mm, 0.0, 10.0, "mm", "filament diameter (r_m is half of it)", true),
      number_param("ht_threshold", process_defaults::ht_threshold, 0.0, 100.0, "", "largest acceptable HT ratio (Eq. 1)", true),
  };
  return specs;
}

Params resolve_process_params(const PipelineConfig& config) {
  Params p = resolve_params(config, kProcessSection, process_param_specs());
  const double lo = p.number("tau_min_mm"), t0 = p.number("tau0_mm"), hi = p.number("tau_max_mm");
  if (lo > hi)
    throw InputError(config.source + ": process.tau_min_mm (" + param_text(lo) +
                     ") must not exceed process.tau_max_mm (" + param_text(hi) + ")");
  if (t0 < lo || t0 > hi)
    throw InputError(config.source + ": process.tau0_mm (" + param_text(t0) + ") must lie in [tau_min_mm, tau_max_mm] = [" +
                     param_text(lo) + ", " + param_text(hi) + "] mm");
  return p;
}

}  // namespace isolayer
