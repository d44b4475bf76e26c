// A cup with a 1 mm wall and a 1 mm floor: long thin wall triangles, two sheets 1 mm apart.
difference() { cylinder(r = 15, h = 30, $fn = 96); translate([0, 0, 1]) cylinder(r = 14, h = 30, $fn = 96); }
