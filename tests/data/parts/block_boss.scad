// wide flat block with a boss: the CAD part with a large flat base
$fn = 64;
translate([-30,-20,0]) cube([60,40,6]);
translate([10,0,0]) cylinder(r=7, h=26);
