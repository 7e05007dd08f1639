// minimum_degree() in a build without SuiteSparse (MATERIALDEFORM_USE_CHOLMOD off): Eigen's.
#include "Ordering.h"

namespace mdcore
{
namespace ordering
{
double minimum_degree(int n, const int* start, const int* adjacent, int* order)
{
  return eigen_minimum_degree(n, start, adjacent, order);
}
} // namespace ordering
} // namespace mdcore
