// One home for each default: the parameter specs (common/params.h, built in each stage's
// *_params.cpp). These tests hold everything else to them:
//  - pipelines/default.toml, hand-written for its comments: every key it holds has the spec's
//    default (exact value, lists too) and every spec key is in it;
//  - the options structs' in-class values, key by key: each key is bound to the field the
//    stage's own options_from sets from it, the struct's default equals what options_from
//    makes of the spec's default, and another value of the key shows through the binding
//    (so that a binding cannot read the wrong field);
//  - every stage's --help: each key of each section it reads shown with the spec's default,
//    range and unit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "cli.h"
#include "contours_params.h"
#include "error.h"
#include "field_params.h"
#include "fill_params.h"
#include "harmonic_params.h"
#include "machine.h"
#include "params.h"
#include "path_params.h"
#include "post_params.h"
#include "process_params.h"
#include "slice_params.h"
#include "verify_params.h"

using namespace isolayer;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

struct Section {
  std::string name;
  std::vector<ParamSpec> specs;
};

// Every section of the pipeline file but [pipeline] (the stage list, no parameters).
const std::vector<Section>& all_sections() {
  static const std::vector<Section> s = {
      {kProcessSection, process_param_specs()}, {machine::kMachineSection, machine::machine_param_specs()},
      {"field", field::param_specs()},          {"contours", contours::param_specs()},
      {"fill", fill::param_specs()},            {"harmonic", harmonic::param_specs()},
      {"slice", slice::param_specs()},          {"path", path::param_specs()},
      {"post", post::param_specs()},            {"verify", verify::param_specs()},
  };
  return s;
}

const std::vector<ParamSpec>& specs_of(const std::string& section) {
  for (const auto& s : all_sections())
    if (s.name == section) return s.specs;
  throw std::logic_error("no section " + section);
}

std::pair<std::string, std::string> split_key(const std::string& full) {
  const auto dot = full.find('.');
  return {full.substr(0, dot), full.substr(dot + 1)};
}

const ParamSpec& spec_of(const std::string& full) {
  const auto [section, key] = split_key(full);
  for (const auto& s : specs_of(section))
    if (s.key == key) return s;
  throw std::logic_error("no spec " + full);
}

using Sections = std::map<std::string, Params>;

// Every section resolved from the specs' defaults alone (not default.toml: that is tested on
// its own), with `set` ("section.key" -> value) on top.
Sections resolve_all(const std::map<std::string, ParamValue>& set = {}) {
  PipelineConfig c;
  c.source = "test_defaults";
  for (const auto& [full, v] : set) {
    const auto [section, key] = split_key(full);
    c.sections[section][key] = v;
  }
  Sections r;
  for (const auto& s : all_sections())
    r[s.name] = s.name == kProcessSection                ? resolve_process_params(c)
                : s.name == machine::kMachineSection ? machine::resolve_machine_params(c)
                                                         : resolve_params(c, s.name, s.specs);
  return r;
}

// Equal, numbers to rounding (a binding may convert degrees to radians and back).
bool same(const ParamValue& a, const ParamValue& b) {
  const auto close = [](double x, double y) {
    return std::abs(x - y) <= 1e-12 * std::max({1.0, std::abs(x), std::abs(y)});
  };
  if (const auto* x = std::get_if<double>(&a)) {
    const auto* y = std::get_if<double>(&b);
    return y && close(*x, *y);
  }
  if (const auto* x = std::get_if<std::vector<double>>(&a)) {
    const auto* y = std::get_if<std::vector<double>>(&b);
    if (!y || x->size() != y->size()) return false;
    for (std::size_t i = 0; i < x->size(); ++i)
      if (!close((*x)[i], (*y)[i])) return false;
    return true;
  }
  return a == b;
}

// Values to put in place of a key's default, in the order tried: a cross-key rule may refuse
// one (post.max_lift_mm >= post.lift_mm, machine.tilt_direction != 0), then the next is.
std::vector<ParamValue> other_values(const ParamSpec& s) {
  std::vector<ParamValue> v;
  switch (s.kind) {
    case ParamSpec::Kind::Number:
      if (std::holds_alternative<std::string>(s.default_value)) return {0.7, 1.3, 5.0};
      for (double d = std::get<double>(s.default_value); double x : {d * 0.9, d * 1.1, d + 0.1, d - 0.1})
        if (x != d) v.push_back(x);
      return v;
    case ParamSpec::Kind::Integer: {
      const std::int64_t i = std::get<std::int64_t>(s.default_value);
      return {i - 1, i + 1, -i};
    }
    case ParamSpec::Kind::Boolean:
      return {!std::get<bool>(s.default_value)};
    case ParamSpec::Kind::Choice:
      for (const auto& c : s.choices)
        if (c != std::get<std::string>(s.default_value)) v.push_back(c);
      return v;
    case ParamSpec::Kind::NumberList: {
      const auto& l = std::get<std::vector<double>>(s.default_value);
      // An empty default of any length: one entry, or six (machine.robot_*_mm_deg: [] or a frame).
      if (l.empty()) return {std::vector<double>{1.0}, std::vector<double>{1, 2, 3, 4, 5, 6}};
      for (double f : {0.9, 1.1}) {
        std::vector<double> m;
        for (double x : l) m.push_back(x * f + 0.1);
        v.push_back(m);
      }
      return v;
    }
  }
  return v;
}

ParamValue list(const Eigen::Vector3d& x) { return std::vector<double>{x.x(), x.y(), x.z()}; }
ParamValue list(const Eigen::Vector2d& x) { return std::vector<double>{x.x(), x.y()}; }
ParamValue integer(std::int64_t i) { return i; }
// machine.linear_limits_mm's order: X min, X max, Y min, ...
ParamValue limits(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return std::vector<double>{lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z()};
}
ParamValue none_or(const std::optional<double>& x) { return x ? ParamValue(*x) : ParamValue(std::string("none")); }

// One key and the field of T that options_from sets from it, in the key's unit.
template <class T>
struct Binding {
  std::string key;  // "section.key"
  std::function<ParamValue(const T&)> get;
};

template <class T>
struct OptionsTable {
  std::vector<std::string> sections;     // every key of these must be bound (or read elsewhere)
  std::set<std::string> read_elsewhere;  // "section.key" the stage's main reads, not T
  std::function<T(const Sections&)> build;  // the stage's own options_from
  std::vector<Binding<T>> bindings;
};

template <class T>
std::set<std::string> bound_keys(const OptionsTable<T>& t) {
  std::set<std::string> keys(t.read_elsewhere);
  for (const auto& b : t.bindings) keys.insert(b.key);
  return keys;
}

template <class T>
void check_table(const OptionsTable<T>& t) {
  const std::set<std::string> bound = bound_keys(t);
  for (const auto& section : t.sections)
    for (const auto& s : specs_of(section))
      EXPECT_TRUE(bound.count(section + "." + s.key)) << section << "." << s.key << " is bound to no field of the options";

  const T fresh{};
  const T built = t.build(resolve_all());
  for (const auto& b : t.bindings)
    EXPECT_TRUE(same(b.get(fresh), b.get(built)))
        << b.key << ": the struct's in-class value is " << param_text(b.get(fresh)) << ", the spec's default makes "
        << param_text(b.get(built));

  for (const auto& b : t.bindings) {
    const auto [section, key] = split_key(b.key);
    bool accepted = false;
    for (const ParamValue& v : other_values(spec_of(b.key))) {
      std::optional<ParamValue> got, given;
      try {
        const Sections r = resolve_all({{b.key, v}});
        got = b.get(t.build(r));
        given = r.at(section).values().at(key);
      } catch (const InputError&) {
        continue;  // refused by a rule between keys: try the next value
      }
      accepted = true;
      EXPECT_TRUE(same(*got, *given)) << b.key << " = " << param_text(*given) << " reaches the options as "
                                      << param_text(*got) << ": the binding reads another field";
      break;
    }
    EXPECT_TRUE(accepted) << b.key << ": no other value was accepted";
  }
}

// ---- the tables, one per options struct -------------------------------------------------

machine::Machine machine_of(const Sections& r) { return machine::machine_from(r.at(machine::kMachineSection)); }

OptionsTable<machine::Machine> machine_table() {
  using M = machine::Machine;
  const auto auto_kinematics = [](const M& m) { return std::string(m.preset == "ac-table" ? "ac" : "bc"); };
  return {{machine::kMachineSection},
          {},
          machine_of,
          {
              {"machine.preset", [](const M& m) { return m.preset; }},
              {"machine.kinematics",
               [=](const M& m) {
                 return std::string(m.table.kinematics == "none"                ? "none"
                                    : m.table.kinematics == auto_kinematics(m) ? "auto"
                                                                                : m.table.kinematics);
               }},
              {"machine.tilt_letter",
               [=](const M& m) {
                 return m.table.tilt_letter == (auto_kinematics(m) == "ac" ? "A" : "B") ? std::string("auto")
                                                                                         : m.table.tilt_letter;
               }},
              {"machine.rotary_letter", [](const M& m) { return m.table.rotary_letter; }},
              {"machine.tilt_limits_deg",
               [](const M& m) { return std::vector<double>{m.table.tilt_min_deg, m.table.tilt_max_deg}; }},
              {"machine.rotary_limits_deg",
               [](const M& m) { return std::vector<double>{m.table.rotary_min_deg, m.table.rotary_max_deg}; }},
              {"machine.linear_limits_mm", [](const M& m) { return limits(m.table.linear_min, m.table.linear_max); }},
              {"machine.tilt_direction", [](const M& m) { return integer(m.table.tilt_direction); }},
              {"machine.rotary_direction", [](const M& m) { return integer(m.table.rotary_direction); }},
              {"machine.tilt_center_mm", [](const M& m) { return list(m.table.tilt_center); }},
              {"machine.rotary_center_mm", [](const M& m) { return list(m.table.rotary_center); }},
              {"machine.singular_deg", [](const M& m) { return ParamValue(m.table.singular_deg); }},
              {"machine.nozzle_tip_radius_mm", [](const M& m) { return ParamValue(m.head.nozzle.tip_radius); }},
              {"machine.nozzle_half_angle_deg", [](const M& m) { return ParamValue(m.head.nozzle.half_angle / kDeg); }},
              {"machine.nozzle_length_mm", [](const M& m) { return ParamValue(m.head.nozzle.length); }},
              {"machine.block", [](const M& m) { return ParamValue(m.head.block.has_value()); }},
              {"machine.block_size_mm", [](const M& m) { return list(m.head.block.value_or(machine::HeaterBlock{}).size); }},
              {"machine.block_centre_mm",
               [](const M& m) { return list(m.head.block.value_or(machine::HeaterBlock{}).centre); }},
              {"machine.carriage", [](const M& m) { return ParamValue(m.head.carriage.has_value()); }},
              {"machine.carriage_radius_mm",
               [](const M& m) { return ParamValue(m.head.carriage.value_or(machine::Carriage{}).radius); }},
              {"machine.carriage_span_mm",
               [](const M& m) {
                 const auto c = m.head.carriage.value_or(machine::Carriage{});
                 return std::vector<double>{c.bottom, c.top};
               }},
              {"machine.carriage_offset_mm",
               [](const M& m) { return list(m.head.carriage.value_or(machine::Carriage{}).offset); }},
              {"machine.plate_shape",
               [](const M& m) {
                 return std::string(m.plate.shape == machine::BuildPlate::Shape::rectangle ? "rectangle" : "disk");
               }},
              {"machine.plate_radius_mm", [](const M& m) { return ParamValue(m.plate.radius); }},
              {"machine.plate_size_mm", [](const M& m) { return list(m.plate.size); }},
              {"machine.plate_centre_mm", [](const M& m) { return list(m.plate.centre); }},
              {"machine.plate_thickness_mm", [](const M& m) { return ParamValue(m.plate.thickness); }},
              {"machine.collision_tolerance_mm", [](const M& m) { return ParamValue(m.check.tolerance); }},
              {"machine.collision_resolution_mm", [](const M& m) { return ParamValue(m.check.resolution); }},
              {"machine.sweep_tolerance_mm", [](const M& m) { return ParamValue(m.sweep_tolerance); }},
              {"machine.accept_collisions", [](const M& m) { return ParamValue(m.accept_collisions); }},
              {"machine.robot_fixed_frame_mm_deg", [](const M& m) { return ParamValue(m.robot_options.fixed_frame); }},
              {"machine.robot_tcp_mm_deg", [](const M& m) { return ParamValue(m.robot_options.tcp_frame); }},
              {"machine.robot_singular_deg", [](const M& m) { return ParamValue(m.robot_options.singular_margin / kDeg); }},
              {"machine.robot_shoulder_mm", [](const M& m) { return ParamValue(m.robot_options.shoulder_margin); }},
              {"machine.robot_limit_margin_deg", [](const M& m) { return ParamValue(m.robot_options.limit_margin / kDeg); }},
              {"machine.robot_turn_deg",
               [](const M& m) {
                 return none_or(m.robot_options.turn ? std::optional(*m.robot_options.turn / kDeg) : std::nullopt);
               }},
              {"machine.robot_turn_step_deg", [](const M& m) { return ParamValue(m.robot_options.turn_step / kDeg); }},
              {"machine.robot_blend_mm", [](const M& m) { return ParamValue(m.robot_options.blend); }},
              {"machine.robot_analog_output", [](const M& m) { return integer(m.robot_options.analog_output); }},
              {"machine.robot_extruder_full_scale_mm_min",
               [](const M& m) { return ParamValue(m.robot_options.extruder_full_scale); }},
              {"machine.robot_acceleration_mm_s2", [](const M& m) { return ParamValue(m.robot_options.acceleration); }},
          }};
}

OptionsTable<field::FieldOptions> field_table() {
  using O = field::FieldOptions;
  return {{"field"},
          {},
          [](const Sections& r) { return field::options_from(r.at("field"), r.at(kProcessSection)); },
          {
              {"field.method", [](const O& o) { return field::field_method_name(o.method); }},
              {"field.heat_time_factor", [](const O& o) { return ParamValue(o.heat.time_factor); }},
              {"field.heat_refinements", [](const O& o) { return integer(o.heat.refinements); }},
              {"field.rotate_deg",
               [](const O& o) { return std::vector<double>(o.rotate_deg.begin(), o.rotate_deg.end()); }},
              {"field.scale", [](const O& o) { return ParamValue(o.scale); }},
              {"field.cut_base_z", [](const O& o) { return none_or(o.cut_base_z); }},
              {"field.base_angle_deg", [](const O& o) { return ParamValue(o.base.max_angle_deg); }},
              {"field.build_volume_mm",
               [](const O& o) { return std::vector<double>(o.build_volume_mm.begin(), o.build_volume_mm.end()); }},
              {"field.check_size", [](const O& o) { return ParamValue(o.check_size); }},
              {"field.remesh",
               [](const O& o) {
                 return std::string(o.remesh == field::RemeshMode::Auto     ? "auto"
                                    : o.remesh == field::RemeshMode::Always ? "always"
                                                                            : "never");
               }},
              {"field.remesh_edge_mm", [](const O& o) { return ParamValue(o.remesh_options.target_edge); }},
              {"field.remesh_max_aspect", [](const O& o) { return ParamValue(o.remesh_options.max_aspect); }},
              {"field.remesh_iterations", [](const O& o) { return integer(o.remesh_options.iterations); }},
              {"field.remesh_tolerance_mm", [](const O& o) { return none_or(o.remesh_options.tolerance); }},
              {"process.tau_min_mm", [](const O& o) { return ParamValue(o.min_height_mm); }},
              {"process.step_over_mm", [](const O& o) { return ParamValue(o.min_base_mm / 2); }},
              {"process.step_over_mm", [](const O& o) { return ParamValue(o.remesh_options.target_edge); }},
          }};
}

OptionsTable<contours::ContoursOptions> contours_table() {
  using O = contours::ContoursOptions;
  return {{"contours"},
          {},
          [](const Sections& r) { return contours::options_from(r.at("contours"), r.at(kProcessSection)); },
          {
              {"contours.tolerance", [](const O& o) { return ParamValue(o.choice.tolerance); }},
              {"contours.max_iterations", [](const O& o) { return integer(o.choice.max_iterations); }},
              {"contours.levels_mm", [](const O& o) { return ParamValue(o.levels); }},
              {"process.tau0_mm", [](const O& o) { return ParamValue(o.choice.target_thickness); }},
          }};
}

std::string triangulation_name(fill::TriangulationMethod m) {
  return m == fill::TriangulationMethod::DelaunayRefinement ? "delaunay" : "advancing_front";
}

OptionsTable<fill::FillOptions> fill_table() {
  using O = fill::FillOptions;
  return {{"fill"},
          {},
          [](const Sections& r) { return fill::options_from(r.at("fill"), r.at(kProcessSection)); },
          {
              {"fill.edge_mm", [](const O& o) { return ParamValue(o.target_edge); }},
              {"fill.chordal_error_mm", [](const O& o) { return ParamValue(o.max_chordal_error); }},
              {"fill.triangulation", [](const O& o) { return triangulation_name(o.method); }},
              {"process.step_over_mm", [](const O& o) { return ParamValue(o.target_edge); }},
          }};
}

OptionsTable<slice::DecompositionOptions> slice_table() {
  using O = slice::DecompositionOptions;
  OptionsTable<O> t{{"slice", "harmonic"},
          {"slice.planar_baseline"},  // whether main runs the planar decomposition as well
          [](const Sections& r) {
            return slice::options_from(r.at("slice"), r.at(kProcessSection), r.at("contours"), r.at("fill"),
                                       r.at("harmonic"));
          },
          {
              {"slice.max_rectifications", [](const O& o) { return integer(o.max_rectifications); }},
              {"slice.max_trimmed_share", [](const O& o) { return ParamValue(o.max_trimmed_share); }},
              {"slice.voxel_mm", [](const O& o) { return ParamValue(o.grid.voxel_size); }},
              {"slice.band_mm", [](const O& o) { return ParamValue(o.grid.band); }},
              {"slice.layers",
               [](const O& o) { return std::string(o.method == slice::LayerMethod::Volume ? "volume" : "surface"); }},
              {"slice.volume_voxel_mm", [](const O& o) { return ParamValue(o.volume.voxel); }},
              {"slice.volume_rise", [](const O& o) { return ParamValue(o.volume.rise); }},
              {"slice.thickness_queries", [](const O& o) { return std::string(o.grid.use_grid ? "grid" : "trees"); }},
              {"process.tau_min_mm", [](const O& o) { return ParamValue(o.tau_min); }},
              {"process.tau_min_mm", [](const O& o) { return ParamValue(o.grid.voxel_size / 2); }},
              {"process.tau_min_mm", [](const O& o) { return ParamValue(o.volume.voxel); }},
              {"process.tau_max_mm", [](const O& o) { return ParamValue(o.tau_max); }},
              {"process.step_over_mm", [](const O& o) { return ParamValue(o.bead_width); }},
              {"process.tau0_mm", [](const O& o) { return ParamValue(o.choice.target_thickness); }},
              {"process.tau0_mm", [](const O& o) { return ParamValue(o.grid.band / 4); }},
              {"contours.tolerance", [](const O& o) { return ParamValue(o.choice.tolerance); }},
              {"contours.max_iterations", [](const O& o) { return integer(o.choice.max_iterations); }},
              {"harmonic.outside_tolerance_mm", [](const O& o) { return ParamValue(o.outside_tolerance); }},
          }};
  // The layers Eq. 11 rebuilds are fill's: its bindings, read through DecompositionOptions::fill.
  for (const auto& b : fill_table().bindings)
    t.bindings.push_back({b.key, [get = b.get](const O& o) { return get(o.fill); }});
  return t;
}

OptionsTable<path::PathOptions> path_table() {
  using O = path::PathOptions;
  return {{"path"},
          {"path.head_clearance"},  // whether main gives the patches a HeadClearance
          [](const Sections& r) { return path::options_from(r.at("path"), r.at(kProcessSection), machine_of(r)); },
          {
              {"path.spacing_mm", [](const O& o) { return ParamValue(o.order.spacing); }},
              {"path.link_max_mm", [](const O& o) { return ParamValue(o.order.link_max); }},
              {"path.seam_shift_mm", [](const O& o) { return ParamValue(o.order.seam_shift); }},
              {"path.smoothing_points", [](const O& o) { return integer(o.smoothing_half_window); }},
              {"path.heat_time_factor", [](const O& o) { return ParamValue(o.geodesics.time_factor); }},
              // "none": the tilt machine.tilt_limits_deg reach, so the struct's 120° is checked too
              {"path.max_tilt_deg", [](const O& o) { return ParamValue(o.axis_cone.max_tilt / kDeg); }},
              {"path.axis_candidates", [](const O& o) { return integer(o.axis_candidates); }},
              {"path.clearance_relaxed_deg", [](const O& o) { return ParamValue(o.clearance_relaxed / kDeg); }},
              {"path.sweep_quiet_turn_deg", [](const O& o) { return ParamValue(o.sweep_quiet_turn / kDeg); }},
              {"path.thin_walls", [](const O& o) { return ParamValue(o.thin_walls); }},
              {"process.step_over_mm", [](const O& o) { return ParamValue(o.step_over); }},
              {"process.step_over_mm", [](const O& o) { return ParamValue(o.order.link_max / 2); }},
              {"process.step_over_mm", [](const O& o) { return ParamValue(o.order.seam_shift); }},
              {"process.tau_min_mm", [](const O& o) { return ParamValue(o.tau_min); }},
              {"process.tau_max_mm", [](const O& o) { return ParamValue(o.tau_max); }},
              {"process.filament_diameter_mm", [](const O& o) { return ParamValue(o.filament_diameter); }},
              // the HT cone's half-angle acos(1 / HT) (Eq. 1)
              {"process.ht_threshold", [](const O& o) { return ParamValue(1 / std::cos(o.axis_cone.max_off_support)); }},
          }};
}

post::MachineCodeOptions machine_code(const post::PostOptions& o) { return o.machine.value_or(post::MachineCodeOptions{}); }

OptionsTable<post::PostOptions> post_table() {
  using O = post::PostOptions;
  return {{"post"},
          {},
          [](const Sections& r) { return post::options_from(r.at("post"), r.at(kProcessSection), machine_of(r)); },
          {
              {"post.print_feed_mm_min", [](const O& o) { return ParamValue(o.travel.print_feed); }},
              {"post.travel_feed_mm_min", [](const O& o) { return ParamValue(o.travel_feed); }},
              {"post.travel_feed_mm_min", [](const O& o) { return ParamValue(machine_code(o).travel_feed); }},
              {"post.retract_mm", [](const O& o) { return ParamValue(o.travel.retract_mm); }},
              {"post.retract_feed_mm_min", [](const O& o) { return ParamValue(o.travel.retract_feed); }},
              {"post.lift_mm", [](const O& o) { return ParamValue(o.travel.lift_mm); }},
              {"post.max_lift_mm", [](const O& o) { return ParamValue(o.travel.max_lift_mm); }},
              {"post.clearance_mm", [](const O& o) { return ParamValue(o.travel.clearance_mm); }},
              {"post.travel_queries", [](const O& o) { return std::string(o.travel.use_grid ? "grid" : "trees"); }},
              {"post.travel_voxel_mm", [](const O& o) { return ParamValue(o.travel.voxel_mm); }},
              {"post.travel_search_mm", [](const O& o) { return ParamValue(o.travel.search.spacing_mm); }},
              {"post.travel_search_max_nodes",
               [](const O& o) { return integer(static_cast<std::int64_t>(o.travel.search.max_expanded)); }},
              {"post.nozzle_temp_c", [](const O& o) { return ParamValue(o.setup.nozzle_temperature_c); }},
              {"post.bed_temp_c", [](const O& o) { return ParamValue(o.setup.bed_temperature_c); }},
              {"post.fan_percent", [](const O& o) { return ParamValue(o.setup.fan_percent); }},
              {"post.home", [](const O& o) { return ParamValue(o.setup.home); }},
              {"post.prime_mm", [](const O& o) { return ParamValue(o.setup.prime_mm); }},
              {"post.tolerance_mm", [](const O& o) { return ParamValue(machine_code(o).tolerance); }},
              {"post.inverse_time", [](const O& o) { return ParamValue(machine_code(o).inverse_time); }},
              {"post.rotary_feed_deg_min", [](const O& o) { return ParamValue(machine_code(o).rotary_feed_deg_min); }},
              {"post.replay_check", [](const O& o) { return ParamValue(o.replay); }},
              {"process.step_over_mm", [](const O& o) { return ParamValue(o.travel.bead_width); }},
              {"machine.kinematics",
               [](const O& o) { return std::string(o.machine && o.kinematics == "bc" ? "auto" : o.kinematics); }},
              {"machine.tilt_limits_deg",
               [](const O& o) {
                 const auto m = machine_code(o).machine;
                 return std::vector<double>{m.tilt_min / kDeg, m.tilt_max / kDeg};
               }},
              {"machine.rotary_limits_deg",
               [](const O& o) {
                 const auto m = machine_code(o).machine;
                 return std::vector<double>{m.rotary_min / kDeg, m.rotary_max / kDeg};
               }},
              {"machine.linear_limits_mm",
               [](const O& o) { return limits(machine_code(o).machine.linear_min, machine_code(o).machine.linear_max); }},
              {"machine.tilt_center_mm", [](const O& o) { return list(machine_code(o).machine.tilt_center); }},
              {"machine.rotary_center_mm", [](const O& o) { return list(machine_code(o).machine.rotary_center); }},
              {"machine.tilt_direction", [](const O& o) { return integer(machine_code(o).machine.tilt_direction); }},
              {"machine.rotary_direction", [](const O& o) { return integer(machine_code(o).machine.rotary_direction); }},
              {"machine.rotary_letter", [](const O& o) { return machine_code(o).machine.letters.substr(4, 1); }},
              {"machine.singular_deg", [](const O& o) { return ParamValue(machine_code(o).machine.singular_angle / kDeg); }},
              {"machine.sweep_tolerance_mm", [](const O& o) { return ParamValue(o.travel.sweep_tolerance); }},
          }};
}

OptionsTable<verify::VerifyOptions> verify_table() {
  using O = verify::VerifyOptions;
  return {{"verify"},
          {"verify.accept"},  // whether main ends a failing plan with exit 3
          [](const Sections& r) { return verify::options_from(r.at("verify"), r.at(kProcessSection), machine_of(r)); },
          {
              {"verify.voxel_mm", [](const O& o) { return ParamValue(o.voxel); }},
              {"verify.sample_spacing_mm", [](const O& o) { return ParamValue(o.sampling.spacing); }},
              {"verify.reach_mm", [](const O& o) { return ParamValue(o.reach); }},
              {"verify.outside_tolerance_mm", [](const O& o) { return ParamValue(o.outside_tolerance); }},
              {"verify.support_tolerance_mm", [](const O& o) { return ParamValue(o.support_tolerance); }},
              {"verify.planar_baseline", [](const O& o) { return ParamValue(o.planar_layer > 0); }},
              {"verify.planar_cell_mm", [](const O& o) { return ParamValue(o.planar_cell); }},
              {"verify.max_voxels", [](const O& o) { return integer(static_cast<std::int64_t>(o.max_voxels)); }},
              {"verify.min_volume_ratio", [](const O& o) { return ParamValue(o.thresholds.min_volume_ratio); }},
              {"verify.max_volume_ratio", [](const O& o) { return ParamValue(o.thresholds.max_volume_ratio); }},
              {"verify.min_coverage", [](const O& o) { return ParamValue(o.thresholds.min_coverage); }},
              {"verify.max_outside", [](const O& o) { return ParamValue(o.thresholds.max_outside); }},
              {"verify.max_unsupported_ratio", [](const O& o) { return ParamValue(o.thresholds.max_unsupported_ratio); }},
              {"verify.unsupported_floor_mm2", [](const O& o) { return ParamValue(o.thresholds.unsupported_floor); }},
              {"verify.max_collisions",
               [](const O& o) { return integer(static_cast<std::int64_t>(o.thresholds.max_collisions)); }},
              {"process.step_over_mm", [](const O& o) { return ParamValue(o.sampling.bead_width); }},
              {"process.step_over_mm", [](const O& o) { return ParamValue(o.sampling.laying_mm); }},
              {"process.filament_diameter_mm", [](const O& o) { return ParamValue(o.sampling.filament_diameter); }},
              {"process.ht_threshold", [](const O& o) { return ParamValue(o.ht_threshold); }},
              {"process.tau0_mm", [](const O& o) { return ParamValue(o.planar_layer); }},
              {"machine.collision_tolerance_mm", [](const O& o) { return ParamValue(o.check.tolerance); }},
              {"machine.collision_resolution_mm", [](const O& o) { return ParamValue(o.check.resolution); }},
              {"machine.sweep_tolerance_mm", [](const O& o) { return ParamValue(o.sweep_tolerance); }},
              {"machine.nozzle_tip_radius_mm", [](const O& o) { return ParamValue(o.head.nozzle.tip_radius); }},
              {"machine.plate_radius_mm", [](const O& o) { return ParamValue(o.plate.radius); }},
          }};
}

}  // namespace

TEST(Defaults, DefaultTomlHoldsEverySpecKeyWithItsDefaultAndNothingElse) {
  const PipelineConfig file = load_pipeline({}, {});  // the built-in pipelines/default.toml
  std::set<std::string> known;
  for (const auto& s : all_sections()) known.insert(s.name);
  for (const auto& [section, values] : file.sections)
    EXPECT_TRUE(known.count(section)) << "default.toml has a section [" << section << "] that no stage reads";
  for (const auto& s : all_sections()) {
    const auto it = file.sections.find(s.name);
    ASSERT_NE(it, file.sections.end()) << "default.toml has no [" << s.name << "]";
    for (const auto& [key, raw] : it->second) {
      const auto spec = std::find_if(s.specs.begin(), s.specs.end(), [&](const ParamSpec& p) { return p.key == key; });
      EXPECT_NE(spec, s.specs.end()) << "default.toml: " << s.name << "." << key << " has no spec";
    }
    PipelineConfig known_keys = file;  // the keys with no spec reported above, the rest compared
    std::erase_if(known_keys.sections[s.name], [&](const auto& entry) {
      return std::none_of(s.specs.begin(), s.specs.end(), [&](const ParamSpec& p) { return p.key == entry.first; });
    });
    const Params resolved = resolve_params(known_keys, s.name, s.specs);  // also checks types and ranges
    for (const auto& spec : s.specs) {
      EXPECT_TRUE(it->second.count(spec.key)) << s.name << "." << spec.key << " is missing from default.toml";
      // Exact: the text the parameter hash is taken of (17 digits), not a rounded one.
      EXPECT_EQ(param_text(resolved.values().at(spec.key)), param_text(spec.default_value))
          << "default.toml: " << s.name << "." << spec.key << " differs from the spec's default";
    }
  }
}

TEST(Defaults, MachineStructFollowsTheSpecs) { check_table(machine_table()); }
TEST(Defaults, FieldOptionsFollowTheSpecs) { check_table(field_table()); }
TEST(Defaults, ContoursOptionsFollowTheSpecs) { check_table(contours_table()); }
TEST(Defaults, FillOptionsFollowTheSpecs) { check_table(fill_table()); }
TEST(Defaults, DecompositionOptionsFollowTheSpecs) { check_table(slice_table()); }
TEST(Defaults, PathOptionsFollowTheSpecs) { check_table(path_table()); }
TEST(Defaults, PostOptionsFollowTheSpecs) { check_table(post_table()); }
TEST(Defaults, VerifyOptionsFollowTheSpecs) { check_table(verify_table()); }

// Every [process] key reaches some stage's options, but nozzle_mm, which no stage reads (the
// bead width is step_over_mm); it stays a recorded figure of the plan (its header, the hash).
TEST(Defaults, EveryProcessKeyReachesAStage) {
  std::set<std::string> bound;
  const auto add = [&](const auto& table) {
    const auto keys = bound_keys(table);
    bound.insert(keys.begin(), keys.end());
  };
  add(field_table()), add(contours_table()), add(fill_table()), add(slice_table()), add(path_table()),
      add(post_table()), add(verify_table());
  for (const auto& s : process_param_specs())
    if (s.key != "nozzle_mm") EXPECT_TRUE(bound.count("process." + s.key)) << "process." << s.key << " reaches no stage";
}

// --help lists every section a stage reads, each key with the spec's default (exact: it reads
// back as the spec's number), its range and its unit.
TEST(Defaults, HelpShowsEveryKeyWithItsDefaultRangeAndUnit) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> stages = {
      {"field", {}},
      {"contours", {}},
      {"fill", {}},
      {"harmonic", {}},
      {"slice", {"contours", "fill", "harmonic"}},
      {"path", {machine::kMachineSection}},
      {"post", {machine::kMachineSection}},
      {"verify", {machine::kMachineSection}},
  };
  for (const auto& [stage, also] : stages) {
    const test::Run r = test::run_program("isolayer-" + stage, {"--help"});
    ASSERT_EQ(r.status, 0) << stage << ": " << r.err;
    std::vector<std::string> sections = {stage, kProcessSection};
    sections.insert(sections.end(), also.begin(), also.end());
    for (const auto& section : sections) {
      const auto start = r.out.find("\n[" + section + "] ");
      ASSERT_NE(start, std::string::npos) << "isolayer-" << stage << " --help has no [" << section << "]";
      const auto end = r.out.find("\n\n", start + 1);
      const std::string block = r.out.substr(start, end == std::string::npos ? std::string::npos : end - start);
      for (const auto& spec : specs_of(section)) {
        const std::string head = "\n  " + spec.key + " = ";
        const auto at = block.find(head);
        ASSERT_NE(at, std::string::npos) << "isolayer-" << stage << " --help: no line for " << section << "." << spec.key;
        const std::string line = block.substr(at + head.size(), block.find('\n', at + 1) - at - head.size());
        const std::string shown = line.substr(0, line.find("    "));
        EXPECT_EQ(shown, spec.default_text()) << section << "." << spec.key;
        if (const auto* d = std::get_if<double>(&spec.default_value))
          EXPECT_EQ(std::stod(shown), *d) << section << "." << spec.key << ": " << shown << " does not read back";
        EXPECT_NE(line.find(spec.range_text()), std::string::npos) << section << "." << spec.key << ": no range in " << line;
        if (!spec.unit.empty())
          EXPECT_NE(line.find(" " + spec.unit), std::string::npos) << section << "." << spec.key << ": no unit in " << line;
      }
    }
  }
}
