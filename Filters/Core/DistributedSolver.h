// MUMPS under MPI behind the solver seam (SparseSPDSolver::Backend::Mumps): the matrix and the
// right-hand sides are centralized on rank 0, which runs the serial code; MUMPS spreads the
// analysis' work, the factors and the solves' work over every rank of the communicator.
//
// Rank 0 drives: while a DistributedSession lives there, every default-constructed
// SparseSPDSolver is a MUMPS one, and each of its MUMPS calls is announced to the other ranks
// (one MPI_Bcast of an op code: create (double or single precision, see
// SparseSPDSolver::allowSinglePrecision), analyze, factorize, solve, destroy, end) before rank 0
// makes it. The other ranks sit in distributed_serve() and make the same call on their instance,
// so every rank enters every MUMPS call in the same order; the session's end (destructor, on
// every path) sends `end`, which returns them from distributed_serve().
//
// A factorization outlives the session (the filter's cache): the instances stay on every rank
// until rank 0's solver is destroyed; one destroyed outside a session is ended at the start of
// the next. MUMPS calls are not thread-safe on one instance, and the op codes must reach the
// other ranks in one order: such a solver reports concurrentSolves() false and its callers
// (MaterialDeformer, blend_weights) then use it from one thread.
#pragma once

#include "SparseSPDSolver.h"

namespace mdcore
{
/// True if this build has the MUMPS backend (CMake option MATERIALDEFORM_MUMPS).
bool distributed_solver_available();

/// Rank 0 of a distributed solve (see the file comment). comm: the address of an MPI_Comm
/// (vtkMPICommunicatorOpaqueComm::GetHandle()) shared by every rank; they must be in
/// distributed_serve() on it for the session's lifetime. Sessions do not nest.
class DistributedSession
{
public:
  explicit DistributedSession(void* comm);
  ~DistributedSession();
  DistributedSession(const DistributedSession&) = delete;
  DistributedSession& operator=(const DistributedSession&) = delete;

private:
  SparseSPDSolver::Backend Previous;
};

/// Every rank but 0: makes rank 0's MUMPS calls, in its order, until its session ends.
void distributed_serve(void* comm);

/// Instances of MUMPS alive on this rank (tests: nothing leaks across re-preparations).
int distributed_instances();
} // namespace mdcore
