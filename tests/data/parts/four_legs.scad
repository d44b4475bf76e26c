// four legs under a body
$fn = 48;
for (x=[-20,20]) for (y=[-10,10]) translate([x,y,0]) cylinder(r=3, h=25);
translate([-26,-15,24]) cube([52,30,12]);
