"""AnisotropicDeform: equals MaterialDeform with equal fields; principal-axes frame makes the
result rotate with the input; per-axis fields change the result; frame validation."""
import numpy as np

import MaterialDeformTesting as T

simple = T.load_plugin()
from paraview.simple import *  # noqa: E402,F401,F403

check = T.check
# An asymmetric blob (so its principal axes and their signs are well defined).
blob = T.add_array(Sphere(ThetaResolution=40, PhiResolution=40), 'unused', 'POINTS', "np.ones(n)")
blob.Script += """
P = X.copy()
P[:, 0] *= 3.0
P[:, 1] = 1.5 * P[:, 1] + 0.2 * P[:, 0] ** 2
P[:, 2] = P[:, 2] + 0.05 * P[:, 0] ** 3
from vtkmodules.util.numpy_support import numpy_to_vtk
pts = out.GetPoints().NewInstance()
pts.SetData(numpy_to_vtk(P, deep=1))
out.SetPoints(pts)
o.PointData.append(1.0 + P[:, 0] ** 2, 'Iso')
o.PointData.append(0.2 + np.abs(P[:, 0]), 'Sx')
o.PointData.append(1.0 + 0.5 * P[:, 1] ** 2, 'Sy')
o.PointData.append(np.stack([0.2 + np.abs(P[:, 0]), 1.0 + 0.5 * P[:, 1] ** 2, 5.0 + 0 * P[:, 2]], 1), 'Sxyz')
"""
ids = [0, 30, 0, 3000]


def make(proxy_type, source, rotations, **props):
    d = getattr(simple, proxy_type)(Input=source, Selection=IDSelectionSource(IDs=ids, FieldType='CELL'))
    d.AnchorRotations = rotations
    d.AnchorScales = [1.0, 1.3]
    d.PinnedAnchors = [0]
    for k, v in props.items():
        setattr(d, k, v)
    return d


def points(d):
    return np.array(T.fetch(d).Points, dtype=float)


rot = [0, 0, 1, 20, 1, 2, 0.5, 70]
Xi = points(make('MaterialDeform', blob, rot, BendingStiffness=['POINTS', 'Iso']))
Xa = points(make('AnisotropicDeform', blob, rot, BendingStiffness=['POINTS', 'Iso']))
scale = np.abs(Xi).max()
check(np.abs(Xi - Xa).max() <= 1e-9 * scale, "missing axis fields: equals MaterialDeform")
Xe = points(make('AnisotropicDeform', blob, rot, BendingStiffness=['POINTS', 'Iso'], BendingStiffnessX=['POINTS', 'Iso'],
                 BendingStiffnessY=['POINTS', 'Iso'], BendingStiffnessZ=['POINTS', 'Iso'],
                 AxesFrame=[0, 0.6, 0.8, 0, -0.8, 0.6, 1, 0, 0]))
check(np.abs(Xi - Xe).max() <= 1e-9 * scale, "three equal fields, any frame: equals MaterialDeform (1e-9)")

d_an = make('AnisotropicDeform', blob, rot, BendingStiffnessX=['POINTS', 'Sx'], BendingStiffnessY=['POINTS', 'Sy'])
Xn = points(d_an)
check(np.abs(Xn - Xi).max() > 1e-3 * scale, "per-axis fields change the result")
Xxyz = points(make('AnisotropicDeform', blob, rot, BendingStiffnessXYZ=['POINTS', 'Sxyz']))
d_z5 = make('AnisotropicDeform', blob, rot, BendingStiffnessX=['POINTS', 'Sx'], BendingStiffnessY=['POINTS', 'Sy'],
            BendingStiffnessXYZ=['POINTS', 'Sxyz'])
check(np.abs(Xxyz - points(d_z5)).max() <= 1e-12 * scale, "BendingStiffnessXYZ components = separate X/Y arrays")

# Principal axes: rotating the input and the anchor rotations by Q rotates the output by Q.
Q_axis, Q_angle = np.array([0.3, -0.5, 0.8]), 47.0
a = Q_axis / np.linalg.norm(Q_axis)
th = np.radians(Q_angle)
K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
Q = np.eye(3) + np.sin(th) * K + (1 - np.cos(th)) * K @ K
# The input rotated by the exact matrix Q.
turned = T.add_array(blob, 'unused2', 'POINTS', "np.ones(n)")
turned.Script += f"""
Qm = np.array({Q.tolist()})
from vtkmodules.util.numpy_support import numpy_to_vtk
pts = out.GetPoints().NewInstance()
pts.SetData(numpy_to_vtk(X @ Qm.T, deep=1))
out.SetPoints(pts)
"""
props = dict(BendingStiffnessX=['POINTS', 'Sx'], BendingStiffnessY=['POINTS', 'Sy'], AxesFromPrincipalAxes=1)
rot_turned = []
for i in range(2):
    axis = np.array(rot[4 * i:4 * i + 3], dtype=float)
    rot_turned += list(Q @ axis) + [rot[4 * i + 3]]
X0 = points(make('AnisotropicDeform', blob, rot, **props))
X1 = points(make('AnisotropicDeform', turned, rot_turned, **props))
err = np.abs(X1 - X0 @ Q.T).max() / np.abs(X0).max()
check(err <= 1e-8, f"AxesFromPrincipalAxes: output rotates with the input (relative error {err:.2e})")
Xg0 = points(make('AnisotropicDeform', blob, rot, BendingStiffnessX=['POINTS', 'Sx'], BendingStiffnessY=['POINTS', 'Sy']))
Xg1 = points(make('AnisotropicDeform', turned, rot_turned, BendingStiffnessX=['POINTS', 'Sx'],
                  BendingStiffnessY=['POINTS', 'Sy']))
errg = np.abs(Xg1 - Xg0 @ Q.T).max() / np.abs(Xg0).max()
check(errg > 1e-4, f"a global frame is not rotation invariant (relative difference {errg:.2e})")

# Frame validation.
messages = T.Messages()
bad = make('AnisotropicDeform', blob, rot, AxesFrame=[1, 1, 0, 0, 1, 0, 0, 0, 1])
messages.watch(bad)
bad.UpdatePipeline()
check("AxesFrame is not orthonormal" in messages.take(), "a non-orthonormal AxesFrame is an error")
T.finish()
