// The gather of the parallel path (vtkMaterialDeformParallelMesh.h): global point ids, and
// every rank's piece assembled into the global mesh on rank 0 with the arrays the filter reads.
#include "vtkMaterialDeformParallelMesh.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkFieldData.h"
#include "vtkGenerateGlobalIds.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkLogger.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStaticPointLocator.h"
#include "vtkUnsignedCharArray.h"

#include "Messages.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace mdparallel
{
namespace
{
constexpr const char* GlobalIdName = "vtkMDGlobalPointId";
constexpr const char* StatusName = "vtkMDStatus";

using Pieces = std::vector<vtkSmartPointer<vtkPolyData>>;
using IndexOfRank = std::vector<std::vector<vtkIdType>>;

bool IsFlag(const char* name)
{
  return name && std::string(name).rfind(FlagPrefix, 0) == 0;
}

std::string Rank(int r)
{
  return mdcore::cat("rank ", r);
}

/// vtkDataObject::POINT (0) or CELL (1) of an ArrayChoice's association.
int AttributeType(const ArrayChoice& choice)
{
  return choice.second == vtkDataObject::FIELD_ASSOCIATION_POINTS ? vtkDataObject::POINT : vtkDataObject::CELL;
}

/// Relative to the global bounding-box diagonal, the distance under which two points are the
/// same point: pieces may compute a shared point slightly differently (a sphere's seam:
/// sin(2 pi) != 0).
constexpr double SamePointTolerance = 1e-9;

/// Collective: vtkGenerateGlobalIds's point ids (local ids if it gives none), which every rank
/// runs, also an empty one; points closer than SamePointTolerance are meant to be the same.
std::vector<vtkIdType> GeneratedPointIds(vtkMultiProcessController* controller, vtkPolyData* input)
{
  const vtkIdType n = input ? input->GetNumberOfPoints() : 0;
  // min x, y, z and -max x, y, z, so that one MIN reduction gives the global box (an empty
  // piece keeps VTK_DOUBLE_MAX, which the reduction ignores).
  double local[6] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  for (vtkIdType p = 0; p < n; ++p)
  {
    const double* x = input->GetPoint(p);
    for (int c = 0; c < 3; ++c)
    {
      local[c] = std::min(local[c], x[c]);
      local[3 + c] = std::min(local[3 + c], -x[c]);
    }
  }
  double global[6], diagonal2 = 0.0;
  controller->AllReduce(local, global, 6, vtkCommunicator::MIN_OP);
  for (int c = 0; c < 3; ++c)
  {
    const double extent = -global[3 + c] - global[c];
    diagonal2 += extent > 0 ? extent * extent : 0.0;
  }
  // Points only: the cells' global ids, which it would also generate, are not needed and
  // cost most of its time.
  vtkNew<vtkPolyData> copy;
  if (input && input->GetPoints())
  {
    copy->SetPoints(input->GetPoints());
  }
  vtkNew<vtkGenerateGlobalIds> generate;
  generate->SetController(controller);
  generate->SetTolerance(SamePointTolerance * std::sqrt(diagonal2));
  generate->SetInputData(copy);
  generate->Update();
  auto* out = vtkPolyData::SafeDownCast(generate->GetOutputDataObject(0));
  vtkDataArray* given = out ? out->GetPointData()->GetGlobalIds() : nullptr;
  std::vector<vtkIdType> ids(static_cast<size_t>(n));
  for (vtkIdType p = 0; p < n; ++p)
  {
    ids[p] = given && given->GetNumberOfTuples() == n ? static_cast<vtkIdType>(given->GetTuple1(p)) : p;
  }
  return ids;
}

/// Collective: the global id of every local point (see the header).
std::vector<vtkIdType> GlobalPointIds(vtkMultiProcessController* controller, vtkPolyData* input)
{
  const vtkIdType n = input ? input->GetNumberOfPoints() : 0;
  vtkDataArray* given = input ? input->GetPointData()->GetGlobalIds() : nullptr;
  int have = (n == 0 || given) ? 1 : 0, all = 0;
  controller->AllReduce(&have, &all, 1, vtkCommunicator::MIN_OP);
  // A reader that does not split its data (OBJ, a single-piece file) leaves every rank but
  // one empty: its local numbering is global, and vtkGenerateGlobalIds (ParaView 5.11)
  // double-frees when a rank has no points.
  int nonEmpty = n > 0 ? 1 : 0, ranksWithPoints = 0;
  controller->AllReduce(&nonEmpty, &ranksWithPoints, 1, vtkCommunicator::SUM_OP);
  if (!all && ranksWithPoints > 1)
  {
    return GeneratedPointIds(controller, input);
  }
  std::vector<vtkIdType> ids(static_cast<size_t>(n));
  for (vtkIdType p = 0; p < n; ++p)
  {
    ids[p] = all ? static_cast<vtkIdType>(given->GetTuple1(p)) : p;
  }
  return ids;
}

/// This rank's piece as sent to rank 0: `input`'s points and cells, its global point ids, the
/// arrays the filter reads, the ghost flags, and whether this rank is fine.
vtkSmartPointer<vtkPolyData> PackPiece(vtkPolyData* input,
  const std::vector<vtkIdType>& gids,
  const std::vector<ArrayChoice>& arrays,
  bool localOk)
{
  auto piece = vtkSmartPointer<vtkPolyData>::New();
  if (input && input->GetNumberOfPoints() > 0)
  {
    piece->CopyStructure(input);
    vtkNew<vtkIdTypeArray> ids;
    ids->SetName(GlobalIdName);
    ids->SetNumberOfTuples(input->GetNumberOfPoints());
    std::copy(gids.begin(), gids.end(), ids->GetPointer(0));
    piece->GetPointData()->AddArray(ids);
    for (const ArrayChoice& choice : arrays)
    {
      if (vtkDataArray* a = input->GetAttributes(AttributeType(choice))->GetArray(choice.first.c_str()))
      {
        piece->GetAttributes(AttributeType(choice))->AddArray(a);
      }
    }
    if (vtkUnsignedCharArray* ghost = input->GetCellGhostArray())
    {
      piece->GetCellData()->AddArray(ghost);
    }
  }
  vtkNew<vtkIntArray> status;
  status->SetName(StatusName);
  status->InsertNextValue(localOk ? 1 : 0);
  piece->GetFieldData()->AddArray(status);
  return piece;
}

/// Rank 0: the global points and the global point of every local one (see the header); null
/// with `error` if a piece lacks its global ids.
vtkSmartPointer<vtkPoints> AssemblePoints(const Pieces& pieces, Assembly& A, std::string& error)
{
  const size_t ranks = pieces.size();
  std::vector<vtkIdType> all;
  std::vector<vtkIdTypeArray*> gids(ranks, nullptr);
  for (size_t r = 0; r < ranks; ++r)
  {
    const vtkIdType np = pieces[r]->GetNumberOfPoints();
    gids[r] = vtkIdTypeArray::SafeDownCast(pieces[r]->GetPointData()->GetArray(GlobalIdName));
    if (np > 0 && (!gids[r] || gids[r]->GetNumberOfTuples() != np))
    {
      error = mdcore::cat("the piece of ", Rank(static_cast<int>(r)), " arrived without global point ids.");
      return nullptr;
    }
    for (vtkIdType p = 0; p < np; ++p)
    {
      all.push_back(gids[r]->GetValue(p));
    }
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  const vtkIdType n = static_cast<vtkIdType>(all.size());
  A.pointOfRank.assign(ranks, {});
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  std::vector<char> placed(static_cast<size_t>(n), 0);
  for (size_t r = 0; r < ranks; ++r)
  {
    const vtkIdType np = pieces[r]->GetNumberOfPoints();
    A.pointOfRank[r].resize(static_cast<size_t>(np));
    for (vtkIdType p = 0; p < np; ++p)
    {
      const vtkIdType g = std::lower_bound(all.begin(), all.end(), gids[r]->GetValue(p)) - all.begin();
      A.pointOfRank[r][p] = g;
      if (!placed[g])
      {
        placed[g] = 1;
        points->SetPoint(g, pieces[r]->GetPoint(p));
      }
    }
  }
  return points;
}

/// Rank 0: a ghost cell's global cell is the owned cell with the same points (-1 if none),
/// points within SamePointTolerance being the same: vtkGenerateGlobalIds may leave a seam's
/// copies apart (a sphere's seam on 3 ranks), and a ghost copy then uses one copy and its
/// owner the other. `origin`: (rank, local cell) of every global cell.
void MapGhostCells(const Pieces& pieces,
  const std::vector<std::pair<int, vtkIdType>>& origin,
  const std::vector<std::pair<int, vtkIdType>>& ghosts,
  Assembly& A)
{
  vtkNew<vtkIdTypeArray> same; // the representative of every global point
  {
    vtkNew<vtkPolyData> cloud;
    cloud->SetPoints(A.mesh->GetPoints());
    vtkNew<vtkStaticPointLocator> locator;
    locator->SetDataSet(cloud);
    locator->BuildLocator();
    same->SetNumberOfTuples(cloud->GetNumberOfPoints());
    locator->MergePoints(SamePointTolerance * cloud->GetLength(), same->GetPointer(0));
  }
  vtkNew<vtkIdList> ids;
  const auto key = [&](int r, vtkIdType cell)
  {
    pieces[r]->GetCellPoints(cell, ids);
    std::vector<vtkIdType> k(static_cast<size_t>(ids->GetNumberOfIds()));
    for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i)
    {
      k[i] = same->GetValue(A.pointOfRank[r][ids->GetId(i)]);
    }
    std::sort(k.begin(), k.end());
    return k;
  };
  std::map<std::vector<vtkIdType>, vtkIdType> byPoints;
  for (size_t g = 0; g < origin.size(); ++g)
  {
    byPoints.emplace(key(origin[g].first, origin[g].second), static_cast<vtkIdType>(g));
  }
  for (const auto& gc : ghosts)
  {
    const auto it = byPoints.find(key(gc.first, gc.second));
    A.cellOfRank[gc.first][gc.second] = it == byPoints.end() ? -1 : it->second;
  }
}

/// Rank 0: the global cells into `A.mesh` and the global cell of every local one (see the
/// header). `owned[r][c]`: the global cell of owned local cell c, else -1 (a ghost cell's
/// tuples are its owner's).
void AssembleCells(const Pieces& pieces, Assembly& A, IndexOfRank& owned)
{
  const size_t ranks = pieces.size();
  A.cellOfRank.assign(ranks, {});
  owned.assign(ranks, {});
  std::array<vtkNew<vtkCellArray>, 4> cells;
  std::vector<std::pair<int, vtkIdType>> origin; // (rank, local cell) of every global cell
  std::vector<std::pair<int, vtkIdType>> ghosts;
  vtkNew<vtkIdList> ids;
  for (int type = 0; type < 4; ++type)
  {
    for (size_t r = 0; r < ranks; ++r)
    {
      vtkPolyData* piece = pieces[r];
      A.cellOfRank[r].resize(static_cast<size_t>(piece->GetNumberOfCells()), -1);
      owned[r].resize(static_cast<size_t>(piece->GetNumberOfCells()), -1);
      // vtkPolyData's cell ids: vertices, lines, polygons, strips.
      const vtkIdType nv = piece->GetNumberOfVerts(), nl = piece->GetNumberOfLines();
      const vtkIdType offset[4] = { 0, nv, nv + nl, nv + nl + piece->GetNumberOfPolys() };
      vtkCellArray* local[4] = { piece->GetVerts(), piece->GetLines(), piece->GetPolys(), piece->GetStrips() };
      vtkUnsignedCharArray* ghost = piece->GetCellGhostArray();
      for (vtkIdType c = 0; c < local[type]->GetNumberOfCells(); ++c)
      {
        const vtkIdType cell = offset[type] + c;
        if (ghost && (ghost->GetValue(cell) & vtkDataSetAttributes::DUPLICATECELL))
        {
          ghosts.emplace_back(static_cast<int>(r), cell);
          continue;
        }
        local[type]->GetCellAtId(c, ids);
        for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
        {
          ids->SetId(k, A.pointOfRank[r][ids->GetId(k)]);
        }
        cells[type]->InsertNextCell(ids);
        // origin is in global order (types in order), so the running index is the global id.
        A.cellOfRank[r][cell] = owned[r][cell] = static_cast<vtkIdType>(origin.size());
        origin.emplace_back(static_cast<int>(r), cell);
      }
    }
  }
  if (!ghosts.empty())
  {
    MapGhostCells(pieces, origin, ghosts, A);
  }
  A.mesh->SetVerts(cells[0]);
  A.mesh->SetLines(cells[1]);
  A.mesh->SetPolys(cells[2]);
  A.mesh->SetStrips(cells[3]);
}

/// Rank 0: array `name` of attribute `type` of the pieces as one global array of `mesh`
/// (`index[r][i]`: the global tuple of tuple i of piece r; < 0 skipped). Flags may be missing
/// and are OR-ed; other arrays must be on every non-empty piece and take the first piece's
/// tuple. Nothing if no piece has it (the filter reports that as in serial); false with
/// `error` if the pieces disagree.
bool AssembleArray(const Pieces& pieces,
  const std::string& name,
  int type,
  const IndexOfRank& index,
  vtkPolyData* mesh,
  std::string& error)
{
  std::vector<vtkDataArray*> arrays(pieces.size(), nullptr);
  int first = -1;
  for (size_t r = 0; r < pieces.size(); ++r)
  {
    vtkDataArray* a = pieces[r]->GetAttributes(type)->GetArray(name.c_str());
    arrays[r] = a && a->GetNumberOfTuples() == pieces[r]->GetNumberOfElements(type) ? a : nullptr;
    first = first < 0 && arrays[r] ? static_cast<int>(r) : first;
  }
  const bool flag = IsFlag(name.c_str());
  const std::string what = mdcore::cat(type == vtkDataObject::POINT ? "point" : "cell", " array '", name, "'");
  for (size_t r = 0; first >= 0 && r < pieces.size(); ++r)
  {
    if (pieces[r]->GetNumberOfElements(type) == 0)
    {
      continue;
    }
    if (!flag && !arrays[r])
    {
      error = "the piece of " + Rank(static_cast<int>(r)) + " has no " + what + ", which the piece of " + Rank(first) +
              " has: every rank's piece needs the arrays the filter reads.";
      return false;
    }
    const int nc = arrays[r] ? arrays[r]->GetNumberOfComponents() : 0, nc0 = arrays[first]->GetNumberOfComponents();
    if (arrays[r] && nc != nc0)
    {
      error = mdcore::cat(
        what, " has ", nc, " components on ", Rank(static_cast<int>(r)), " and ", nc0, " on ", Rank(first), ".");
      return false;
    }
  }
  if (first < 0)
  {
    return true;
  }
  vtkSmartPointer<vtkDataArray> global = vtk::TakeSmartPointer(arrays[first]->NewInstance());
  global->SetName(name.c_str());
  global->SetNumberOfComponents(arrays[first]->GetNumberOfComponents());
  global->SetNumberOfTuples(mesh->GetNumberOfElements(type));
  global->Fill(0.0);
  std::vector<char> set(static_cast<size_t>(global->GetNumberOfTuples()), 0);
  for (size_t r = 0; r < arrays.size(); ++r)
  {
    for (vtkIdType i = 0; arrays[r] && i < arrays[r]->GetNumberOfTuples(); ++i)
    {
      const vtkIdType g = index[r][i];
      if (g >= 0 && flag && arrays[r]->GetComponent(i, 0) != 0.0)
      {
        global->SetComponent(g, 0, 1.0);
      }
      else if (g >= 0 && !flag && !set[g])
      {
        set[g] = 1;
        global->SetTuple(g, i, arrays[r]);
      }
    }
  }
  mesh->GetAttributes(type)->AddArray(global);
  return true;
}

/// Rank 0: the global mesh from what every rank sent (see the header); false if a rank
/// reported an error, a piece did not arrive or the pieces do not fit together (reported).
bool Assemble(vtkObject* self,
  const std::vector<vtkSmartPointer<vtkDataObject>>& received,
  const std::vector<ArrayChoice>& arrays,
  Assembly& A)
{
  bool ok = true;
  Pieces pieces;
  for (size_t r = 0; r < received.size(); ++r)
  {
    auto* p = vtkPolyData::SafeDownCast(received[r]);
    vtkIntArray* s = p ? vtkIntArray::SafeDownCast(p->GetFieldData()->GetArray(StatusName)) : nullptr;
    if (!p)
    {
      vtkErrorWithObjectMacro(
        self, << mdcore::cat("The piece of ", Rank(static_cast<int>(r)), " did not arrive on rank 0."));
    }
    ok = ok && s && s->GetValue(0) == 1; // else that rank reported its own error
    pieces.emplace_back(p);
  }
  std::string error;
  vtkSmartPointer<vtkPoints> points = ok ? AssemblePoints(pieces, A, error) : nullptr;
  ok = points != nullptr;
  if (ok)
  {
    A.mesh = vtkSmartPointer<vtkPolyData>::New();
    A.mesh->SetPoints(points);
    IndexOfRank ownedCell;
    AssembleCells(pieces, A, ownedCell);
    for (size_t i = 0; ok && i < arrays.size(); ++i)
    {
      const int type = AttributeType(arrays[i]);
      const std::string& name = arrays[i].first;
      if (!name.empty() && name != "None" && !A.mesh->GetAttributes(type)->GetAbstractArray(name.c_str()))
      {
        ok = AssembleArray(pieces, name, type, type == vtkDataObject::POINT ? A.pointOfRank : ownedCell, A.mesh, error);
      }
    }
  }
  if (ok)
  {
    vtkLogF(TRACE,
      "parallel: global mesh of %lld points, %lld cells from %d ranks",
      static_cast<long long>(A.mesh->GetNumberOfPoints()),
      static_cast<long long>(A.mesh->GetNumberOfCells()),
      static_cast<int>(received.size()));
  }
  else if (!error.empty())
  {
    vtkErrorWithObjectMacro(self, << mdcore::cat("Parallel input: ", error));
  }
  return ok;
}
} // namespace

bool IsParallel(vtkMultiProcessController* controller)
{
  return controller && controller->GetNumberOfProcesses() > 1;
}

vtkSmartPointer<vtkInformationVector> Holding(vtkDataObject* data)
{
  auto vector = vtkSmartPointer<vtkInformationVector>::New();
  vtkNew<vtkInformation> info;
  if (data)
  {
    info->Set(vtkDataObject::DATA_OBJECT(), data);
  }
  vector->Append(info);
  return vector;
}

bool GatherMesh(vtkObject* self,
  vtkMultiProcessController* controller,
  vtkPolyData* input,
  const std::vector<ArrayChoice>& arrays,
  bool localOk,
  Assembly& A)
{
  vtkLogScopeF(TRACE, "parallel: gather the pieces to rank 0");
  const std::vector<vtkIdType> gids = [&]()
  {
    vtkLogScopeF(TRACE, "global point ids");
    return GlobalPointIds(controller, input);
  }();
  A.localPoints = input ? input->GetNumberOfPoints() : 0;
  A.localCells = input ? input->GetNumberOfCells() : 0;
  vtkSmartPointer<vtkPolyData> piece = PackPiece(input, gids, arrays, localOk);
  std::vector<vtkSmartPointer<vtkDataObject>> received;
  {
    vtkLogScopeF(TRACE, "Gather");
    controller->Gather(piece, received, 0);
  }
  int ok = 1;
  if (controller->GetLocalProcessId() == 0 && !Assemble(self, received, arrays, A))
  {
    ok = 0;
    A.mesh = nullptr;
  }
  controller->Broadcast(&ok, 1, 0);
  return ok == 1;
}
} // namespace mdparallel
