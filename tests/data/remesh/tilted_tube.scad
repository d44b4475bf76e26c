// A tilted tube with a 1.2 mm wall: cut flat by field.cut_base_z through the thin wall.
rotate([25, 0, 0]) difference() { cylinder(r = 8, h = 40, $fn = 80, center = true); cylinder(r = 6.8, h = 41, $fn = 80, center = true); }
