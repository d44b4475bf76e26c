// Thin features on a 40 x 30 x 3 mm base (issue 16's volume layers on thin parts): walls
// 0.8, 1.2 and 2 mm thick and 12 mm tall along x, a 1 mm fin leaning 30 degrees, and a
// 1 mm thin cap 8 mm across on a 3 mm post.
union() {
  translate([-20, -15, 0]) cube([40, 30, 3]);
  translate([-15, -12.4, 2]) cube([30, 0.8, 13]);
  translate([-15, -8.6, 2]) cube([30, 1.2, 13]);
  translate([-15, -5, 2]) cube([30, 2, 13]);
  translate([-15, 2, 2.5]) rotate([-30, 0, 0]) cube([14, 1, 12]);
  translate([10, 8, 2]) cylinder(r = 1.5, h = 10, $fn = 24);
  translate([10, 8, 11]) cylinder(r = 4, h = 1, $fn = 48);
}
