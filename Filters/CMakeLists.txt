set(classes
  vtkMaterialDeform)
vtk_module_add_module(MaterialDeform::Filters
  CLASSES ${classes})
vtk_module_link(MaterialDeform::Filters PRIVATE MaterialDeformCore)
