// two slanted legs that merge into one column above them (branches that merge)
$fn = 40;
hull() { translate([-14,0,0]) cylinder(r=4, h=1); translate([-3,0,20]) cylinder(r=4, h=1); }
hull() { translate([14,0,0]) cylinder(r=4, h=1); translate([3,0,20]) cylinder(r=4, h=1); }
translate([0,0,20]) cylinder(r=7, h=14);
