// a plate standing on a foot with four round through-holes (plate with holes)
$fn = 32;
cube([40, 16, 3]);
difference() {
  translate([0, 6, 3]) cube([40, 4, 30]);
  for (x = [10, 30]) for (z = [12, 24]) translate([x, 0, z]) rotate([-90, 0, 0]) cylinder(r = 4, h = 20);
}
