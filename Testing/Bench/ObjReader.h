// The benchmarks' one OBJ reader (the cat poses), so the three executables read meshes alike.
#pragma once

#include "Shapes.h" // mdcore::TriangleMesh

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace benchio
{
/// Minimal OBJ reader: 'v x y z' and 'f a b c' (1-based, 'a/t/n' and 'a//n' forms, negative
/// indices relative to the end); polygons are fanned. Returns false if the file is unreadable.
inline bool read_obj(const std::string& path, mdcore::TriangleMesh& mesh, std::string& why)
{
  std::ifstream in(path);
  if (!in)
  {
    why = "cannot open " + path;
    return false;
  }
  std::vector<double> v;
  std::vector<int> f;
  std::string line;
  while (std::getline(in, line))
  {
    if (line.size() < 2 || line[1] != ' ' || (line[0] != 'v' && line[0] != 'f'))
    {
      continue;
    }
    std::istringstream s(line.substr(2));
    if (line[0] == 'v')
    {
      double x, y, z;
      if (!(s >> x >> y >> z))
      {
        why = "bad vertex line: " + line;
        return false;
      }
      v.insert(v.end(), { x, y, z });
      continue;
    }
    std::vector<int> poly;
    std::string token;
    while (s >> token)
    {
      const int i = std::atoi(token.c_str()); // stops at the first '/'
      const int numV = static_cast<int>(v.size() / 3);
      poly.push_back(i > 0 ? i - 1 : numV + i);
    }
    if (poly.size() < 3)
    {
      why = "bad face line: " + line;
      return false;
    }
    for (size_t j = 1; j + 1 < poly.size(); ++j)
    {
      f.insert(f.end(), { poly[0], poly[j], poly[j + 1] });
    }
  }
  mesh.V = Eigen::Map<mdcore::Points>(v.data(), static_cast<Eigen::Index>(v.size() / 3), 3);
  mesh.F = Eigen::Map<mdcore::Faces>(f.data(), static_cast<Eigen::Index>(f.size() / 3), 3);
  for (Eigen::Index i = 0; i < mesh.F.size(); ++i)
  {
    if (mesh.F.data()[i] < 0 || mesh.F.data()[i] >= mesh.V.rows())
    {
      why = "face index out of range";
      return false;
    }
  }
  return true;
}

/// read_obj without the reason; false also for a file with no vertices or no faces.
inline bool read_obj(const std::string& path, mdcore::TriangleMesh& mesh)
{
  std::string why;
  return read_obj(path, mesh, why) && mesh.V.rows() > 0 && mesh.F.rows() > 0;
}
} // namespace benchio
