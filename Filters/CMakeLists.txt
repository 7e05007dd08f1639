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
# The distributed solve (Filters/Core/DistributedSolver.h) takes the controller's MPI_Comm.
if (MATERIALDEFORM_HAVE_MUMPS)
  vtk_module_link(MaterialDeform::Filters PRIVATE VTK::ParallelMPI)
  vtk_module_definitions(MaterialDeform::Filters PRIVATE MATERIALDEFORM_HAVE_MUMPS)
endif ()
