// A block with a 0.3 mm wide slot and a 0.6 mm wide slot, 15 mm deep; a round hole for CAD slivers.
difference() {
  translate([-15, -10, 0]) cube([30, 20, 20]);
  translate([-4, -11, 5]) cube([0.3, 22, 16]);
  translate([4, -11, 5]) cube([0.6, 22, 16]);
  translate([10, 0, -1]) cylinder(r = 2, h = 30, $fn = 64);
}
