// Private to vtkMaterialDeform's implementation files (vtkMaterialDeform.cxx: properties, the
// cache and Prepare; vtkMaterialDeformAnchors.cxx: Prepare's anchor step;
// vtkMaterialDeformSolve.cxx: Deform): the filter's cached state.
#ifndef vtkMaterialDeformInternals_h
#define vtkMaterialDeformInternals_h

#include "vtkMaterialDeform.h"
#include "vtkMaterialDeformAdapter.h"

#include "DragSolver.h"
#include "MaterialDeformer.h"

#include <string>
#include <tuple>
#include <utility>
#include <vector>

struct vtkMaterialDeform::Internals
{
  struct Key
  {
    // The arrays the factorizations read, by (object, MTime). ParaView shallow-copies the
    // input on every execution (its own MTime changes), but the arrays stay the same objects
    // until upstream really changes; MTimes are global and monotonic, so no reuse aliasing.
    std::vector<std::pair<const void*, vtkMTimeType>> arrays;
    vtkSelection* selection = nullptr;
    vtkMTimeType selectionTime = 0;
    vtkSelection* region = nullptr;
    vtkMTimeType regionTime = 0;
    std::string anchorArray;
    std::vector<std::pair<std::string, int>> arrayChoices; // (name, association) per stiffness array
    std::vector<int> pinned;
    double merge = -1.0; // MergeTolerance, or -1 with MergePoints off
    int freeComponents = 0;
    int parallelSolver = 0; // the factors' kind (Gather: rank 0's, Distributed: MUMPS's)

    auto tie() const
    {
      return std::tie(arrays,
        selection,
        selectionTime,
        region,
        regionTime,
        anchorArray,
        arrayChoices,
        pinned,
        merge,
        freeComponents,
        parallelSolver);
    }
    bool operator==(const Key& o) const { return this->tie() == o.tie(); }
  };

  Key key;
  bool valid = false;
  mdcore::MaterialDeformer deformer;
  mdcore::DragSolver drag; ///< caches the functionals' rest data per preparation
  vtkMaterialDeformDetail::Triangulation tris;
  std::vector<mdcore::Attachment> follow; ///< FreeComponents = Follow: the components carried
  int numAnchors = 0;
  std::vector<std::string> prepareWarnings;
};

/// One execution of Deform: the anchors' transforms, the frame rotations are decomposed in,
/// the drag's result and the solved positions (#vertices by 3).
struct vtkMaterialDeform::Execution
{
  std::vector<mdcore::AnchorTransform> transforms;
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  mdcore::DragResult drag;
  mdcore::Points deformed;
};

#endif
