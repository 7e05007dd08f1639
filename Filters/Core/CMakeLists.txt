# The VTK-free numerical core: plain C++17 + Eigen (+ CHOLMOD when asked for).
add_library(MaterialDeformCore STATIC
  Attachment.cxx
  BlendWeights.cxx
  DragSolver.cxx
  DragSolverSteps.cxx
  DistributedSolver.cxx
  DualGraph.cxx
  Girth.cxx
  IdenticalPoints.cxx
  KernelDispatch.cxx
  LearnStiffness.cxx
  MaterialDeformer.cxx
  NestedDissection.cxx
  Ordering.cxx
  Paint.cxx
  Parallel.cxx
  PositionSystem.cxx
  PrincipalAxes.cxx
  ProblemValidation.cxx
  RhsKernels.cxx
  Shapes.cxx
  SparseSPDSolver.cxx
  SupernodalFactor.cxx
  Stiffness.cxx
  SupernodalKernels.cxx
  SurfaceDistance.cxx
  Transforms.cxx)
set_target_properties(MaterialDeformCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(MaterialDeformCore PUBLIC cxx_std_17)
target_include_directories(MaterialDeformCore PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(MaterialDeformCore PUBLIC Eigen3::Eigen)
# Threads (Parallel.h): TBB when found (a dependency of ParaView on Debian 12 and 13), else every
# loop runs serially on the calling thread.
option(MATERIALDEFORM_USE_TBB "Run the core's loops on several threads with TBB (serial without)" ON)
if (MATERIALDEFORM_USE_TBB)
  find_package(TBB CONFIG QUIET)
endif ()
if (MATERIALDEFORM_USE_TBB AND TBB_FOUND)
  target_link_libraries(MaterialDeformCore PRIVATE TBB::tbb)
  set_source_files_properties(Parallel.cxx PROPERTIES COMPILE_DEFINITIONS MDCORE_HAVE_TBB)
  message(STATUS "MaterialDeformCore: threads by TBB ${TBB_VERSION}")
else ()
  message(STATUS "MaterialDeformCore: no TBB, the core runs on one thread")
endif ()
# The dense kernels (factorization, right-hand side) once more for AVX2 + FMA, chosen at run time
# by CPU (KernelDispatch.cxx).
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag("-mavx2 -mfma" MATERIALDEFORM_COMPILER_HAS_AVX2)
if (MATERIALDEFORM_COMPILER_HAS_AVX2 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  target_sources(MaterialDeformCore PRIVATE SupernodalKernelsAVX2.cxx RhsKernelsAVX2.cxx)
  set_source_files_properties(SupernodalKernelsAVX2.cxx RhsKernelsAVX2.cxx PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  target_compile_definitions(MaterialDeformCore PRIVATE MDCORE_HAVE_AVX2_KERNELS)
endif ()

# Solver backends: SolverBackend<Name>.cxx each, defining make_<name>_backend() (lower case) for
# SparseSPDSolver::Backend::<Name>. The table SparseSPDSolver finds them in is generated from
# this list, so a new backend is its file, its enumerator and its entry here (see
# SolverBackend.h).
set(MDCORE_SOLVER_BACKENDS Builtin SimplicialLDLT)
if (MATERIALDEFORM_USE_CHOLMOD)
  find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
  find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
  # SuiteSparse's AMD (a CHOLMOD dependency) orders the built-in backend's factorizations too.
  find_library(AMD_LIBRARY amd REQUIRED)
  target_include_directories(MaterialDeformCore PRIVATE "${CHOLMOD_INCLUDE_DIR}")
  target_link_libraries(MaterialDeformCore PRIVATE "${CHOLMOD_LIBRARY}" "${AMD_LIBRARY}")
  list(APPEND MDCORE_SOLVER_BACKENDS Cholmod)
  target_sources(MaterialDeformCore PRIVATE MinimumDegreeSuiteSparse.cxx)
else ()
  target_sources(MaterialDeformCore PRIVATE MinimumDegreeEigen.cxx)
endif ()
# MUMPS (SparseSPDSolver::Backend::Mumps, DistributedSolver.cxx): the distributed solve of an MPI
# run. Not in the table (it needs every rank, see DistributedSolver.h); without it
# DistributedSolver.cxx builds stubs and a Distributed run falls back to the gather.
find_path(MUMPS_INCLUDE_DIR dmumps_c.h PATH_SUFFIXES mumps)
find_library(DMUMPS_LIBRARY dmumps)
find_library(SMUMPS_LIBRARY smumps) # single precision: the blend weights' factor (DistributedSolver.cxx)
find_package(MPI COMPONENTS C QUIET)
set(mumps_found OFF)
if (MUMPS_INCLUDE_DIR AND DMUMPS_LIBRARY AND SMUMPS_LIBRARY AND MPI_C_FOUND AND NOT MATERIALDEFORM_FUZZ)
  set(mumps_found ON)
endif ()
option(MATERIALDEFORM_MUMPS "Distributed sparse solve under MPI with MUMPS (libmumps-dev)" ${mumps_found})
if (MATERIALDEFORM_MUMPS AND NOT mumps_found)
  message(FATAL_ERROR "MATERIALDEFORM_MUMPS needs dmumps_c.h, libdmumps, libsmumps and MPI (Debian: libmumps-dev)")
endif ()
if (MATERIALDEFORM_MUMPS)
  target_include_directories(MaterialDeformCore PRIVATE "${MUMPS_INCLUDE_DIR}")
  target_link_libraries(MaterialDeformCore PRIVATE "${DMUMPS_LIBRARY}" "${SMUMPS_LIBRARY}" MPI::MPI_C)
  # The C API only (OpenMPI's mpi.h would pull in its deprecated C++ bindings).
  set_property(SOURCE DistributedSolver.cxx APPEND PROPERTY COMPILE_DEFINITIONS
    MDCORE_HAVE_MUMPS OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  message(STATUS "MaterialDeformCore: distributed solve by MUMPS (${DMUMPS_LIBRARY})")
else ()
  message(STATUS "MaterialDeformCore: no MUMPS, a Distributed run falls back to the gather")
endif ()
set(MATERIALDEFORM_HAVE_MUMPS ${MATERIALDEFORM_MUMPS} PARENT_SCOPE)

set(MDCORE_BACKEND_DECLARATIONS "")
set(MDCORE_BACKEND_ENTRIES "")
foreach (backend IN LISTS MDCORE_SOLVER_BACKENDS)
  string(TOLOWER "${backend}" name)
  target_sources(MaterialDeformCore PRIVATE "SolverBackend${backend}.cxx")
  string(APPEND MDCORE_BACKEND_DECLARATIONS "std::unique_ptr<SolverBackend> make_${name}_backend();\n")
  string(APPEND MDCORE_BACKEND_ENTRIES "  { SparseSPDSolver::Backend::${backend}, make_${name}_backend },\n")
endforeach ()
configure_file(SolverBackendTable.cxx.in "${CMAKE_CURRENT_BINARY_DIR}/SolverBackendTable.cxx" @ONLY)
target_sources(MaterialDeformCore PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/SolverBackendTable.cxx")
