// genus-one arm: an arch standing on two feet (two base loops)
$fn = 64;
difference() {
  translate([-25,-5,0]) cube([50,10,40]);
  translate([0,0,0]) rotate([90,0,0]) cylinder(r=17, h=30, center=true);
}
