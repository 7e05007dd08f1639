set(classes
  vtkAnisotropicDeform
  vtkLearnStiffness
  vtkMaterialDeform
  vtkPaintStiffness)
vtk_module_add_module(MaterialDeform::Filters
  CLASSES ${classes}
  SOURCES vtkMaterialDeformInternals.cxx vtkMaterialDeformParallel.cxx
  PRIVATE_HEADERS vtkMaterialDeformInternals.h vtkMaterialDeformParallel.h)
vtk_module_link(MaterialDeform::Filters PRIVATE MaterialDeformCore)
