#include "post_params.h"

#include <algorithm>
#include <numbers>

#include "error.h"

namespace isolayer::post {
namespace {

constexpr double kDeg = std::numbers::pi / 180;

// A [min, max] pair from a list parameter, checked.
std::pair<double, double> limits(const Params& p, const std::string& key, std::size_t i = 0) {
  const auto& l = p.list(key);
  if (!(l[2 * i] < l[2 * i + 1])) throw InputError("post." + key + ": each minimum must be below its maximum");
  return {l[2 * i], l[2 * i + 1]};
}

int direction(const Params& p, const std::string& key) {
  const auto d = p.integer(key);
  if (d == 0) throw InputError("post." + key + " must be 1 or -1");
  return static_cast<int>(d);
}

Eigen::Vector3d vector3(const Params& p, const std::string& key) {
  const auto& l = p.list(key);
  return {l[0], l[1], l[2]};
}

MachineOptions machine_from(const Params& p) {
  MachineOptions m;
  const std::string& kind = p.choice("kinematics");
  m.kind = kind == "ac" ? TableKind::AC : TableKind::BC;
  const std::string tilt = p.choice("tilt_letter") == "auto" ? (kind == "ac" ? "A" : "B") : p.choice("tilt_letter");
  const std::string& rotary = p.choice("rotary_letter");
  if (tilt == rotary) throw InputError("post.tilt_letter and post.rotary_letter name the same axis " + tilt);
  m.letters = "XYZ" + tilt + rotary;
  m.tilt_center = vector3(p, "tilt_center_mm");
  m.rotary_center = vector3(p, "rotary_center_mm");
  std::tie(m.tilt_min, m.tilt_max) = limits(p, "tilt_limits_deg");
  std::tie(m.rotary_min, m.rotary_max) = limits(p, "rotary_limits_deg");
  m.tilt_min *= kDeg, m.tilt_max *= kDeg, m.rotary_min *= kDeg, m.rotary_max *= kDeg;
  for (std::size_t k = 0; k < 3; ++k)
    std::tie(m.linear_min[static_cast<Eigen::Index>(k)], m.linear_max[static_cast<Eigen::Index>(k)]) =
        limits(p, "linear_limits_mm", k);
  m.tilt_direction = direction(p, "tilt_direction");
  m.rotary_direction = direction(p, "rotary_direction");
  m.singular_angle = p.number("singular_deg") * kDeg;
  return m;
}

}  // namespace

std::vector<ParamSpec> param_specs() {
  return {
      number_param("print_feed_mm_min", 1200, 0, 1e5, "mm/min", "tip speed while printing", true),
      number_param("travel_feed_mm_min", 6000, 0, 1e5, "mm/min", "tip speed of travels", true),
      number_param("retract_mm", 1.0, 0, 20, "mm", "filament pulled back for every travel"),
      number_param("retract_feed_mm_min", 2400, 0, 1e5, "mm/min", "filament speed of retracting", true),
      number_param("lift_mm", 2.0, 0, 100, "mm", "lift along the nozzle axis before a travel", true),
      number_param("max_lift_mm", 32.0, 0, 1000, "mm", "largest lift tried before going over the top of the part", true),
      number_param("clearance_mm", 1.0, 0, 100, "mm", "smallest distance of a travel from printed material", true),
      choice_param("travel_queries", "trees", {"trees", "grid"},
                   "what answers the travel checks: the printed part's per-surface AABB trees, or its distance grid "
                   "as well (the same exact distances; the grid costs a narrow band per patch)"),
      number_param("travel_voxel_mm", 1.0, 0, 10, "mm", "voxel of the travel-check distance grid (travel_queries = grid)", true),
      number_param("travel_search_mm", 1.0, 0, 10, "mm",
                   "lattice spacing of the search through free space for travels no lift and not the route over the top clears",
                   true),
      integer_param("travel_search_max_nodes", 200000, 1, 100000000,
                    "lattice nodes a travel's search expands before the travel counts as unresolved"),
      number_param("nozzle_temp_c", 210, 0, 500, "°C", "nozzle temperature"),
      number_param("bed_temp_c", 60, 0, 200, "°C", "bed temperature (0: no bed heating)"),
      number_param("fan_percent", 100, 0, 100, "%", "part cooling fan from the second print position on"),
      bool_param("home", true, "home the machine (G28) in the start sequence"),
      number_param("prime_mm", 5, 0, 100, "mm", "filament primed before the first move"),
      choice_param("kinematics", "bc", {"bc", "ac", "none"},
                   "machine G-code for a B-C or A-C tilting-rotary table (print.<kinematics>.gcode), or none"),
      choice_param("tilt_letter", "auto", {"auto", "A", "B", "U", "V", "W"}, "letter of the tilting axis (auto: B for bc, A for ac)"),
      choice_param("rotary_letter", "C", {"C", "A", "B", "U", "V", "W"}, "letter of the rotary (table) axis"),
      list_param("tilt_limits_deg", {-120, 120}, 2, "deg", "tilting axis limits [min, max] as the controller counts"),
      list_param("rotary_limits_deg", {-36000, 36000}, 2, "deg", "rotary axis limits [min, max]"),
      list_param("linear_limits_mm", {-1000, 1000, -1000, 1000, -1000, 1000}, 6, "mm", "X, Y, Z limits [min, max] each"),
      integer_param("tilt_direction", 1, -1, 1, "1, or -1 where the tilting axis turns the other way"),
      integer_param("rotary_direction", 1, -1, 1, "1, or -1 where the rotary axis turns the other way"),
      list_param("tilt_center_mm", {0, 0, 0}, 3, "mm", "a point on the tilting axis, part frame at zero angles"),
      list_param("rotary_center_mm", {0, 0, 0}, 3, "mm", "a point on the rotary axis, part frame at zero angles"),
      number_param("singular_deg", 1.0, 0, 45, "deg", "within this of vertical the rotary axis is held, not spun"),
      number_param("tolerance_mm", 0.01, 0, 10, "mm", "largest tip deviation from a straight move (moves are subdivided)", true),
      bool_param("inverse_time", false, "inverse-time feed (G93) instead of tip-speed-compensated F"),
      number_param("rotary_feed_deg_min", 3600, 0, 1e6, "deg/min", "speed of moves that only turn the table", true),
      bool_param("replay_check", true, "replay the machine file by forward kinematics and fail beyond 1e-6 mm / 1e-6 rad"),
  };
}

PostOptions options_from(const Params& p) {
  PostOptions o;
  TravelOptions& t = o.travel;
  t.print_feed = p.number("print_feed_mm_min");
  t.retract_mm = p.number("retract_mm");
  t.retract_feed = p.number("retract_feed_mm_min");
  t.lift_mm = p.number("lift_mm");
  t.max_lift_mm = p.number("max_lift_mm");
  t.clearance_mm = p.number("clearance_mm");
  t.voxel_mm = p.number("travel_voxel_mm");
  t.use_grid = p.choice("travel_queries") == "grid";
  t.sample_mm = std::min(t.voxel_mm, t.clearance_mm) / 2;
  t.search.spacing_mm = p.number("travel_search_mm");
  t.search.max_expanded = static_cast<std::size_t>(p.integer("travel_search_max_nodes"));
  if (t.max_lift_mm < t.lift_mm) throw InputError("post.max_lift_mm must not be below post.lift_mm");
  o.travel_feed = p.number("travel_feed_mm_min");
  GStarSetup& s = o.setup;
  s.nozzle_temperature_c = p.number("nozzle_temp_c");
  s.bed_temperature_c = p.number("bed_temp_c");
  s.fan_percent = p.number("fan_percent");
  s.home = p.boolean("home");
  s.prime_mm = p.number("prime_mm");
  o.kinematics = p.choice("kinematics");
  o.replay = p.boolean("replay_check");
  if (o.kinematics != "none") {
    MachineCodeOptions m;
    m.machine = machine_from(p);
    m.tolerance = p.number("tolerance_mm");
    m.inverse_time = p.boolean("inverse_time");
    m.travel_feed = o.travel_feed;
    m.rotary_feed_deg_min = p.number("rotary_feed_deg_min");
    o.machine = m;
  }
  return o;
}

}  // namespace isolayer::post
