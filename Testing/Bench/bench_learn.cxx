// Benchmark of LearnStiffness in the VTK-free core (docs/method.md, Learning stiffness from
// poses): the Sumner cat with its
// 9 poses (target: < 200 ms), and synthetic tubes to show the cost is linear in faces and poses.
// Build in Release; run by hand: bench_learn [--data DIR] [--repeat N] [--threads T].
// Build rule (Testing/Bench/CMakeLists.txt):
//   add_executable(bench_learn bench_learn.cxx)
//   target_link_libraries(bench_learn PRIVATE MaterialDeformCore)
// Prints one row per case: faces, poses, threads, anisotropic, ms (median and min of the repeats).
#include "LearnStiffness.h"
#include "ObjReader.h"
#include "Parallel.h"
#include "Shapes.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <utility>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace
{

/// Poses of a tube: every ring turned about z by an angle that grows smoothly along the tube,
/// plus a random rigid motion, so every face has its own rotation.
std::vector<mdcore::Points> tube_poses(const mdcore::TriangleMesh& tube, double length, int count, unsigned seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<mdcore::Points> poses;
  for (int s = 0; s < count; ++s)
  {
    const double bend = 1.5 * u(rng);
    const Eigen::Matrix3d global =
      Eigen::AngleAxisd(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    mdcore::Points P(tube.V.rows(), 3);
    for (Eigen::Index p = 0; p < tube.V.rows(); ++p)
    {
      const Eigen::Vector3d x = tube.V.row(p).transpose();
      const double t = x[0] / length;
      const Eigen::Matrix3d R = Eigen::AngleAxisd(bend * t * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      P.row(p) = (global * (R * x)).transpose();
    }
    poses.push_back(P);
  }
  return poses;
}

/// Median and minimum over the repeats (the minimum is the least disturbed by other load).
std::pair<double, double> time_ms(const mdcore::TriangleMesh& mesh,
  const std::vector<mdcore::Points>& poses,
  const mdcore::LearnOptions& options,
  int repeat)
{
  std::vector<double> ms;
  for (int r = 0; r < repeat; ++r)
  {
    mdcore::LearnedStiffness out;
    const auto t0 = std::chrono::steady_clock::now();
    const mdcore::Report report = mdcore::learn_stiffness(mesh.V, mesh.F, poses, options, out);
    const auto t1 = std::chrono::steady_clock::now();
    if (!report.ok)
    {
      std::fprintf(stderr, "learn failed: %s\n", report.error.c_str());
      std::exit(1);
    }
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return { ms[ms.size() / 2], ms.front() };
}

void row(const char* name,
  const mdcore::TriangleMesh& mesh,
  const std::vector<mdcore::Points>& poses,
  int threads,
  bool anisotropic,
  int repeat)
{
  mdcore::set_thread_count(threads); // the core's threads (Parallel.h); MDCORE_NUM_THREADS overrides
  mdcore::LearnOptions options;
  options.anisotropic = anisotropic;
  const auto [median, fastest] = time_ms(mesh, poses, options, repeat);
  const int shownThreads = mdcore::thread_count();
  std::printf("| %-22s | %8lld | %5zu | %7d | %5s | %9.1f | %9.1f |\n",
    name,
    static_cast<long long>(mesh.F.rows()),
    poses.size(),
    shownThreads,
    anisotropic ? "yes" : "no",
    median,
    fastest);
  std::fflush(stdout);
}
} // namespace

int main(int argc, char* argv[])
{
  // Default data path: <repository>/../shared/data (the repository root from this file's path
  // unless the build defines MATERIALDEFORM_SOURCE_DIR).
#ifdef MATERIALDEFORM_SOURCE_DIR
  const std::string root = MATERIALDEFORM_SOURCE_DIR;
#else
  const std::string self = __FILE__;
  const size_t at = self.rfind("/Testing/Bench/");
  const std::string root = at == std::string::npos ? std::string(".") : self.substr(0, at);
#endif
  std::string data = root + "/../shared/data";
  int repeat = 7;
  int threads = 0;
  for (int i = 1; i + 1 < argc; i += 2)
  {
    const std::string a = argv[i];
    if (a == "--data")
    {
      data = argv[i + 1];
    }
    else if (a == "--repeat")
    {
      repeat = std::max(1, std::atoi(argv[i + 1]));
    }
    else if (a == "--threads")
    {
      threads = std::atoi(argv[i + 1]);
    }
  }
  std::printf("| case                   |    faces | poses | threads | aniso | median ms |    min ms |\n");
  std::printf("|------------------------|---------:|------:|--------:|------:|----------:|----------:|\n");

  const std::string cat = data + "/sumner/cat-poses/";
  mdcore::TriangleMesh reference;
  if (benchio::read_obj(cat + "cat-reference.obj", reference))
  {
    std::vector<mdcore::Points> poses;
    for (int s = 1; s <= 9; ++s)
    {
      mdcore::TriangleMesh pose;
      char name[32];
      std::snprintf(name, sizeof(name), "cat-%02d.obj", s);
      if (!benchio::read_obj(cat + name, pose) || pose.V.rows() != reference.V.rows())
      {
        std::fprintf(stderr, "cannot read %s%s\n", cat.c_str(), name);
        return 1;
      }
      poses.push_back(pose.V);
    }
    row("cat (9 poses)", reference, poses, threads, false, repeat);
    row("cat (9 poses)", reference, poses, 1, false, repeat);
    row("cat (9 poses)", reference, poses, threads, true, repeat);
    row("cat (3 poses)", reference, { poses.begin(), poses.begin() + 3 }, threads, false, repeat);
  }
  else
  {
    std::printf("| cat: SKIPPED (no %scat-reference.obj) |\n", cat.c_str());
  }

  // Linearity: faces x 4 at fixed poses, poses x 3 at fixed faces.
  for (int scale : { 1, 2, 4, 8 })
  {
    const int nAround = 32 * scale, nAlong = 64 * scale;
    const double length = 4.0;
    const mdcore::TriangleMesh tube = mdcore::make_tube(
      length, Eigen::VectorXd::Constant(nAlong + 1, 0.3), nAround / (scale > 2 ? 2 : 1), nAlong, true);
    for (int count : { 3, 9 })
    {
      if (scale > 2 && count == 3)
      {
        continue;
      }
      row("tube",
        tube,
        tube_poses(tube, length, count, 11u + static_cast<unsigned>(scale)),
        threads,
        false,
        scale > 4 ? 3 : repeat);
    }
  }
  return 0;
}
