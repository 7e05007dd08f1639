// The MUMPS backend and its protocol (DistributedSolver.h). Without MATERIALDEFORM_MUMPS only
// the stubs at the end are built: no session changes anything and nothing is served.
#include "DistributedSolver.h"

#include "LargeBuffer.h"
#include "Messages.h"
#include "Ordering.h"
#include "SolverBackend.h"

#ifdef MDCORE_HAVE_MUMPS
#include <dmumps_c.h>
#include <smumps_c.h>
#include <mpi.h>

#include <limits>
#include <map>
#include <memory>
#include <type_traits>
#include <utility>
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

/// One MUMPS instance on this rank, double (DMUMPS) or single precision (SMUMPS). On rank 0 it
/// also holds, during a call, the centralized matrix (MUMPS reads the coordinates at analysis
/// and again, with the values, at factorization; not at a solve).
class Instance
{
public:
  virtual ~Instance() = default;
  MPI_Comm comm = MPI_COMM_NULL;

  virtual void run(int job) = 0;
  /// Collective: ends the instance (not in the destructor: a static map's leftovers are
  /// destroyed after MPI_Finalize).
  virtual void finish() = 0;
  /// Rank 0: the lower triangle of A as MUMPS's 1-based coordinates (with the values if
  /// `values`), and the pivot order (1-based) if given; release_matrix() once MUMPS read them.
  virtual void set_matrix(const SparseMatrix& A, bool values, MUMPS_INT* pivotOrder) = 0;
  virtual void release_matrix() = 0;
  /// Rank 0: B <- A^-1 B (centralized, dense); the other ranks: the call's column count.
  virtual void solve(Eigen::Map<Eigen::MatrixXd>& B) = 0;
  virtual void solve(Eigen::Map<Eigen::MatrixXf>& B) = 0;
  virtual void set_columns(int nrhs) = 0;
  virtual const MUMPS_INT* infog() const = 0;
  virtual bool single() const = 0;
};

template<class Id>
struct Precision;
template<>
struct Precision<DMUMPS_STRUC_C>
{
  using Real = double;
  static void call(DMUMPS_STRUC_C& id) { dmumps_c(&id); }
};
template<>
struct Precision<SMUMPS_STRUC_C>
{
  using Real = float;
  static void call(SMUMPS_STRUC_C& id) { smumps_c(&id); }
};

template<class Id>
class TypedInstance final : public Instance
{
  using Real = typename Precision<Id>::Real;

public:
  /// Collective over base: a MUMPS instance on its own duplicate of base (SPD, the host works).
  explicit TypedInstance(MPI_Comm base)
  {
    MPI_Comm_dup(base, &this->comm);
    this->id.comm_fortran = static_cast<MUMPS_INT>(MPI_Comm_c2f(this->comm));
    // PAR = 0: rank 0 (the host) analyses, distributes the matrix and centralizes the
    // right-hand sides, but keeps no factor: it already holds the gathered mesh and the
    // problem. Measured at 1M faces on 2 ranks, the weights' factor in double: rank 0 / rank 1
    // peaks 770 / 787 MB with PAR = 0, 1,014 / 595 MB with PAR = 1 (README, Distributed solve).
    this->id.par = 0;
    this->id.sym = 1;
    this->run(JobInit);
    // Silent (errors become messages, see mumps_error); assembled, centralized matrix; dense,
    // centralized right-hand sides and solutions.
    this->id.icntl[0] = -1;
    this->id.icntl[1] = -1;
    this->id.icntl[2] = -1;
    this->id.icntl[3] = 0;
    this->id.icntl[4] = 0;
    this->id.icntl[6] = 1; // the pivot order given in PERM_IN
    this->id.icntl[17] = 0;
    this->id.icntl[27] = 1; // sequential analysis (PERM_IN needs it)
    this->id.icntl[19] = 0;
    this->id.icntl[20] = 0;
  }

  void finish() override
  {
    this->run(JobFinish);
    MPI_Comm_free(&this->comm);
  }

  void run(int job) override
  {
    this->id.job = job;
    Precision<Id>::call(this->id);
  }

  void set_matrix(const SparseMatrix& A, bool values, MUMPS_INT* pivotOrder) override
  {
    size_t count = 0;
    for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    {
      for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      {
        count += it.row() >= j ? 1 : 0;
      }
    }
    this->irn.resize(count);
    this->jcn.resize(count);
    // A lower-triangular, compressed A's double values are already in MUMPS's order: no copy.
    const bool shared =
      std::is_same<Real, double>::value && A.isCompressed() && static_cast<Eigen::Index>(count) == A.nonZeros();
    this->a.resize(values && !shared ? count : 0);
    size_t p = 0;
    for (Eigen::Index j = 0; j < A.outerSize(); ++j)
    {
      for (SparseMatrix::InnerIterator it(A, j); it; ++it)
      {
        if (it.row() >= j)
        {
          this->irn[p] = static_cast<MUMPS_INT>(it.row() + 1);
          this->jcn[p] = static_cast<MUMPS_INT>(j + 1);
          if (values && !shared)
          {
            this->a[p] = static_cast<Real>(it.value());
          }
          ++p;
        }
      }
    }
    this->id.n = static_cast<MUMPS_INT>(A.rows());
    this->id.nnz = static_cast<MUMPS_INT8>(count);
    this->id.irn = this->irn.data();
    this->id.jcn = this->jcn.data();
    this->id.perm_in = pivotOrder;
    this->id.a = !values  ? nullptr
                 : shared ? reinterpret_cast<Real*>(const_cast<double*>(A.valuePtr()))
                          : this->a.data();
  }

  void release_matrix() override
  {
    for (auto* v : { &this->irn, &this->jcn })
    {
      std::vector<MUMPS_INT>().swap(*v);
    }
    std::vector<Real>().swap(this->a);
    this->id.irn = this->id.jcn = this->id.perm_in = nullptr;
    this->id.a = nullptr;
  }

  void solve(Eigen::Map<Eigen::MatrixXd>& B) override { this->solve_in(B); }
  void solve(Eigen::Map<Eigen::MatrixXf>& B) override { this->solve_in(B); }

  void set_columns(int nrhs) override { this->id.nrhs = static_cast<MUMPS_INT>(nrhs); }
  const MUMPS_INT* infog() const override { return this->id.infog; }
  bool single() const override { return !std::is_same<Real, double>::value; }

private:
  /// B in the instance's precision as it is, else through a copy.
  template<class Scalar>
  void solve_in(Eigen::Map<Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>>& B)
  {
    Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic> columns;
    if constexpr (std::is_same<Real, Scalar>::value)
    {
      this->id.rhs = B.data();
    }
    else
    {
      columns = B.template cast<Real>();
      this->id.rhs = columns.data();
    }
    this->id.nrhs = static_cast<MUMPS_INT>(B.cols());
    this->id.lrhs = static_cast<MUMPS_INT>(B.rows());
    this->run(JobSolve);
    if constexpr (!std::is_same<Real, Scalar>::value)
    {
      B = columns.template cast<Scalar>();
    }
  }

  Id id{};
  std::vector<MUMPS_INT> irn, jcn;
  std::vector<Real> a;
};

/// Collective over base: a new instance, single precision if `single`.
std::unique_ptr<Instance> make_instance(MPI_Comm base, bool single)
{
  if (single)
  {
    return std::make_unique<TypedInstance<SMUMPS_STRUC_C>>(base);
  }
  return std::make_unique<TypedInstance<DMUMPS_STRUC_C>>(base);
}

std::map<int, std::unique_ptr<Instance>> Instances;
MPI_Comm SessionComm = MPI_COMM_NULL;
bool InSession = false;
int NextKey = 1;
std::vector<int> PendingDestroy; ///< rank 0: solvers destroyed outside a session

void create_instance(MPI_Comm base, int key, bool single)
{
  Instances[key] = make_instance(base, single);
}

void destroy_instance(int key)
{
  auto it = Instances.find(key);
  if (it != Instances.end())
  {
    it->second->finish();
    Instances.erase(it);
  }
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
  const int code = in.infog()[0], detail = in.infog()[1];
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

/// In place: the rows by cols row-major matrix at `data` becomes its cols by rows row-major
/// transpose (an n by 3 row-major block becomes column-major with rows = n, cols = 3, and back
/// with rows = 3, cols = n). Follows the cycles of the index permutation, a bit per entry for
/// the moved ones.
void transpose_in_place(double* data, Eigen::Index rows, Eigen::Index cols)
{
  const Eigen::Index size = rows * cols;
  std::vector<bool> moved(static_cast<size_t>(size), false);
  for (Eigen::Index start = 0; start < size; ++start)
  {
    if (moved[start])
    {
      continue;
    }
    // Entry (i, j) at p = i cols + j goes to (j, i) at j rows + i.
    double carried = data[start];
    Eigen::Index p = start;
    do
    {
      const Eigen::Index to = (p % cols) * rows + p / cols;
      std::swap(carried, data[to]);
      moved[to] = true;
      p = to;
    } while (p != start);
  }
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
    if (this->Key != 0 && Instances.at(this->Key)->single() != this->Single)
    {
      announce(OpDestroy, this->Key, 0);
      destroy_instance(this->Key);
      this->Key = 0;
    }
    if (this->Key == 0)
    {
      this->Key = NextKey++;
      announce(OpCreate, this->Key, this->Single ? 1 : 0);
      create_instance(SessionComm, this->Key, this->Single);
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
    // The ordering's and then MUMPS's analysis temporaries back to the system: the buffers that
    // follow have other sizes and would not reuse them. At 1M faces on 2 ranks rank 0 peaked at
    // 713-724 MB without these, 702-705 MB with them (README, Distributed solve).
    release_free_memory();
    in.set_matrix(A, false, position.data());
    this->N = A.rows();
    announce(OpAnalyze, this->Key, 0);
    in.run(JobAnalyze);
    in.release_matrix();
    release_free_memory();
    return mumps_error(in, "analysis");
  }

  std::string factorize(const SparseMatrix& A) override
  {
    if (!InSession)
    {
      return "the distributed solver (MUMPS) can only be used during a parallel execution";
    }
    Instance& in = *Instances[this->Key];
    in.set_matrix(A, true, nullptr);
    announce(OpFactorize, this->Key, 0);
    in.run(JobFactorize);
    in.release_matrix();
    std::string error = mumps_error(in, "factorization");
    if (error.empty() && in.infog()[11] > 0)
    {
      error = cat("distributed solver (MUMPS) factorization: the matrix is not positive definite (",
        in.infog()[11],
        " negative pivots)");
    }
    return error;
  }

  void solve3(Eigen::Ref<Points> B) const override
  {
    if (B.rows() == 0 || B.outerStride() != 3)
    {
      Eigen::MatrixXd columns = B;
      this->solve(columns);
      B = columns;
      return;
    }
    // MUMPS reads column-major right-hand sides: B's storage turned column-major and back, in
    // place (at 500k points, a copy was 12 MB of rank 0's peak during an update).
    transpose_in_place(B.data(), B.rows(), 3);
    Eigen::Map<Eigen::MatrixXd> columns(B.data(), B.rows(), 3);
    this->solve_columns(columns);
    transpose_in_place(B.data(), 3, B.rows());
  }

  void solve(Eigen::MatrixXd& B) const override
  {
    Eigen::Map<Eigen::MatrixXd> columns(B.data(), B.rows(), B.cols());
    this->solve_columns(columns);
  }

  void solve(Eigen::MatrixXf& B) const override
  {
    Eigen::Map<Eigen::MatrixXf> columns(B.data(), B.rows(), B.cols());
    this->solve_columns(columns);
  }

  Eigen::Index factorNonZeros() const override
  {
    if (this->Key == 0 || !Instances.count(this->Key))
    {
      return -1;
    }
    const MUMPS_INT entries = Instances.at(this->Key)->infog()[28];
    return entries >= 0 ? Eigen::Index(entries) : Eigen::Index(-entries) * 1000000;
  }

  void allowSinglePrecision(bool allow) override { this->Single = allow; }

  bool singlePrecision() const override
  {
    return this->Key != 0 && Instances.count(this->Key) && Instances.at(this->Key)->single();
  }

private:
  /// B <- A^-1 B, one distributed solve; NaN if it failed (callers check the result's finiteness).
  template<class Columns>
  void solve_columns(Columns& B) const
  {
    if (!InSession || B.cols() == 0)
    {
      B.setConstant(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    Instance& in = *Instances.at(this->Key);
    announce(OpSolve, this->Key, static_cast<int>(B.cols()));
    in.solve(B);
    if (in.infog()[0] < 0)
    {
      B.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
  }

  int Key = 0; ///< 0 until the first analysis
  Eigen::Index N = 0;
  bool Single = false; ///< the next analysis' precision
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
      create_instance(base, key, message[2] != 0);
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
      in.set_columns(message[2]);
    }
    in.run(op == OpAnalyze ? JobAnalyze : (op == OpFactorize ? JobFactorize : JobSolve));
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
