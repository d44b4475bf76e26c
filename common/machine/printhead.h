#pragma once
// The printhead as a union of simple solids in the tool frame, and the one check of it at a
// nozzle pose that the path stage's axis choice and the verifier's collision count share
// (issue 15; the paper's first named limitation, Section 5, Fig. 28(a): local interference).
//
// Tool frame: the nozzle tip at the origin, +z up the nozzle axis (from the tip into the head).
// The solids: the nozzle cone (a frustum from the tip), the heater block (a box, offset from the
// axis as on an E3D V6-like hotend) and the heat sink or carriage (a cylinder).
//
// Two checks, by what is known of the head's turn about its own axis:
//  - oriented (a pose with its tool frame's x axis, HeadPose::x): the real solids, the block
//    as a box and the carriage as a cylinder about its own axis. On a tilting-rotary table the
//    turn is the table's rotary solution (kinematics.h: its branch, its continuity, the
//    singular hold), which the path stage, post's travels and the verifier all take from the
//    one function post writes the machine file with.
//  - swept (no x axis): each solid replaced by the smallest solid of revolution about the
//    axis holding it (the block by the cylinder through its farthest corner). Used only where
//    no machine orientation exists: machine.kinematics = none, and the path stage's axes
//    within machine.singular_deg of vertical, where the held rotary angle depends on the
//    strokes before. It holds the oriented head in every turn, so it is never less safe.
//
// The check covers the solids by pieces (cylindrical sectors in the frame of a solid's axis:
// heights, radii, angles; sub-boxes of the block), each inside a bounding ball about its centre, and with the ball
// inscribed in its solid about that centre (the inscribed-sphere decomposition, refined where
// needed): a piece whose bounding ball touches nothing is clear; one whose inscribed ball
// touches something is a hit; otherwise it is split in two along its longest extent, down to
// pieces of `resolution`. Every solid is first eroded by `tolerance` (a contact closer than it
// is not a collision). Hence, per solid:
//  - "clear" is exact: nothing lies deeper than `tolerance` inside any solid;
//  - "hit" means something lies within `resolution` of the eroded solid, i.e. deeper than
//    tolerance - resolution inside the solid: no collision deeper than `tolerance` is missed.
// Obstacles that are points (the verifier's voxel centres) are tested against the eroded
// solids exactly instead (HeadChecker::at).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace isolayer::machine {

// The nozzle: a frustum from the tip up the axis.
struct NozzleCone {
  double tip_radius = 0.5;                 // mm, at the tip
  double half_angle = 0.5235987755982988;  // rad (30°)
  double length = 10;                      // mm along the axis
};

// A box, axis-aligned in the tool frame.
struct HeaterBlock {
  Eigen::Vector3d size{20, 12, 10};   // mm: x, y, z edges
  Eigen::Vector3d centre{4, 0, 15};   // mm: its centre, tool frame (4 mm off the axis: the heater cartridge side)
};

// A cylinder parallel to the axis.
struct Carriage {
  double radius = 11.5;                     // mm
  double bottom = 21, top = 47;             // mm along the axis
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // mm, its axis from the nozzle axis (x, y)
};

struct Printhead {
  NozzleCone nozzle;
  std::optional<HeaterBlock> block = HeaterBlock{};
  std::optional<Carriage> carriage = Carriage{};
};

// One solid of revolution about the axis: radius r0 at height z0 to r1 at z1 (a cylinder
// where they are equal).
struct Frustum {
  double z0 = 0, z1 = 0, r0 = 0, r1 = 0;
  double radius(double z) const { return r0 + (z - z0) * (r1 - r0) / (z1 - z0); }
};

// The head swept about its axis (see above), one frustum per solid, nozzle first.
// @throw std::invalid_argument for a solid without volume (a non-positive length, radius or
//        edge), a half-angle outside [0°, 90°) or a carriage whose top is not above its bottom
std::vector<Frustum> swept_envelope(const Printhead& head);

// The largest distance of a point of the envelope from the tip, mm: a turn of the axis by δ
// about the tip moves no point of the head farther than reach · δ.
double reach(const std::vector<Frustum>& envelope);

enum class HeadHit : std::uint8_t { none = 0, material = 1, plate = 2 };

// What the head may meet: asked whether anything lies within `radius` of `centre` (mm, part
// frame), it says what (none, material or the plate). Implementations: printed surfaces (path),
// printed voxels (verify), both with the plate.
class Obstacles {
 public:
  virtual ~Obstacles() = default;
  virtual HeadHit within(const Eigen::Vector3d& centre, double radius) const = 0;
};

struct HeadCheckOptions {
  double tolerance = 0.25;   // mm every solid is eroded by: closer contact is not a collision
  double resolution = 0.1;   // mm: the bounding radius of the smallest piece tested
  // A pose whose pieces keep touching up to this many is a hit without going on (a surface
  // grazing the head over a large area); it is never taken as clear.
  int max_pieces = 1024;
};

struct HeadPose {
  HeadPose() = default;
  HeadPose(const Eigen::Vector3d& tip, const Eigen::Vector3d& axis, const std::optional<Eigen::Vector3d>& x = std::nullopt)
      : tip(tip), axis(axis), x(x) {}
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();   // mm, part frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(); // unit, from the tip up the nozzle
  // The tool frame's x axis in the part frame (unit, normal to `axis`): the head's turn about
  // its axis (kinematics.h gives it). nullopt: unknown, the head is checked swept about its axis.
  std::optional<Eigen::Vector3d> x;
};

// The pose a fraction s of the way from `a` to `b` where the head's turn is unknown: the tip
// linearly, the axis along the great circle; x is dropped (the swept check). Where the
// machine's joints are known, kinematics.h's table_between interpolates as the controller does.
HeadPose interpolate(const HeadPose& a, const HeadPose& b, double s);

// The eroded envelope and the check of it at a pose. Thread-safe (no state changes after
// construction).
class HeadChecker {
 public:
  // @throw std::invalid_argument as swept_envelope, and where resolution is not positive or the
  //        tolerance negative or so large that nothing of the head is left
  HeadChecker(const Printhead& head, const HeadCheckOptions& options);

  // Whether the head at `pose` stays clear of `obstacles` (see the header comment); where not,
  // what the deciding piece met.
  // @param queries if given, incremented by the number of obstacle queries made
  HeadHit check(const HeadPose& pose, const Obstacles& obstacles, std::size_t* queries = nullptr) const;

  // The number of equal steps to check a move from `a` to `b` by, so that no collision deeper
  // than tolerance + sweep_tolerance at a pose between two checked ones is missed: between
  // consecutive checked poses no point of the head moves farther than
  // |Δtip| / n + reach · turn / n <= 2 · sweep_tolerance (a turn by δ about the tip moves a
  // point at distance ρ, the block's farthest corner included, by at most ρ·δ), so material
  // deeper than tolerance + sweep_tolerance at an intermediate pose lies deeper than tolerance
  // at the nearer checked pose, where it is found. At least 1 (both ends are checked).
  // @param sweep_tolerance mm, positive
  // @param turn rad, a bound on the angle the head turns through over the move, the parameter
  //        stepping evenly: the axes' angle for interpolate() (a great circle), table_turn()
  //        for the table's joints moving linearly (table_between); default the axes' angle
  int sweep_steps(const HeadPose& a, const HeadPose& b, double sweep_tolerance,
                  std::optional<double> turn = std::nullopt) const;

  // The eroded head at a pose as a point set, for obstacles that are points (the verifier's
  // voxel centres): exact containment, and a conservative test for a ball. Oriented where the
  // pose has its x axis, else swept.
  class Posed {
   public:
    // Whether `p` lies in an eroded solid (deeper than the tolerance in the head).
    bool contains(const Eigen::Vector3d& p) const;
    // False only where no point within `radius` of `c` is in an eroded solid.
    bool may_touch(const Eigen::Vector3d& c, double radius) const;

   private:
    friend class HeadChecker;
    const HeadChecker* checker_ = nullptr;
    HeadPose pose_;
  };
  Posed at(const HeadPose& pose) const;

  // How far the head (not eroded) reaches below its tip with unit `axis`, mm (0 when it stays
  // above it): where a route over everything must pass its tip.
  double drop(const Eigen::Vector3d& axis) const;

  const std::vector<Frustum>& envelope() const { return envelope_; }  // not eroded
  double reach() const { return reach_; }
  const HeadCheckOptions& options() const { return options_; }

 private:
  // An eroded solid: a frustum about an axis parallel to the nozzle's, `offset` from it in the
  // tool frame (x, y), or a box [lo, hi] in the tool frame.
  struct Solid {
    Frustum eroded;
    double cos_slant = 1;  // the cosine of the side's angle to the axis
    double slab = 1;       // height of the first pieces
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    bool box = false;
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  };
  const std::vector<Solid>& solids(const HeadPose& pose) const { return pose.x ? oriented_ : swept_; }
  std::vector<Frustum> envelope_;
  std::vector<Solid> swept_, oriented_;
  HeadCheckOptions options_;
  double reach_ = 0;
};

}  // namespace isolayer::machine
