#pragma once
// The [process] section's defaults: the paper's figures (Section 4; docs/DESIGN.md: nozzle 1 mm,
// s_d = 1 mm, τ0 = Δδ0 = 0.5 mm, τ_l = 0.3 mm, τ_u = s_d, 1.75 mm filament, HT 1.5).
// process_param_specs() builds the [process] table from these, and an options struct whose
// default derives from [process] (a key left "none": 2 process.tau_min_mm, ...) writes the
// derivation with them, so that no struct states a number the parameter table could
// contradict (tests/test_defaults.cpp checks every struct against the tables).
namespace isolayer::process_defaults {

inline constexpr double nozzle_mm = 1.0;
inline constexpr double step_over_mm = 1.0;            // s_d, mm
inline constexpr double tau0_mm = 0.5;                 // τ0 = Δδ0, mm
inline constexpr double tau_min_mm = 0.3;              // τ_l, mm
inline constexpr double tau_max_mm = step_over_mm;     // τ_u = s_d, mm
inline constexpr double filament_diameter_mm = 1.75;   // 2 r_m (Eq. 12), mm
inline constexpr double ht_threshold = 1.5;            // Eq. 1, a ratio

}  // namespace isolayer::process_defaults
