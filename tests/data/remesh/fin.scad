// A block carrying a 0.8 mm thick, 20 mm tall fin with a rounded top.
union() {
  translate([-15, -10, 0]) cube([30, 20, 5]);
  translate([-12, -0.4, 4]) cube([24, 0.8, 16]);
  translate([-12, 0, 20]) rotate([0, 90, 0]) cylinder(r = 0.4, h = 24, $fn = 24);
}
