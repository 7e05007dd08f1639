// The MUMPS backend and its protocol (DistributedSolver.h). Without MATERIALDEFORM_MUMPS only
// the stubs at the end are built: no session changes anything and nothing is served.
#include "DistributedSolver.h"

#include "Messages.h"
#include "Ordering.h"
#include "SolverBackend.h"

#ifdef MDCORE_HAVE_MUMPS
#include <dmumps_c.h>
#include <mpi.h>

#include <limits>
#include <map>
#include <memory>
#include <vector>

namespace mdcore
{
namespace
{
enum Op : int
{
  OpEnd,
  OpCreate,
  OpAnalyze,
  OpFactorize,
  OpSolve,
  OpDestroy
};

// MUMPS's JOB values.
constexpr int JobInit = -1, JobFinish = -2, JobAnalyze = 1, JobFactorize = 2, JobSolve = 3;

/// One MUMPS instance on this rank. On rank 0 it also holds, during a call, the centralized
/// matrix (MUMPS reads the coordinates at analysis and again, with the values, at
/// factorization; not at a solve).
struct Instance
{
  DMUMPS_STRUC_C id{};
  MPI_Comm comm = MPI_COMM_NULL;
  std::vector<MUMPS_INT> irn, jcn;
  std::vector<double> a;
};

/// Rank 0: the lower triangle of A as MUMPS's 1-based coordinates into `in` (with the values
/// if `values`), sized exactly.
void set_matrix(Instance& in, const SparseMatrix& A, bool values)
{
  size_t count = 0;
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
  {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
    {
      count += it.row() >= j ? 1 : 0;
    }
  }
  in.irn.resize(count);
  in.jcn.resize(count);
  // A lower-triangular, compressed A's values are already in MUMPS's order: no copy.
  const bool lowerOnly = A.isCompressed() && static_cast<Eigen::Index>(count) == A.nonZeros();
  in.a.resize(values && !lowerOnly ? count : 0);
  size_t p = 0;
  for (Eigen::Index j = 0; j < A.outerSize(); ++j)
  {
    for (SparseMatrix::InnerIterator it(A, j); it; ++it)
    {
      if (it.row() >= j)
      {
        in.irn[p] = static_cast<MUMPS_INT>(it.row() + 1);
        in.jcn[p] = static_cast<MUMPS_INT>(j + 1);
        if (values && !lowerOnly)
        {
          in.a[p] = it.value();
        }
        ++p;
      }
    }
  }
  in.id.n = static_cast<MUMPS_INT>(A.rows());
  in.id.nnz = static_cast<MUMPS_INT8>(count);
  in.id.irn = in.irn.data();
  in.id.jcn = in.jcn.data();
  in.id.a = !values ? nullptr : lowerOnly ? const_cast<double*>(A.valuePtr()) : in.a.data();
}

/// Rank 0: frees what `set_matrix` took, once MUMPS has read it.
void release_matrix(Instance& in)
{
  for (auto* v : { &in.irn, &in.jcn })
  {
    std::vector<MUMPS_INT>().swap(*v);
  }
  std::vector<double>().swap(in.a);
  in.id.irn = in.id.jcn = in.id.perm_in = nullptr;
  in.id.a = nullptr;
}

std::map<int, std::unique_ptr<Instance>> Instances;
MPI_Comm SessionComm = MPI_COMM_NULL;
bool InSession = false;
int NextKey = 1;
std::vector<int> PendingDestroy; ///< rank 0: solvers destroyed outside a session

void run(Instance& in, int job)
{
  in.id.job = job;
  dmumps_c(&in.id);
}

/// Collective over base: a MUMPS instance on its own duplicate of base (SPD, the host works).
void create_instance(MPI_Comm base, int key)
{
  auto in = std::make_unique<Instance>();
  MPI_Comm_dup(base, &in->comm);
  in->id.comm_fortran = static_cast<MUMPS_INT>(MPI_Comm_c2f(in->comm));
  // PAR = 0: rank 0 (the host) analyses, distributes the matrix and centralizes the right-hand
  // sides, but keeps no factor: it already holds the gathered mesh and the problem. Measured at
  // 1M faces on 2 ranks: the largest rank's peak 1,104 MB with PAR = 0, 1,427 MB (rank 0) with
  // PAR = 1 (README, Distributed solve).
  in->id.par = 0;
  in->id.sym = 1;
  run(*in, JobInit);
  // Silent (errors become messages, see mumps_error); assembled, centralized matrix; dense,
  // centralized right-hand sides and solutions.
  in->id.icntl[0] = -1;
  in->id.icntl[1] = -1;
  in->id.icntl[2] = -1;
  in->id.icntl[3] = 0;
  in->id.icntl[4] = 0;
  in->id.icntl[6] = 1; // the pivot order given in PERM_IN
  in->id.icntl[17] = 0;
  in->id.icntl[27] = 1; // sequential analysis (PERM_IN needs it)
  in->id.icntl[19] = 0;
  in->id.icntl[20] = 0;
  Instances[key] = std::move(in);
}

void destroy_instance(int key)
{
  auto it = Instances.find(key);
  if (it == Instances.end())
  {
    return;
  }
  run(*it->second, JobFinish);
  MPI_Comm_free(&it->second->comm);
  Instances.erase(it);
}

/// Rank 0: tells the other ranks the next call.
void announce(int op, int key, int nrhs)
{
  int message[3] = { op, key, nrhs };
  MPI_Bcast(message, 3, MPI_INT, 0, SessionComm);
}

/// INFOG(1) < 0 as one sentence; empty if the call succeeded.
std::string mumps_error(const Instance& in, const char* step)
{
  const int code = in.id.infog[0], detail = in.id.infog[1];
  if (code >= 0)
  {
    return {};
  }
  std::string why;
  switch (code)
  {
    case -10:
      why = "the matrix is numerically singular (not positive definite)";
      break;
    case -13:
      why = cat("a memory allocation of ", detail, detail < 0 ? " MB" : " entries", " failed (out of memory)");
      break;
    case -8:
    case -9:
    case -14:
    case -15:
    case -19:
      why = "its workspace was too small or exceeded the memory limit";
      break;
    default:
      why = "it failed";
  }
  return cat("distributed solver (MUMPS) ", step, ": ", why, " (INFOG(1) = ", code, ", INFOG(2) = ", detail, ")");
}

/// SparseSPDSolver::Backend::Mumps on rank 0 (see DistributedSolver.h).
class MumpsBackend final : public SolverBackend
{
public:
  ~MumpsBackend() override
  {
    if (this->Key == 0)
    {
      return;
    }
    if (InSession)
    {
      announce(OpDestroy, this->Key, 0);
      destroy_instance(this->Key);
    }
    else
    {
      PendingDestroy.push_back(this->Key);
    }
  }

  std::string analyze(const SparseMatrix& A) override
  {
    if (!InSession)
    {
      return "the distributed solver (MUMPS) can only be used during a parallel execution";
    }
    if (this->Key == 0)
    {
      this->Key = NextKey++;
      announce(OpCreate, this->Key, 0);
      create_instance(SessionComm, this->Key);
    }
    Instance& in = *Instances[this->Key];
    // The pivot order is the built-in backend's (ICNTL(7) = 1, sequential analysis): at 1M
    // faces MUMPS's own (PORD, this Debian build's only one) took most of the preparation and
    // the host's peak memory (README, Distributed solve).
    std::vector<MUMPS_INT> position;
    for (const int p : ordering::fill_reducing_analysis(A).position)
    {
      position.push_back(static_cast<MUMPS_INT>(p + 1));
    }
    in.id.perm_in = position.data();
    set_matrix(in, A, false);
    this->N = A.rows();
    announce(OpAnalyze, this->Key, 0);
    run(in, JobAnalyze);
    release_matrix(in);
    return mumps_error(in, "analysis");
  }

  std::string factorize(const SparseMatrix& A) override
  {
    if (!InSession)
    {
      return "the distributed solver (MUMPS) can only be used during a parallel execution";
    }
    Instance& in = *Instances[this->Key];
    set_matrix(in, A, true);
    announce(OpFactorize, this->Key, 0);
    run(in, JobFactorize);
    release_matrix(in);
    std::string error = mumps_error(in, "factorization");
    if (error.empty() && in.id.infog[11] > 0)
    {
      error = cat("distributed solver (MUMPS) factorization: the matrix is not positive definite (",
        in.id.infog[11],
        " negative pivots)");
    }
    return error;
  }

  void solve3(Eigen::Ref<Points> B) const override
  {
    Eigen::MatrixXd columns = B;
    this->solve(columns);
    B = columns;
  }

  void solve(Eigen::MatrixXd& B) const override
  {
    if (!InSession || B.cols() == 0)
    {
      B.setConstant(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    Instance& in = *Instances.at(this->Key);
    in.id.rhs = B.data();
    in.id.nrhs = static_cast<MUMPS_INT>(B.cols());
    in.id.lrhs = static_cast<MUMPS_INT>(this->N);
    announce(OpSolve, this->Key, static_cast<int>(B.cols()));
    run(in, JobSolve);
    if (in.id.infog[0] < 0)
    {
      B.setConstant(std::numeric_limits<double>::quiet_NaN()); // callers check the result's finiteness
    }
  }

  Eigen::Index factorNonZeros() const override
  {
    if (this->Key == 0 || !Instances.count(this->Key))
    {
      return -1;
    }
    const MUMPS_INT entries = Instances.at(this->Key)->id.infog[28];
    return entries >= 0 ? Eigen::Index(entries) : Eigen::Index(-entries) * 1000000;
  }

private:
  int Key = 0; ///< 0 until the first analysis
  Eigen::Index N = 0;
};
} // namespace

std::unique_ptr<SolverBackend> make_mumps_backend()
{
  return std::make_unique<MumpsBackend>();
}

bool distributed_solver_available()
{
  return true;
}

DistributedSession::DistributedSession(void* comm)
  : Previous(SparseSPDSolver::default_backend())
{
  SessionComm = *static_cast<MPI_Comm*>(comm);
  InSession = true;
  SparseSPDSolver::set_default_backend(SparseSPDSolver::Backend::Mumps);
  for (const int key : PendingDestroy)
  {
    announce(OpDestroy, key, 0);
    destroy_instance(key);
  }
  PendingDestroy.clear();
}

DistributedSession::~DistributedSession()
{
  announce(OpEnd, 0, 0);
  InSession = false;
  SparseSPDSolver::set_default_backend(this->Previous);
}

void distributed_serve(void* comm)
{
  const MPI_Comm base = *static_cast<MPI_Comm*>(comm);
  for (;;)
  {
    int message[3] = { OpEnd, 0, 0 };
    MPI_Bcast(message, 3, MPI_INT, 0, base);
    const int op = message[0], key = message[1];
    if (op == OpEnd)
    {
      return;
    }
    if (op == OpCreate)
    {
      create_instance(base, key);
      continue;
    }
    if (op == OpDestroy)
    {
      destroy_instance(key);
      continue;
    }
    auto it = Instances.find(key);
    if (it == Instances.end())
    {
      MPI_Abort(base, 1); // a protocol error: rank 0 and this rank disagree on the instances
    }
    Instance& in = *it->second;
    if (op == OpSolve)
    {
      in.id.nrhs = static_cast<MUMPS_INT>(message[2]);
    }
    run(in, op == OpAnalyze ? JobAnalyze : (op == OpFactorize ? JobFactorize : JobSolve));
  }
}

int distributed_instances()
{
  return static_cast<int>(Instances.size());
}
} // namespace mdcore

#else // no MUMPS: the backend does not exist, sessions change nothing

namespace mdcore
{
std::unique_ptr<SolverBackend> make_mumps_backend()
{
  return nullptr;
}

bool distributed_solver_available()
{
  return false;
}

DistributedSession::DistributedSession(void*)
  : Previous(SparseSPDSolver::default_backend())
{
}

DistributedSession::~DistributedSession() = default;

void distributed_serve(void*) {}

int distributed_instances()
{
  return 0;
}
} // namespace mdcore
#endif
