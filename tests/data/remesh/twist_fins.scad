// Three twisted fins 0.6 mm thick on a disk foot; their gaps close from 0.25 mm to 0.05 mm as they twist.
union() {
  cylinder(r = 14, h = 3, $fn = 64);
  for (i = [0:2]) translate([0, -0.85 * (i - 1), 2]) linear_extrude(height = 25, twist = 40, slices = 12) square([20, 0.6], center = true);
}
