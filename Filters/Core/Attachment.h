// Points carried rigidly by one face of the deformed surface: parts that float near the
// surface (eyes, teeth) and points whose faces all have zero area (README, "Real meshes").
#pragma once

#include "MeshTypes.h"

#include <vector>

namespace mdcore
{
/// The rest point q of `face` at `barycentric`, and the points that move with that face.
/// After a deformation each point x goes to q' + s R (x - q): q' is the same barycentric
/// point of the deformed face and s R the similarity of the face's deformation
/// (face_similarity).
struct Attachment
{
  int face = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d(1.0, 0.0, 0.0);
  std::vector<int> points;
};

/// #F flags: 1 for the faces of positive area (area > 1e-14 diagonal^2, the diagonal of the
/// bounding box of the faces' points), 0 for the degenerate ones.
std::vector<char> positive_area_faces(const Points& rest, const Faces& faces);

/// Barycentric coordinates (summing to 1, each >= 0) of the point of the triangle (a, b, c)
/// closest to x. A triangle of zero area gives the closest point of its longest edge.
Eigen::Vector3d closest_point_barycentric(const Eigen::Vector3d& x,
  const Eigen::Vector3d& a,
  const Eigen::Vector3d& b,
  const Eigen::Vector3d& c);

/// s R for the triangle (rest a, b, c) -> (deformed a', b', c'): R is the rotation of the polar
/// decomposition of the affine map that takes the rest edges b - a, c - a and the normal to the
/// deformed ones, s = |det|^(1/3). Normals are scaled to length sqrt(2 area) so that a
/// similarity of the triangle gives exactly itself. rest must have positive area.
Eigen::Matrix3d face_similarity(const Eigen::Matrix3d& rest, const Eigen::Matrix3d& deformed);

/// Attachments of `points` (each on faces of zero area only) to faces of positive area around
/// them, found breadth-first: a point next to a usable face (one sharing a face of
/// `walkable` with it) takes the usable face closest to it; a point further out takes the
/// closest of the faces its nearer neighbours took. One attachment per point, at its closest
/// point of its face. Points with no usable face in their component are listed in `unplaced`.
/// usable, walkable: #F flags (usable faces must have positive area).
std::vector<Attachment> attach_to_nearest_faces(const Points& rest,
  const Faces& faces,
  const std::vector<char>& usable,
  const std::vector<char>& walkable,
  const std::vector<int>& points,
  std::vector<int>& unplaced);

/// Moves every attachment's points in `positions` (#V by 3, its faces' points already
/// deformed) by the rule above, from their rest positions.
void carry_points(const Points& rest,
  const Faces& faces,
  const std::vector<Attachment>& attachments,
  Points& positions);
} // namespace mdcore
