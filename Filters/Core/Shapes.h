// Generated test and demo shapes (closed or open triangle meshes, outward orientation).
#pragma once

#include "MeshTypes.h"

namespace mdcore
{
struct TriangleMesh
{
  Points V; ///< #V by 3
  Faces F;  ///< #F by 3
};

/// Closed box surface [0,lx]x[0,ly]x[0,lz] with nx, ny, nz cells along each side; every
/// lattice quad split into two triangles. Faces: 4 (nx ny + ny nz + nz nx).
TriangleMesh make_box(double lx, double ly, double lz, int nx, int ny, int nz);

/// Tube along +x from x = 0 to x = length with nAround points per ring and nAlong segments;
/// ring i has radius radius[i] (nAlong + 1 values). capped: close both ends with fans around
/// a centre point. Faces: 2 nAround nAlong (+ 2 nAround with caps).
TriangleMesh make_tube(double length, const Eigen::VectorXd& radius, int nAround, int nAlong, bool capped);

/// Torus in the xy plane, major radius R, minor radius r. Faces: 2 nu nv.
TriangleMesh make_torus(double R, double r, int nu, int nv);

/// Flat grid [0,lx]x[0,ly] at z = 0 with nx by ny cells. Faces: 2 nx ny.
TriangleMesh make_grid(double lx, double ly, int nx, int ny);
} // namespace mdcore
