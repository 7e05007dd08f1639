// minimum_degree() in a build with SuiteSparse (MATERIALDEFORM_USE_CHOLMOD): its AMD, which
// also counts the factorization's operations (so the ordering choice need not analyze it).
#include "Ordering.h"

#include <amd.h>

namespace mdcore
{
namespace ordering
{
double minimum_degree(int n, const int* start, const int* adjacent, int* order)
{
  double control[AMD_CONTROL], info[AMD_INFO];
  amd_defaults(control);
  const int status = amd_order(n, start, adjacent, order, control, info);
  if (status == AMD_OK || status == AMD_OK_BUT_JUMBLED)
  {
    return info[AMD_NMULTSUBS_LDL];
  }
  return eigen_minimum_degree(n, start, adjacent, order);
}
} // namespace ordering
} // namespace mdcore
