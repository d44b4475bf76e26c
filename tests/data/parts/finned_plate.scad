// a base plate with three thin fins standing on it (thin walls)
cube([40, 24, 3]);
for (x = [6, 18, 30]) translate([x, 2, 3]) cube([1.6, 20, 14]);
