set(classes
  vtkAnisotropicDeform
  vtkLearnStiffness
  vtkMaterialDeform
  vtkPaintStiffness)
vtk_module_add_module(MaterialDeform::Filters
  CLASSES ${classes}
  SOURCES
    vtkMaterialDeformAdapter.cxx
    vtkMaterialDeformFreeComponents.cxx
    vtkMaterialDeformSolve.cxx
    vtkMaterialDeformParallelGather.cxx
    vtkMaterialDeformParallelScatter.cxx
    vtkMaterialDeformParallelDeform.cxx
    vtkMaterialDeformParallelLearn.cxx
  PRIVATE_HEADERS
    vtkMaterialDeformAdapter.h
    vtkMaterialDeformInternals.h
    vtkMaterialDeformParallel.h
    vtkMaterialDeformParallelMesh.h)
vtk_module_link(MaterialDeform::Filters PRIVATE MaterialDeformCore)
