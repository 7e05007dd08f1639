#include "vtkMaterialDeformParallel.h"

#include "vtkMaterialDeformAdapter.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDataSetAttributes.h"
#include "vtkDoubleArray.h"
#include "vtkExtractSelection.h"
#include "vtkFieldData.h"
#include "vtkGenerateGlobalIds.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkLogger.h"
#include "vtkIntArray.h"
#include "vtkMultiProcessController.h"
#include "vtkMultiProcessStream.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSelection.h"
#include "vtkSelectionNode.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnsignedCharArray.h"

#include <algorithm>
#include <cmath>
#include <array>
#include <map>
#include <numeric>
#include <sstream>

namespace vtkMaterialDeformParallel
{
namespace
{
using SDDP = vtkStreamingDemandDrivenPipeline;

constexpr const char* GlobalIdName = "vtkMDGlobalPointId";
constexpr const char* StatusName = "vtkMDStatus";
constexpr const char* FlagPrefix = "vtkMDFlag";

bool IsFlag(const char* name)
{
  return name && std::string(name).rfind(FlagPrefix, 0) == 0;
}

/// Collective: the global id of every local point (see the header).
std::vector<vtkIdType> GlobalPointIds(vtkMultiProcessController* controller, vtkPolyData* input)
{
  const vtkIdType n = input ? input->GetNumberOfPoints() : 0;
  vtkDataArray* given = input ? input->GetPointData()->GetGlobalIds() : nullptr;
  int have = (n == 0 || given) ? 1 : 0, all = 0;
  controller->AllReduce(&have, &all, 1, vtkCommunicator::MIN_OP);
  std::vector<vtkIdType> ids(static_cast<size_t>(n));
  // A reader that does not split its data (OBJ, a single-piece file) leaves every rank but
  // one empty: its local numbering is global, and vtkGenerateGlobalIds (ParaView 5.11)
  // double-frees when a rank has no points.
  int nonEmpty = n > 0 ? 1 : 0, ranksWithPoints = 0;
  controller->AllReduce(&nonEmpty, &ranksWithPoints, 1, vtkCommunicator::SUM_OP);
  if (!all && ranksWithPoints <= 1)
  {
    std::iota(ids.begin(), ids.end(), vtkIdType(0));
    return ids;
  }
  if (!all)
  {
    // vtkGenerateGlobalIds is collective: every rank runs it, also an empty one. Pieces may
    // compute a shared point slightly differently (a sphere's seam: sin(2 pi) != 0), so points
    // closer than 1e-9 of the global bounding-box diagonal are the same point.
    double local[6] = {
      VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX
    };
    for (vtkIdType p = 0; p < n; ++p)
    {
      double x[3];
      input->GetPoint(p, x);
      for (int c = 0; c < 3; ++c)
      {
        local[c] = std::min(local[c], x[c]);
        local[3 + c] = std::max(local[3 + c], -x[c]);
      }
    }
    double global[6];
    controller->AllReduce(local, global, 6, vtkCommunicator::MIN_OP);
    double diagonal2 = 0.0;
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
    generate->SetTolerance(1e-9 * std::sqrt(diagonal2));
    generate->SetInputData(copy);
    generate->Update();
    auto* out = vtkPolyData::SafeDownCast(generate->GetOutputDataObject(0));
    given = out ? out->GetPointData()->GetGlobalIds() : nullptr;
    if (!given || given->GetNumberOfTuples() != n)
    {
      given = nullptr;
    }
    for (vtkIdType p = 0; p < n; ++p)
    {
      ids[p] = given ? static_cast<vtkIdType>(given->GetTuple1(p)) : p; // (fails below if absent)
    }
    return ids;
  }
  for (vtkIdType p = 0; p < n; ++p)
  {
    ids[p] = static_cast<vtkIdType>(given->GetTuple1(p));
  }
  return ids;
}

/// vtkPolyData cell ids: vertices, lines, polygons, strips. Type of cell id c and its index
/// within that type.
std::array<vtkCellArray*, 4> CellArrays(vtkPolyData* mesh)
{
  return { mesh->GetVerts(), mesh->GetLines(), mesh->GetPolys(), mesh->GetStrips() };
}

std::string Rank(int r)
{
  std::ostringstream s;
  s << "rank " << r;
  return s.str();
}

/// Copies array `name` of `association` (0 points, 1 cells) from every non-empty piece into
/// one global array (`index[r][i]`: global tuple of tuple i of piece r; < 0 skipped). Flags
/// are OR-ed and may be missing; other arrays must be on every non-empty piece, first
/// occurrence wins. False with `error` if the pieces disagree.
bool AssembleArray(const std::vector<vtkSmartPointer<vtkPolyData>>& pieces,
  const std::string& name,
  int association,
  const std::vector<std::vector<vtkIdType>>& index,
  vtkIdType count,
  vtkDataSetAttributes* target,
  std::string& error)
{
  const bool flag = IsFlag(name.c_str());
  vtkDataArray* first = nullptr;
  int firstRank = -1;
  std::vector<vtkDataArray*> arrays(pieces.size(), nullptr);
  for (size_t r = 0; r < pieces.size(); ++r)
  {
    vtkPolyData* piece = pieces[r];
    const vtkIdType size = association == 0 ? piece->GetNumberOfPoints() : piece->GetNumberOfCells();
    vtkDataSetAttributes* data = association == 0 ? static_cast<vtkDataSetAttributes*>(piece->GetPointData())
                                                  : static_cast<vtkDataSetAttributes*>(piece->GetCellData());
    arrays[r] = data->GetArray(name.c_str());
    if (arrays[r] && arrays[r]->GetNumberOfTuples() != size)
    {
      arrays[r] = nullptr;
    }
    if (arrays[r] && !first)
    {
      first = arrays[r];
      firstRank = static_cast<int>(r);
    }
  }
  if (!first)
  {
    return true; // on no piece: the filter reports the missing array as in serial
  }
  for (size_t r = 0; r < pieces.size(); ++r)
  {
    const vtkIdType size = association == 0 ? pieces[r]->GetNumberOfPoints() : pieces[r]->GetNumberOfCells();
    if (size == 0)
    {
      continue;
    }
    if (!flag && !arrays[r])
    {
      error = "the piece of " + Rank(static_cast<int>(r)) + " has no " + (association == 0 ? "point" : "cell") +
              " array '" + name + "', which the piece of " + Rank(firstRank) +
              " has: every rank's piece needs the arrays the filter reads.";
      return false;
    }
    if (arrays[r] && arrays[r]->GetNumberOfComponents() != first->GetNumberOfComponents())
    {
      std::ostringstream s;
      s << (association == 0 ? "point" : "cell") << " array '" << name << "' has " << arrays[r]->GetNumberOfComponents()
        << " components on " << Rank(static_cast<int>(r)) << " and " << first->GetNumberOfComponents() << " on "
        << Rank(firstRank) << ".";
      error = s.str();
      return false;
    }
  }
  vtkSmartPointer<vtkDataArray> global = vtk::TakeSmartPointer(first->NewInstance());
  global->SetName(name.c_str());
  const int nc = first->GetNumberOfComponents();
  global->SetNumberOfComponents(nc);
  global->SetNumberOfTuples(count);
  global->Fill(0.0);
  std::vector<char> set(static_cast<size_t>(count), 0);
  for (size_t r = 0; r < pieces.size(); ++r)
  {
    vtkDataArray* a = arrays[r];
    if (!a)
    {
      continue;
    }
    for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
    {
      const vtkIdType g = index[r][i];
      if (g < 0)
      {
        continue;
      }
      if (flag)
      {
        if (a->GetComponent(i, 0) != 0.0)
        {
          global->SetComponent(g, 0, 1.0);
        }
      }
      else if (!set[g])
      {
        set[g] = 1;
        for (int c = 0; c < nc; ++c)
        {
          global->SetComponent(g, c, a->GetComponent(i, c));
        }
      }
    }
  }
  target->AddArray(global);
  return true;
}

/// Rank 0: the global mesh from the gathered pieces.
bool Assemble(const std::vector<vtkSmartPointer<vtkPolyData>>& pieces,
  const std::vector<ArrayChoice>& arrays,
  Assembly& A,
  std::string& error)
{
  const size_t ranks = pieces.size();
  // ---- points, merged by global id, in increasing id order
  std::vector<vtkIdType> all;
  std::vector<vtkIdTypeArray*> gids(ranks, nullptr);
  for (size_t r = 0; r < ranks; ++r)
  {
    gids[r] = vtkIdTypeArray::SafeDownCast(pieces[r]->GetPointData()->GetArray(GlobalIdName));
    if (pieces[r]->GetNumberOfPoints() > 0 &&
        (!gids[r] || gids[r]->GetNumberOfTuples() != pieces[r]->GetNumberOfPoints()))
    {
      error = "the piece of " + Rank(static_cast<int>(r)) + " arrived without global point ids.";
      return false;
    }
    for (vtkIdType p = 0; p < pieces[r]->GetNumberOfPoints(); ++p)
    {
      all.push_back(gids[r]->GetValue(p));
    }
  }
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  const vtkIdType n = static_cast<vtkIdType>(all.size());
  A.pointOfRank.assign(ranks, {});
  vtkNew<vtkPoints> points;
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
        double x[3];
        pieces[r]->GetPoint(p, x);
        points->SetPoint(g, x);
      }
    }
  }

  // ---- cells: by type, then rank order, then local order; ghost cells left out
  A.cellOfRank.assign(ranks, {});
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
      const auto local = CellArrays(piece);
      vtkIdType offset = 0;
      for (int t = 0; t < type; ++t)
      {
        offset += local[t]->GetNumberOfCells();
      }
      vtkUnsignedCharArray* ghost = piece->GetCellGhostArray();
      vtkCellArray* source = local[type];
      for (vtkIdType c = 0; c < source->GetNumberOfCells(); ++c)
      {
        const vtkIdType cell = offset + c;
        if (ghost && (ghost->GetValue(cell) & vtkDataSetAttributes::DUPLICATECELL))
        {
          ghosts.emplace_back(static_cast<int>(r), cell);
          continue;
        }
        source->GetCellAtId(c, ids);
        for (vtkIdType k = 0; k < ids->GetNumberOfIds(); ++k)
        {
          ids->SetId(k, A.pointOfRank[r][ids->GetId(k)]);
        }
        cells[type]->InsertNextCell(ids);
        A.cellOfRank[r][cell] = static_cast<vtkIdType>(origin.size()); // by type: fixed below
        origin.emplace_back(static_cast<int>(r), cell);
      }
    }
  }
  // origin is already in global order (types in order), so the running index is the global id.
  const vtkIdType m = static_cast<vtkIdType>(origin.size());
  if (!ghosts.empty())
  {
    // A ghost cell takes the values of the owned cell with the same global points.
    std::map<std::vector<vtkIdType>, vtkIdType> byPoints;
    const auto key = [&](int r, vtkIdType cell)
    {
      pieces[r]->GetCellPoints(cell, ids);
      std::vector<vtkIdType> k(static_cast<size_t>(ids->GetNumberOfIds()));
      for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i)
      {
        k[i] = A.pointOfRank[r][ids->GetId(i)];
      }
      std::sort(k.begin(), k.end());
      return k;
    };
    for (vtkIdType g = 0; g < m; ++g)
    {
      byPoints.emplace(key(origin[g].first, origin[g].second), g);
    }
    for (const auto& gc : ghosts)
    {
      const auto it = byPoints.find(key(gc.first, gc.second));
      A.cellOfRank[gc.first][gc.second] = it == byPoints.end() ? -1 : it->second;
    }
  }

  A.mesh = vtkSmartPointer<vtkPolyData>::New();
  A.mesh->SetPoints(points);
  A.mesh->SetVerts(cells[0]);
  A.mesh->SetLines(cells[1]);
  A.mesh->SetPolys(cells[2]);
  A.mesh->SetStrips(cells[3]);

  // ---- arrays: the ones the filter reads and the flags. Cell tuples go by cellOfRank, but
  // only owned cells (ghosts map to their owner, which has its own tuple).
  std::vector<std::vector<vtkIdType>> ownedCell(ranks);
  for (size_t r = 0; r < ranks; ++r)
  {
    ownedCell[r].assign(A.cellOfRank[r].size(), -1);
  }
  for (vtkIdType g = 0; g < m; ++g)
  {
    ownedCell[origin[g].first][origin[g].second] = g;
  }
  std::vector<ArrayChoice> names = arrays;
  for (const auto& piece : pieces)
  {
    for (int association = 0; association < 2; ++association)
    {
      vtkDataSetAttributes* data = association == 0 ? static_cast<vtkDataSetAttributes*>(piece->GetPointData())
                                                    : static_cast<vtkDataSetAttributes*>(piece->GetCellData());
      for (int a = 0; a < data->GetNumberOfArrays(); ++a)
      {
        const char* name = data->GetArrayName(a);
        const int assoc =
          association == 0 ? vtkDataObject::FIELD_ASSOCIATION_POINTS : vtkDataObject::FIELD_ASSOCIATION_CELLS;
        if (IsFlag(name) && std::find(names.begin(), names.end(), ArrayChoice(name, assoc)) == names.end())
        {
          names.emplace_back(name, assoc);
        }
      }
    }
  }
  for (const ArrayChoice& choice : names)
  {
    if (choice.first.empty() || choice.first == "None")
    {
      continue;
    }
    const bool onPoints = choice.second == vtkDataObject::FIELD_ASSOCIATION_POINTS;
    vtkDataSetAttributes* target = onPoints ? static_cast<vtkDataSetAttributes*>(A.mesh->GetPointData())
                                            : static_cast<vtkDataSetAttributes*>(A.mesh->GetCellData());
    if (target->GetAbstractArray(choice.first.c_str()))
    {
      continue; // listed twice
    }
    if (!AssembleArray(pieces,
          choice.first,
          onPoints ? 0 : 1,
          onPoints ? A.pointOfRank : ownedCell,
          onPoints ? n : m,
          target,
          error))
    {
      return false;
    }
  }
  return true;
}

/// This rank's flags of one selection node, evaluated on the local piece like serial
/// SelectedTriangles does on the whole mesh: per point for a point selection, else per cell.
/// A node limited to another process (PROCESS_ID) selects nothing here.
void AddFlags(vtkPolyData* input, vtkSelectionNode* node, const std::string& name, int rank, vtkPolyData* flags)
{
  const bool pointMode = node->GetFieldType() == vtkSelectionNode::POINT;
  const vtkIdType count = pointMode ? input->GetNumberOfPoints() : input->GetNumberOfCells();
  vtkNew<vtkUnsignedCharArray> values;
  values->SetName((name + (pointMode ? "P" : "C")).c_str());
  values->SetNumberOfTuples(count);
  values->Fill(0);
  (pointMode ? static_cast<vtkDataSetAttributes*>(flags->GetPointData())
             : static_cast<vtkDataSetAttributes*>(flags->GetCellData()))
    ->AddArray(values);
  vtkInformation* props = node->GetProperties();
  if (count == 0 || (props->Has(vtkSelectionNode::PROCESS_ID()) && props->Get(vtkSelectionNode::PROCESS_ID()) >= 0 &&
                      props->Get(vtkSelectionNode::PROCESS_ID()) != rank))
  {
    return;
  }
  // A standalone vtkExtractSelection runs as piece 0 and would drop a node of another
  // PROCESS_ID: the node applies to this rank, so drop the property.
  vtkNew<vtkSelectionNode> copy;
  copy->ShallowCopy(node);
  copy->GetProperties()->Remove(vtkSelectionNode::PROCESS_ID());
  vtkNew<vtkSelection> single;
  single->AddNode(copy);
  vtkNew<vtkPolyData> shallow;
  shallow->ShallowCopy(input);
  vtkNew<vtkExtractSelection> extract;
  extract->SetInputData(0, shallow);
  extract->SetInputData(1, single);
  extract->PreserveTopologyOn();
  extract->Update();
  vtkDataSet* marked = vtkDataSet::SafeDownCast(extract->GetOutputDataObject(0));
  if (!marked)
  {
    return;
  }
  vtkDataArray* cells = marked->GetCellData()->GetArray("vtkInsidedness");
  vtkDataArray* points = marked->GetPointData()->GetArray("vtkInsidedness");
  if (pointMode)
  {
    for (vtkIdType p = 0; points && p < count; ++p)
    {
      values->SetValue(p, points->GetTuple1(p) > 0 ? 1 : 0);
    }
    return;
  }
  if (cells)
  {
    for (vtkIdType c = 0; c < count; ++c)
    {
      values->SetValue(c, cells->GetTuple1(c) > 0 ? 1 : 0);
    }
  }
  else if (points)
  {
    // As SelectedTriangles: a cell whose points are all selected.
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < count; ++c)
    {
      input->GetCellPoints(c, ids);
      bool all = ids->GetNumberOfIds() > 0;
      for (vtkIdType k = 0; all && k < ids->GetNumberOfIds(); ++k)
      {
        all = points->GetTuple1(ids->GetId(k)) > 0;
      }
      values->SetValue(c, all ? 1 : 0);
    }
  }
}

/// Rank 0: the global selection from the assembled flags "<prefix><node>P|C" (removed from
/// the mesh): one INDICES node per input node, of global point or cell ids.
vtkSmartPointer<vtkSelection> GlobalSelection(vtkPolyData* mesh, const std::string& prefix)
{
  auto selection = vtkSmartPointer<vtkSelection>::New();
  for (int node = 0;; ++node)
  {
    const std::string name = prefix + std::to_string(node);
    vtkDataArray* points = mesh->GetPointData()->GetArray((name + "P").c_str());
    vtkDataArray* cells = mesh->GetCellData()->GetArray((name + "C").c_str());
    if (!points && !cells)
    {
      // A node every rank left empty still has its (empty) array unless no rank has data.
      break;
    }
    vtkNew<vtkSelectionNode> global;
    global->SetContentType(vtkSelectionNode::INDICES);
    global->SetFieldType(points ? vtkSelectionNode::POINT : vtkSelectionNode::CELL);
    vtkDataArray* flags = points ? points : cells;
    vtkNew<vtkIdTypeArray> ids;
    for (vtkIdType i = 0; i < flags->GetNumberOfTuples(); ++i)
    {
      if (flags->GetTuple1(i) != 0)
      {
        ids->InsertNextValue(i);
      }
    }
    global->SetSelectionList(ids);
    selection->AddNode(global);
    mesh->GetPointData()->RemoveArray((name + "P").c_str());
    mesh->GetCellData()->RemoveArray((name + "C").c_str());
  }
  return selection;
}

/// An information vector holding one data object (the shape RequestData reads).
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
} // namespace

bool IsParallel(vtkMultiProcessController* controller)
{
  return controller && controller->GetNumberOfProcesses() > 1;
}

bool GatherMesh(vtkObject* self,
  vtkMultiProcessController* controller,
  vtkPolyData* input,
  const std::vector<ArrayChoice>& arrays,
  vtkPolyData* flags,
  bool localOk,
  Assembly& A)
{
  vtkLogScopeF(TRACE, "parallel: gather the pieces to rank 0");
  const std::vector<vtkIdType> gids = [&]()
  {
    vtkLogScopeF(TRACE, "global point ids");
    return GlobalPointIds(controller, input);
  }();
  vtkNew<vtkPolyData> piece;
  A.localPoints = input ? input->GetNumberOfPoints() : 0;
  A.localCells = input ? input->GetNumberOfCells() : 0;
  if (input && A.localPoints > 0)
  {
    piece->SetPoints(input->GetPoints());
    piece->SetVerts(input->GetVerts());
    piece->SetLines(input->GetLines());
    piece->SetPolys(input->GetPolys());
    piece->SetStrips(input->GetStrips());
    vtkNew<vtkIdTypeArray> ids;
    ids->SetName(GlobalIdName);
    ids->SetNumberOfTuples(A.localPoints);
    std::copy(gids.begin(), gids.end(), ids->GetPointer(0));
    piece->GetPointData()->AddArray(ids);
    for (const ArrayChoice& choice : arrays)
    {
      const bool onPoints = choice.second == vtkDataObject::FIELD_ASSOCIATION_POINTS;
      vtkDataSetAttributes* from = onPoints ? static_cast<vtkDataSetAttributes*>(input->GetPointData())
                                            : static_cast<vtkDataSetAttributes*>(input->GetCellData());
      vtkDataSetAttributes* to = onPoints ? static_cast<vtkDataSetAttributes*>(piece->GetPointData())
                                          : static_cast<vtkDataSetAttributes*>(piece->GetCellData());
      if (vtkDataArray* a = from->GetArray(choice.first.c_str()))
      {
        to->AddArray(a);
      }
    }
    if (vtkUnsignedCharArray* ghost = input->GetCellGhostArray())
    {
      piece->GetCellData()->AddArray(ghost);
    }
    if (flags)
    {
      for (int a = 0; a < flags->GetPointData()->GetNumberOfArrays(); ++a)
      {
        piece->GetPointData()->AddArray(flags->GetPointData()->GetArray(a));
      }
      for (int a = 0; a < flags->GetCellData()->GetNumberOfArrays(); ++a)
      {
        piece->GetCellData()->AddArray(flags->GetCellData()->GetArray(a));
      }
    }
  }
  vtkNew<vtkIntArray> status;
  status->SetName(StatusName);
  status->InsertNextValue(localOk ? 1 : 0);
  piece->GetFieldData()->AddArray(status);

  std::vector<vtkSmartPointer<vtkDataObject>> received;
  {
    vtkLogScopeF(TRACE, "Gather");
    controller->Gather(piece, received, 0);
  }
  int ok = 1;
  if (controller->GetLocalProcessId() == 0)
  {
    std::vector<vtkSmartPointer<vtkPolyData>> pieces;
    for (size_t r = 0; r < received.size(); ++r)
    {
      auto* p = vtkPolyData::SafeDownCast(received[r]);
      vtkIntArray* s = p ? vtkIntArray::SafeDownCast(p->GetFieldData()->GetArray(StatusName)) : nullptr;
      if (!s || s->GetValue(0) != 1)
      {
        // That rank reported its own error (or its piece did not arrive).
        if (!p)
        {
          vtkErrorWithObjectMacro(self, "The piece of " << Rank(static_cast<int>(r)) << " did not arrive on rank 0.");
        }
        ok = 0;
        continue;
      }
      pieces.emplace_back(p);
    }
    std::string error;
    if (ok && !Assemble(pieces, arrays, A, error))
    {
      ok = 0;
    }
    if (ok)
    {
      vtkLogF(TRACE,
        "parallel: global mesh of %lld points, %lld cells from %d ranks",
        static_cast<long long>(A.mesh->GetNumberOfPoints()),
        static_cast<long long>(A.mesh->GetNumberOfCells()),
        static_cast<int>(received.size()));
    }
    if (!ok && !error.empty())
    {
      vtkErrorWithObjectMacro(self, "Parallel input: " << error);
      ok = 0;
    }
    if (!ok)
    {
      A.mesh = nullptr;
    }
  }
  controller->Broadcast(&ok, 1, 0);
  return ok == 1;
}

bool ScatterResult(vtkMultiProcessController* controller,
  const Assembly& A,
  vtkPolyData* globalOut,
  bool ok,
  bool withPoints,
  vtkPolyData* output)
{
  vtkLogScopeF(TRACE, "parallel: scatter the results");
  const int rank = controller->GetLocalProcessId();
  const int ranks = controller->GetNumberOfProcesses();
  struct Field
  {
    int association; // 0 points, 1 cells
    std::string name;
    int type;
    int components;
  };
  std::vector<Field> fields;
  std::vector<vtkDataArray*> sources;
  vtkMultiProcessStream header;
  if (rank == 0)
  {
    header << (ok ? 1 : 0) << (withPoints ? 1 : 0);
    if (ok)
    {
      for (int association = 0; association < 2; ++association)
      {
        vtkDataSetAttributes* out = association == 0 ? static_cast<vtkDataSetAttributes*>(globalOut->GetPointData())
                                                     : static_cast<vtkDataSetAttributes*>(globalOut->GetCellData());
        vtkDataSetAttributes* in = association == 0 ? static_cast<vtkDataSetAttributes*>(A.mesh->GetPointData())
                                                    : static_cast<vtkDataSetAttributes*>(A.mesh->GetCellData());
        for (int a = 0; a < out->GetNumberOfArrays(); ++a)
        {
          vtkDataArray* array = out->GetArray(a);
          if (!array || !array->GetName() || in->GetAbstractArray(array->GetName()) == array)
          {
            continue; // passed through: the rank's own input has it
          }
          fields.push_back({ association, array->GetName(), array->GetDataType(), array->GetNumberOfComponents() });
          sources.push_back(array);
        }
      }
      header << static_cast<int>(fields.size());
      for (const Field& f : fields)
      {
        header << f.association << f.name << f.type << f.components;
      }
    }
  }
  controller->Broadcast(header, 0);
  int okFlag = 0, pointsFlag = 0;
  header >> okFlag >> pointsFlag;
  if (!okFlag)
  {
    return false;
  }
  if (rank != 0)
  {
    int count = 0;
    header >> count;
    fields.resize(static_cast<size_t>(count));
    for (Field& f : fields)
    {
      header >> f.association >> f.name >> f.type >> f.components;
    }
  }
  const auto lengthOf = [&](vtkIdType np, vtkIdType nc)
  {
    vtkIdType length = pointsFlag ? 3 * np : 0;
    for (const Field& f : fields)
    {
      length += static_cast<vtkIdType>(f.components) * (f.association == 0 ? np : nc);
    }
    return length;
  };
  std::vector<double> send;
  std::vector<vtkIdType> lengths(static_cast<size_t>(ranks), 0), offsets(static_cast<size_t>(ranks), 0);
  if (rank == 0)
  {
    vtkPoints* points = globalOut->GetPoints();
    for (int r = 0; r < ranks; ++r)
    {
      const std::vector<vtkIdType>& pointOf = A.pointOfRank[r];
      const std::vector<vtkIdType>& cellOf = A.cellOfRank[r];
      offsets[r] = static_cast<vtkIdType>(send.size());
      if (pointsFlag)
      {
        for (vtkIdType g : pointOf)
        {
          double x[3];
          points->GetPoint(g, x);
          send.insert(send.end(), x, x + 3);
        }
      }
      for (size_t f = 0; f < fields.size(); ++f)
      {
        const std::vector<vtkIdType>& index = fields[f].association == 0 ? pointOf : cellOf;
        for (vtkIdType g : index)
        {
          for (int c = 0; c < fields[f].components; ++c)
          {
            send.push_back(g >= 0 ? sources[f]->GetComponent(g, c) : 0.0);
          }
        }
      }
      lengths[r] = static_cast<vtkIdType>(send.size()) - offsets[r];
    }
  }
  const vtkIdType np = A.localPoints, nc = A.localCells;
  std::vector<double> received(static_cast<size_t>(std::max<vtkIdType>(lengthOf(np, nc), 1)));
  controller->ScatterV(
    send.empty() ? nullptr : send.data(), received.data(), lengths.data(), offsets.data(), lengthOf(np, nc), 0);
  size_t at = 0;
  if (pointsFlag && output->GetPoints())
  {
    vtkNew<vtkPoints> points;
    points->SetDataType(output->GetPoints()->GetDataType());
    points->SetNumberOfPoints(np);
    for (vtkIdType p = 0; p < np; ++p, at += 3)
    {
      points->SetPoint(p, &received[at]);
    }
    output->SetPoints(points);
  }
  for (const Field& f : fields)
  {
    vtkSmartPointer<vtkDataArray> array = vtk::TakeSmartPointer(vtkDataArray::CreateDataArray(f.type));
    array->SetName(f.name.c_str());
    array->SetNumberOfComponents(f.components);
    const vtkIdType count = f.association == 0 ? np : nc;
    array->SetNumberOfTuples(count);
    for (vtkIdType i = 0; i < count; ++i)
    {
      for (int c = 0; c < f.components; ++c)
      {
        array->SetComponent(i, c, received[at++]);
      }
    }
    (f.association == 0 ? static_cast<vtkDataSetAttributes*>(output->GetPointData())
                        : static_cast<vtkDataSetAttributes*>(output->GetCellData()))
      ->AddArray(array);
  }
  return true;
}

int DeformState::Execute(vtkObject* self,
  vtkMultiProcessController* controller,
  vtkPolyData* input,
  vtkSelection* selection,
  vtkSelection* region,
  const std::vector<ArrayChoice>& arrays,
  bool changed,
  const DeformSteps& steps,
  vtkPolyData* output,
  bool& valid,
  int& numAnchors)
{
  const int rank = controller->GetLocalProcessId();
  // ---- the cache decision is collective: re-prepare if any rank's key changed
  int mine = changed ? 1 : 0, any = 0;
  controller->AllReduce(&mine, &any, 1, vtkCommunicator::MAX_OP);
  if (any)
  {
    valid = false;
    // Selections are converted on each rank (their ids are per process), as flags.
    vtkNew<vtkPolyData> flags;
    const auto addAll = [&](vtkSelection* s, const char* prefix)
    {
      for (unsigned int node = 0; s && node < s->GetNumberOfNodes(); ++node)
      {
        AddFlags(input, s->GetNode(node), std::string(FlagPrefix) + prefix + std::to_string(node), rank, flags);
      }
    };
    addAll(selection, "S");
    addAll(region, "R");
    int status = GatherMesh(self, controller, input, arrays, flags, true, this->Mesh) ? 1 : 0;
    if (rank == 0 && status)
    {
      this->Selection = selection ? GlobalSelection(this->Mesh.mesh, std::string(FlagPrefix) + "S") : nullptr;
      this->Region = region ? GlobalSelection(this->Mesh.mesh, std::string(FlagPrefix) + "R") : nullptr;
      auto in0 = Holding(this->Mesh.mesh), in1 = Holding(this->Selection), in2 = Holding(this->Region);
      vtkInformationVector* inputs[3] = { in0, in1, in2 };
      if (!steps.prepare(this->Mesh.mesh, this->Selection, inputs))
      {
        status = steps.aborted() ? 2 : 0;
      }
    }
    int message[2] = { status, numAnchors };
    controller->Broadcast(message, 2, 0);
    numAnchors = message[1];
    if (message[0] != 1)
    {
      output->Initialize();
      if (message[0] == 0 && rank != 0)
      {
        vtkErrorWithObjectMacro(self,
          "MaterialDeform failed on another rank (rank 0, or the rank whose error precedes this one, says why); no "
          "output on rank "
            << rank << ".");
      }
      return message[0] == 2 ? 1 : 0;
    }
    valid = true;
  }

  // ---- blend + back-substitution on rank 0, then each rank's points and cell fields
  vtkNew<vtkPolyData> globalOut;
  bool ok = true;
  if (rank == 0)
  {
    vtkLogScopeF(TRACE, "parallel: deform on rank 0");
    ok = steps.deform(this->Mesh.mesh, globalOut);
  }
  output->ShallowCopy(input);
  if (!ScatterResult(controller, this->Mesh, globalOut, ok, true, output))
  {
    output->Initialize();
    if (rank != 0)
    {
      vtkErrorWithObjectMacro(
        self, "The parallel solve failed on rank 0 (see its error); no output on rank " << rank << ".");
    }
    return 0;
  }
  return 1;
}

namespace
{
/// This rank's check of a pose piece against its reference piece (the pieces must be split
/// the same way: same local points and triangles). Empty string if it fits.
std::string CheckPosePiece(vtkPolyData* reference, vtkPolyData* pose)
{
  const vtkIdType np = reference ? reference->GetNumberOfPoints() : 0;
  const vtkIdType poseNp = pose ? pose->GetNumberOfPoints() : 0;
  std::ostringstream s;
  if (poseNp != np)
  {
    s << "has " << poseNp << " points on this rank, the reference's piece " << np
      << ": in parallel the reference and the poses must be split into the same pieces (same points and "
         "triangles on each rank, e.g. the same reader of .pvtp pieces).";
    return s.str();
  }
  if (np == 0)
  {
    return std::string();
  }
  vtkCellArray* a = reference->GetPolys();
  vtkCellArray* b = pose->GetPolys();
  if (a->GetNumberOfCells() != b->GetNumberOfCells() ||
      a->GetNumberOfConnectivityIds() != b->GetNumberOfConnectivityIds())
  {
    s << "has " << b->GetNumberOfCells() << " polygons on this rank, the reference's piece " << a->GetNumberOfCells()
      << ": poses need the reference's points and triangles, split the same way.";
    return s.str();
  }
  vtkNew<vtkIdList> ia, ib;
  for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
  {
    a->GetCellAtId(c, ia);
    b->GetCellAtId(c, ib);
    bool same = ia->GetNumberOfIds() == ib->GetNumberOfIds();
    for (vtkIdType k = 0; same && k < ia->GetNumberOfIds(); ++k)
    {
      same = ia->GetId(k) == ib->GetId(k);
    }
    if (!same)
    {
      s << "differs from the reference in local polygon " << c
        << " of this rank's piece: poses need the reference's triangles, split the same way.";
      return s.str();
    }
  }
  return std::string();
}

/// Port 1 on one rank: the edges of its own triangles, each once (sorted by local point pair);
/// a value is the mean of the per-face-edge values of the rank's faces on that edge (equal to
/// the serial mean of the edge's dual edges when all its faces are on the rank, always on a
/// manifold or boundary edge).
void LocalEdges(vtkPolyData* output, vtkPolyData* edges)
{
  std::vector<vtkDataArray*> fields;
  for (const char* name : { "BendingStiffness", "BendingStiffnessX", "BendingStiffnessY", "BendingStiffnessZ" })
  {
    vtkDataArray* a = output->GetCellData()->GetArray(name);
    if (a && a->GetNumberOfComponents() == 3)
    {
      fields.push_back(a);
    }
  }
  const vtkIdType offset = output->GetNumberOfVerts() + output->GetNumberOfLines();
  std::map<std::pair<vtkIdType, vtkIdType>, std::pair<std::vector<double>, int>> sums;
  vtkCellArray* polys = output->GetPolys();
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < polys->GetNumberOfCells(); ++c)
  {
    polys->GetCellAtId(c, ids);
    if (ids->GetNumberOfIds() != 3)
    {
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      const vtkIdType a = ids->GetId(k), b = ids->GetId((k + 1) % 3);
      auto& entry = sums[{ std::min(a, b), std::max(a, b) }];
      entry.first.resize(fields.size(), 0.0);
      for (size_t f = 0; f < fields.size(); ++f)
      {
        entry.first[f] += fields[f]->GetComponent(offset + c, k);
      }
      ++entry.second;
    }
  }
  vtkNew<vtkCellArray> lines;
  std::vector<vtkSmartPointer<vtkDoubleArray>> values;
  for (vtkDataArray* f : fields)
  {
    auto v = vtkSmartPointer<vtkDoubleArray>::New();
    v->SetName(f->GetName());
    v->SetNumberOfTuples(static_cast<vtkIdType>(sums.size()));
    values.push_back(v);
  }
  vtkIdType e = 0;
  for (const auto& entry : sums)
  {
    const vtkIdType pts[2] = { entry.first.first, entry.first.second };
    lines->InsertNextCell(2, pts);
    for (size_t f = 0; f < fields.size(); ++f)
    {
      values[f]->SetValue(e, entry.second.first[f] / entry.second.second);
    }
    ++e;
  }
  edges->SetPoints(output->GetPoints());
  edges->SetLines(lines);
  for (auto& v : values)
  {
    edges->GetCellData()->AddArray(v);
  }
  if (vtkDataArray* pointBending = output->GetPointData()->GetArray("BendingStiffness"))
  {
    edges->GetPointData()->AddArray(pointBending);
  }
}
} // namespace

int LearnState::Execute(vtkObject* self,
  vtkMultiProcessController* controller,
  vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector,
  const std::function<int(vtkInformation*, vtkInformationVector**, vtkInformationVector*)>& serial,
  Members M)
{
  const int rank = controller->GetLocalProcessId();
  vtkPolyData* reference = vtkPolyData::GetData(inputVector[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(outputVector, 0);
  vtkPolyData* edges = vtkPolyData::GetData(outputVector, 1);
  const int steps = vtkMaterialDeformDetail::NumberOfTimeSteps(inputVector[1]);
  const int connections = inputVector[1]->GetNumberOfInformationObjects();
  const bool firstPass = steps == 0 || M.currentTimeIndex == 0;
  // Ends the sequence on every rank (the serial filter's stop(false)).
  const auto fail = [&](const char* what)
  {
    request->Remove(SDDP::CONTINUE_EXECUTING());
    M.currentTimeIndex = 0;
    M.inSequence = false;
    M.posesLearned = 0;
    output->Initialize();
    edges->Initialize();
    if (what)
    {
      vtkErrorWithObjectMacro(self, << what << " (rank " << rank << "); no output.");
    }
    return 0;
  };
  if (firstPass)
  {
    output->Initialize();
    edges->Initialize();
    if (!GatherMesh(self, controller, reference, {}, nullptr, true, this->Reference))
    {
      return fail(rank == 0 ? nullptr : "LearnStiffness: gathering the reference mesh failed (see rank 0)");
    }
  }

  // ---- this pass's poses: checked against the reference piece on each rank, then gathered
  std::vector<int> passPoses;
  if (steps > 0)
  {
    passPoses.push_back(M.currentTimeIndex);
  }
  else
  {
    for (int c = 0; c < connections; ++c)
    {
      passPoses.push_back(c);
    }
  }
  std::vector<vtkSmartPointer<vtkPolyData>> globalPoses;
  for (int index : passPoses)
  {
    vtkPolyData* pose = vtkPolyData::GetData(inputVector[1], steps > 0 ? 0 : index);
    const std::string problem = CheckPosePiece(reference, pose);
    int mine = problem.empty() ? 1 : 0, all = 0;
    if (!problem.empty())
    {
      vtkErrorWithObjectMacro(self, "Pose " << index << " (rank " << rank << "): " << problem);
    }
    controller->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
    if (!all)
    {
      return fail(problem.empty() ? "LearnStiffness: a pose does not fit the reference on another rank" : nullptr);
    }
    const vtkIdType np = this->Reference.localPoints;
    std::vector<double> coords(static_cast<size_t>(3 * np));
    for (vtkIdType p = 0; p < np; ++p)
    {
      pose->GetPoint(p, &coords[3 * p]);
    }
    std::vector<vtkIdType> lengths, offsets;
    std::vector<double> received;
    if (rank == 0)
    {
      for (const auto& points : this->Reference.pointOfRank)
      {
        offsets.push_back(lengths.empty() ? 0 : offsets.back() + lengths.back());
        lengths.push_back(3 * static_cast<vtkIdType>(points.size()));
      }
      received.resize(static_cast<size_t>(std::max<vtkIdType>(offsets.back() + lengths.back(), 1)));
    }
    controller->GatherV(coords.empty() ? nullptr : coords.data(),
      received.empty() ? nullptr : received.data(),
      3 * np,
      lengths.empty() ? nullptr : lengths.data(),
      offsets.empty() ? nullptr : offsets.data(),
      0);
    if (rank == 0)
    {
      auto global = vtkSmartPointer<vtkPolyData>::New();
      global->CopyStructure(this->Reference.mesh);
      vtkNew<vtkPoints> points;
      points->SetDataTypeToDouble();
      points->SetNumberOfPoints(this->Reference.mesh->GetNumberOfPoints());
      for (size_t r = 0; r < this->Reference.pointOfRank.size(); ++r)
      {
        const auto& pointOf = this->Reference.pointOfRank[r];
        for (size_t p = 0; p < pointOf.size(); ++p)
        {
          points->SetPoint(pointOf[p], &received[offsets[r] + 3 * p]);
        }
      }
      global->SetPoints(points);
      globalPoses.push_back(global);
    }
  }

  // ---- rank 0 runs the serial pass on the global reference and poses; the others mirror it
  int message[6] = { 0, 0, 0, 0, 0, 0 };
  if (rank == 0)
  {
    auto in0 = Holding(this->Reference.mesh);
    auto in1 = vtkSmartPointer<vtkInformationVector>::New();
    for (size_t c = 0; c < globalPoses.size(); ++c)
    {
      vtkNew<vtkInformation> info;
      info->Set(vtkDataObject::DATA_OBJECT(), globalPoses[c]);
      if (steps > 0)
      {
        info->CopyEntry(inputVector[1]->GetInformationObject(0), SDDP::TIME_STEPS());
      }
      in1->Append(info);
    }
    vtkInformationVector* inputs[2] = { in0, in1 };
    vtkNew<vtkInformationVector> outputs;
    for (vtkPolyData* out : { this->GlobalOutput.GetPointer(), this->GlobalEdges.GetPointer() })
    {
      vtkNew<vtkInformation> info;
      info->Set(vtkDataObject::DATA_OBJECT(), out);
      outputs->Append(info);
    }
    message[0] = serial(request, inputs, outputs);
    message[1] = request->Has(SDDP::CONTINUE_EXECUTING()) ? request->Get(SDDP::CONTINUE_EXECUTING()) : 0;
    message[2] = M.currentTimeIndex;
    message[3] = M.inSequence ? 1 : 0;
    message[4] = M.posesLearned;
    message[5] = (message[0] == 1 && !message[1] && this->GlobalOutput->GetNumberOfPoints() > 0) ? 1 : 0;
  }
  controller->Broadcast(message, 6, 0);
  if (message[1])
  {
    request->Set(SDDP::CONTINUE_EXECUTING(), message[1]);
  }
  else
  {
    request->Remove(SDDP::CONTINUE_EXECUTING());
  }
  M.currentTimeIndex = message[2];
  M.inSequence = message[3] != 0;
  M.posesLearned = message[4];
  if (message[0] != 1)
  {
    return fail(rank == 0 ? nullptr : "LearnStiffness failed on rank 0 (see its error)");
  }
  if (message[1])
  {
    return 1; // the next time step
  }
  if (!message[5])
  {
    output->Initialize(); // aborted
    edges->Initialize();
    return 1;
  }

  // ---- all poses seen: each rank's reference piece with its learned fields
  if (reference)
  {
    output->ShallowCopy(reference);
  }
  if (!ScatterResult(controller, this->Reference, this->GlobalOutput, true, false, output))
  {
    return fail("LearnStiffness: sending the learned fields failed");
  }
  if (rank == 0)
  {
    this->GlobalOutput->Initialize(); // the global copy is not kept
    this->GlobalEdges->Initialize();
  }
  if (output->GetNumberOfPoints() > 0)
  {
    LocalEdges(output, edges);
  }
  return 1;
}
} // namespace vtkMaterialDeformParallel
