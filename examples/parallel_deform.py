"""Material Deform under MPI: run with `mpiexec -np N pvbatch parallel_deform.py --plugin ...`.
Each rank holds a piece of a sphere; the filter gathers the pieces, solves the whole mesh
once and gives every rank its own piece back, deformed (the tests in Testing/Parallel compare
it with a serial run). Asserted: the ranks' pieces together hold every cell, and it moved.
"""
import numpy as np
from paraview import servermanager as sm
from paraview import simple

import example_tools as tools

tools.setup(__doc__)
ranks = sm.vtkProcessModule.GetProcessModule().GetNumberOfLocalPartitions()
sphere = simple.Sphere(ThetaResolution=48, PhiResolution=48)
anchors = simple.IDSelectionSource(IDs=[0, 17, 0, 2000], FieldType="CELL")
d = simple.MaterialDeform(Input=sphere, Selection=anchors, PinnedAnchors=[0])
d.AnchorRotations = [0, 0, 1, 0, 1, 0, 0, 60]
d.UpdatePipeline()
cells = d.GetDataInformation().GetNumberOfCells()
rest = np.array(tools.fetch(sphere).Points)
X = np.array(tools.fetch(d).Points)
moved = np.abs(X - rest).max()
print(f"{ranks} ranks, {cells} cells in all, largest displacement {moved:.3g}")
tools.check(cells == sphere.GetDataInformation().GetNumberOfCells(), "the ranks' pieces hold every cell")
tools.check(moved > 0.1, "the sphere is deformed")
tools.finish()
