// a ring standing upright on a flat cut of its rim (genus one)
$fn = 36;
difference() {
  translate([0, 0, 21]) rotate([90, 0, 0]) rotate_extrude() translate([18, 0]) circle(r = 4);
  translate([-50, -50, -100]) cube([100, 100, 100]);
}
