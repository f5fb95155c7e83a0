// A plate (or a far-field piece of a lap joint's plate) as a structured hexahedral mesh for the
// continuum model: length L along x from X0, width W along y, thickness T along z, element size h.
// Parameters (SI units) from the command line, for example
//   gmsh -3 -format msh2 -setnumber L 0.2 -setnumber W 0.04 -setnumber T 0.0064 -setnumber h 0.002 \
//        meshes/plate.geo -o plate.msh
// Boundary ids (physical surfaces, as fem/plate_mesh.h numbers them): 1 the end x = X0, 2 the end
// x = X0 + L; the other faces carry no tag, which deal.II reads as 0 (free surface). The volume is
// physical volume 1 (gmsh writes only elements of physical groups).
If (!Exists(L)) L = 0.200; EndIf
If (!Exists(W)) W = 0.040; EndIf
If (!Exists(T)) T = 0.0064; EndIf
If (!Exists(h)) h = 0.002; EndIf
If (!Exists(X0)) X0 = 0; EndIf
nx = Ceil(L / h - 1e-9);
ny = Ceil(W / h - 1e-9);
nz = Ceil(T / h - 1e-9);

Point(1) = {X0, 0, 0};
Point(2) = {X0 + L, 0, 0};
Point(3) = {X0 + L, W, 0};
Point(4) = {X0, W, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Curve {1, 3} = nx + 1;
Transfinite Curve {2, 4} = ny + 1;
Transfinite Surface {1};
Recombine Surface {1};
// out[0]: the top face, out[1]: the volume, out[2..5]: the faces swept by lines 1..4.
out[] = Extrude {0, 0, T} { Surface{1}; Layers{nz}; Recombine; };
Physical Surface(1) = {out[5]}; // swept by line 4: x = X0
Physical Surface(2) = {out[3]}; // swept by line 2: x = X0 + L
Physical Volume(1) = {out[1]};
