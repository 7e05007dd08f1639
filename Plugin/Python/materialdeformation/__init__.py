"""MaterialDeformation's VTK filters for plain VTK pipelines (no ParaView proxies).

    from materialdeformation import vtkMaterialDeform
    f = vtkMaterialDeform()
    f.SetInputData(mesh)
    f.SetInputConnection(1, selection.GetOutputPort())   # anchors: a vtkSelection on port 1
    f.SetAnchorRotation(0, 0, 0, 1, 90)                  # anchor 0: axis z, 90 degrees
    f.Update()

The same classes as the ParaView plugin's proxies use (the same library is loaded).
"""
# The wrapped module depends on vtkmodules' CommonExecutionModel and ParallelCore; importing it
# imports them.
from .vtkMaterialDeformFilters import (  # noqa: F401
    vtkAnisotropicDeform,
    vtkLearnStiffness,
    vtkMaterialDeform,
    vtkPaintStiffness,
)

__all__ = ["vtkMaterialDeform", "vtkAnisotropicDeform", "vtkLearnStiffness", "vtkPaintStiffness"]
