// a trunk that splits into three branches leaning 55 degrees out (a multi-branch part)
$fn = 28;
module branch(az) {
  rotate([0, 0, az]) translate([0, 0, 18]) rotate([0, 55, 0])
    hull() { sphere(d = 8); translate([0, 0, 22]) sphere(d = 8); }
}
union() {
  hull() { cylinder(d = 12, h = 1); translate([0, 0, 18]) sphere(d = 13); }
  for (az = [30, 150, 270]) branch(az);
}
