// Dual graph of a triangle mesh: pairs of faces that share a mesh edge.
#pragma once

#include "MeshTypes.h"

namespace mdcore
{
/// One dual edge: faces face[0] < face[1] share the mesh edge (point[0], point[1]).
/// slot[s] is the local edge index c in face[s], i.e. the edge (v_c, v_(c+1) mod 3).
struct DualEdge
{
  int face[2];
  int slot[2];
  int point[2];
};

/// Builds every dual edge of F. A non-manifold edge with f > 2 faces yields all f(f-1)/2
/// pairs; boundary edges yield none. Order: by the mesh edge's smaller point id, then the
/// larger, then by face pair. O(#F) time.
/// Inputs: F #F by 3 triangles, numPoints = #V (every index must be in [0, numPoints)).
std::vector<DualEdge> dual_edges(const Faces& F, int numPoints);

/// #numPoints flags: 1 for the points of an open edge, one shared by an odd number of faces of F
/// (a boundary edge, or a non-manifold edge of 3, 5, ... faces: the boundary of the faces' sum
/// modulo 2), and for the corners of faces with a repeated corner; 0 for the rest (points in no
/// face included). The weld's tolerance pass looks only at these points: the two sides of a
/// seam that did not join exactly are open there. Exact on surfaces whose points have at most
/// two open edges each; beyond that, hashed (a miss needs a 64-bit collision). Inputs as
/// dual_edges. O(#F) time, one word per point.
std::vector<char> open_edge_points(const Faces& F, int numPoints);

/// For each face, how many dual edges it takes part in across each of its 3 edge slots
/// (#F by 3); 0 marks a boundary slot.
Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> dual_edge_count_per_slot(const std::vector<DualEdge>& duals,
  int numFaces);
} // namespace mdcore
