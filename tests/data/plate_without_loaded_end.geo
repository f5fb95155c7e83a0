// A box whose x = L end carries no physical tag: the continuum run must refuse it (boundary 2).
Point(1) = {0, 0, 0};
Point(2) = {0.2, 0, 0};
Point(3) = {0.2, 0.04, 0};
Point(4) = {0, 0.04, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve {1, 3} = 11;
Transfinite Curve {2, 4} = 3;
Transfinite Surface {1};
Recombine Surface {1};
out[] = Extrude {0, 0, 0.0064} { Surface{1}; Layers{2}; Recombine; };
Physical Surface(1) = {out[5]};
Physical Volume(1) = {out[1]};
