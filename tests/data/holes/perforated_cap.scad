// A perforated cap on a post: a 4 mm plate of radius 28 mm with four 8 mm through-holes,
// held 14 mm up by a 9 mm post. The curved layers that grow from the post into the cap
// cross the holes and bend down at its rim, so their projections are not simple.
difference() {
  union() { cylinder(r=4.5, h=14, $fn=32); translate([0, 0, 14]) cylinder(r=28, h=4, $fn=72); }
  for (a = [45:90:360]) rotate([0, 0, a]) translate([16, 0, 13]) cylinder(r=4, h=6, $fn=24);
}
