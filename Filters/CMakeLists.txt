set(classes
  vtkAnisotropicDeform
  vtkLearnStiffness
  vtkMaterialDeform
  vtkPaintStiffness)
vtk_module_add_module(MaterialDeform::Filters
  CLASSES ${classes}
  SOURCES vtkMaterialDeformAdapter.cxx vtkMaterialDeformParallel.cxx
  PRIVATE_HEADERS vtkMaterialDeformAdapter.h vtkMaterialDeformParallel.h)
vtk_module_link(MaterialDeform::Filters PRIVATE MaterialDeformCore)
