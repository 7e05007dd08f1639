#include "Stiffness.h"

#include <cmath>

namespace mdcore
{
Eigen::Index first_invalid_stiffness(const Eigen::Ref<const Eigen::ArrayXd>& values)
{
  for (Eigen::Index i = 0; i < values.size(); ++i)
  {
    if (!(std::isfinite(values[i]) && values[i] > 0.0))
    {
      return i;
    }
  }
  return -1;
}

Eigen::VectorXd bending_from_face_edges(const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::MatrixX3d>& perFaceEdge)
{
  Eigen::VectorXd phi(duals.size());
  for (size_t e = 0; e < duals.size(); ++e)
  {
    const DualEdge& d = duals[e];
    phi[e] = 0.5 * (perFaceEdge(d.face[0], d.slot[0]) + perFaceEdge(d.face[1], d.slot[1]));
  }
  return phi;
}

Eigen::VectorXd bending_from_points(const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::VectorXd>& pointValues)
{
  Eigen::VectorXd phi(duals.size());
  for (size_t e = 0; e < duals.size(); ++e)
  {
    phi[e] = 0.5 * (pointValues[duals[e].point[0]] + pointValues[duals[e].point[1]]);
  }
  return phi;
}

Eigen::VectorXd bending_from_faces(const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::VectorXd>& faceValues)
{
  Eigen::VectorXd phi(duals.size());
  for (size_t e = 0; e < duals.size(); ++e)
  {
    phi[e] = 0.5 * (faceValues[duals[e].face[0]] + faceValues[duals[e].face[1]]);
  }
  return phi;
}

Eigen::VectorXd shear_from_points(const Faces& F, const Eigen::Ref<const Eigen::VectorXd>& pointValues)
{
  Eigen::VectorXd psi(F.rows());
  for (Eigen::Index f = 0; f < F.rows(); ++f)
  {
    psi[f] = (pointValues[F(f, 0)] + pointValues[F(f, 1)] + pointValues[F(f, 2)]) / 3.0;
  }
  return psi;
}

Eigen::MatrixX3d face_edges_from_bending(const std::vector<DualEdge>& duals,
  const Eigen::Ref<const Eigen::VectorXd>& bending,
  int numFaces)
{
  Eigen::MatrixX3d sum = Eigen::MatrixX3d::Zero(numFaces, 3);
  Eigen::MatrixX3d count = Eigen::MatrixX3d::Zero(numFaces, 3);
  for (size_t e = 0; e < duals.size(); ++e)
  {
    for (int s = 0; s < 2; ++s)
    {
      sum(duals[e].face[s], duals[e].slot[s]) += bending[e];
      count(duals[e].face[s], duals[e].slot[s]) += 1.0;
    }
  }
  return (count.array() > 0).select(sum.array() / count.array().max(1.0), 1.0).matrix();
}
} // namespace mdcore
