// The two plates of a lap joint for the continuum model, each with the particle patches cut out:
// hexahedra, a quadrilateral mesh of each plate's plan (a rectangle less the patches' discs, which
// may cross its edges) extruded through the thickness in `nz` layers. The plates touch at z1_1 =
// z0_2 but share no node (two volumes, not fused): whatever passes between them is the particles'.
// fem::make_lap_joint_plates_mesh runs it; by hand, for example
//   gmsh -3 -format msh2 -setnumber x0_1 0 -setnumber x1_1 0.3 -setnumber x0_2 0.21 \
//        -setnumber x1_2 0.51 -setnumber z0_1 0 -setnumber z1_1 0.0064 -setnumber z0_2 0.0064 \
//        -setnumber z1_2 0.0128 -setnumber y0 0 -setnumber y1 0.08 -setnumber nz 2 \
//        -setnumber n_holes 1 -setnumber hx_1 0.255 -setnumber hy_1 0.04 -setnumber r 0.014 \
//        -setnumber h 0.0026 -setnumber H 0.016 -setnumber band 0.005 -setnumber grow 0.03 \
//        meshes/lap_joint_plates.geo -o plates.msh
// Parameters (SI units): plate p = 1 (lower), 2 (upper) spans x0_p..x1_p, y0..y1, z0_p..z1_p; the
// holes (the patches' particle-only discs) are centred at (hx_i, hy_i), i = 1..n_holes, radius r;
// the cells are h long within `band` of a hole's wall (the overlap) and grow to H over `grow`;
// full_quad as below.
// Physical volumes 1 and 2: the plates. Physical surfaces (fem/plate_mesh.h's PlateBoundary): 1 the
// lower plate's end x = x0_1, 2 the upper plate's end x = x1_2, 4 the holes' walls (the interface
// with the particles); the other faces carry no tag (0, free surface).
SetFactory("OpenCASCADE");
// Frontal-Delaunay triangles recombined into quadrilaterals by Blossom: all quadrilaterals on
// these plans as a rule, so the extrusion gives hexahedra only. Where it leaves a triangle,
// full_quad = 1 takes Blossom's full-quad variant (it meshes at twice the size and splits every
// cell into quadrilaterals), which always succeeds but leaves edges of a fifth of the size, and so
// a far smaller stable step; fem::make_lap_joint_plates_mesh falls back on it. (gmsh 4.8's
// Frontal-Delaunay for quads crashes on these plans.)
If (!Exists(full_quad)) full_quad = 0; EndIf
Mesh.RecombineAll = 1;
Mesh.Algorithm = 6;
Mesh.RecombinationAlgorithm = (full_quad ? 3 : 1);
Mesh.MeshSizeExtendFromBoundary = 0;
Mesh.MeshSizeFromPoints = 0;
Mesh.MeshSizeFromCurvature = 0;
e = 1e-6; // m, the tolerance of the bounding boxes that find faces
walls[] = {};
For p In {1:2}
  s = news;
  Rectangle(s) = {x0~{p}, y0, z0~{p}, x1~{p} - x0~{p}, y1 - y0};
  tools[] = {};
  For i In {1:n_holes}
    d = news;
    Disk(d) = {hx~{i}, hy~{i}, z0~{p}, r};
    tools[] += {d};
  EndFor
  If (n_holes > 0)
    cut[] = BooleanDifference{ Surface{s}; Delete; }{ Surface{tools[]}; Delete; };
  Else
    cut[] = {s};
  EndIf
  Extrude {0, 0, z1~{p} - z0~{p}} { Surface{cut[]}; Layers{nz}; Recombine; }
  vol~{p}[] = Volume In BoundingBox{x0~{p} - e, y0 - e, z0~{p} - e, x1~{p} + e, y1 + e, z1~{p} + e};
  faces[] = Abs(Boundary{ Volume{vol~{p}[]}; });
  outer[] = Surface In BoundingBox{x0~{p} - e, y0 - e, z0~{p} - e, x0~{p} + e, y1 + e, z1~{p} + e};
  outer[] += Surface In BoundingBox{x1~{p} - e, y0 - e, z0~{p} - e, x1~{p} + e, y1 + e, z1~{p} + e};
  outer[] += Surface In BoundingBox{x0~{p} - e, y0 - e, z0~{p} - e, x1~{p} + e, y0 + e, z1~{p} + e};
  outer[] += Surface In BoundingBox{x0~{p} - e, y1 - e, z0~{p} - e, x1~{p} + e, y1 + e, z1~{p} + e};
  outer[] += Surface In BoundingBox{x0~{p} - e, y0 - e, z0~{p} - e, x1~{p} + e, y1 + e, z0~{p} + e};
  outer[] += Surface In BoundingBox{x0~{p} - e, y0 - e, z1~{p} - e, x1~{p} + e, y1 + e, z1~{p} + e};
  faces[] -= outer[];
  walls[] += faces[];
EndFor
// The cells' size: h within band of a hole's wall, growing to H beyond.
pts[] = {};
For i In {1:n_holes}
  q = newp;
  Point(q) = {hx~{i}, hy~{i}, z0_1};
  pts[] += {q};
EndFor
Field[1] = Distance;
Field[1].PointsList = {pts[]};
Field[2] = Threshold;
Field[2].InField = 1;
Field[2].SizeMin = h;
Field[2].SizeMax = H;
Field[2].DistMin = r + band;
Field[2].DistMax = r + band + grow;
Background Field = 2;
Physical Volume(1) = {vol_1[]};
Physical Volume(2) = {vol_2[]};
Physical Surface(1) = Surface In BoundingBox{x0_1 - e, y0 - e, z0_1 - e, x0_1 + e, y1 + e, z1_1 + e};
Physical Surface(2) = Surface In BoundingBox{x1_2 - e, y0 - e, z0_2 - e, x1_2 + e, y1 + e, z1_2 + e};
Physical Surface(4) = {walls[]};
