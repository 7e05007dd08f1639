set(classes
  vtkAnisotropicDeform
  vtkLearnStiffness
  vtkMaterialDeform
  vtkPaintStiffness)
vtk_module_add_module(MaterialDeform::Filters
  CLASSES ${classes}
  SOURCES
    vtkMaterialDeformAdapter.cxx
    vtkMaterialDeformAdapterWeld.cxx
    vtkMaterialDeformAnchors.cxx
    vtkMaterialDeformFreeComponents.cxx
    vtkMaterialDeformSolve.cxx
    vtkMaterialDeformParallelGather.cxx
    vtkMaterialDeformParallelScatter.cxx
    vtkMaterialDeformParallelDeform.cxx
    vtkMaterialDeformParallelLearn.cxx
    vtkPaintStiffnessHelpers.cxx
  PRIVATE_HEADERS
    vtkMaterialDeformAdapter.h
    vtkMaterialDeformInternals.h
    vtkMaterialDeformParallel.h
    vtkMaterialDeformParallelMesh.h
    vtkPaintStiffnessHelpers.h)
vtk_module_link(MaterialDeform::Filters PRIVATE MaterialDeformCore)
