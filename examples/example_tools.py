"""What every example shares: the command line, loading the plugin, numpy meshes as pipeline
sources, reading results back, side-by-side pictures with captions, checks."""
import argparse
import os
import sys

import numpy as np
from paraview import servermanager as sm
from paraview import simple
from vtkmodules.numpy_interface import dataset_adapter as dsa
from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

HERE = os.path.dirname(os.path.abspath(__file__))


def setup(description):
    """Parses --plugin / --output, loads the plugin, returns the output directory."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--plugin", help="MaterialDeformation.so (default: loaded through PV_PLUGIN_PATH)")
    parser.add_argument("--output", default=os.path.join(HERE, "output"), help="directory for .vtp and .png")
    args = parser.parse_args()
    if args.plugin:
        simple.LoadPlugin(os.path.abspath(args.plugin), remote=False)
    if not hasattr(simple, "MaterialDeform"):
        sys.exit("MaterialDeformation is not loaded: pass --plugin PATH/MaterialDeformation.so or set PV_PLUGIN_PATH")
    os.makedirs(args.output, exist_ok=True)
    return args.output


def source(V, F, point_arrays=None, cell_arrays=None):
    """A pipeline source holding the triangle mesh (V, F) and the given numpy arrays."""
    mesh = vtkPolyData()
    points = vtkPoints()
    points.SetData(numpy_to_vtk(np.ascontiguousarray(V, dtype=float), deep=1))
    mesh.SetPoints(points)
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtkIdTypeArray(np.arange(0, 3 * len(F) + 1, 3, dtype=np.int64), deep=1),
                  numpy_to_vtkIdTypeArray(np.ascontiguousarray(F, dtype=np.int64).ravel(), deep=1))
    mesh.SetPolys(cells)
    wrapped = dsa.WrapDataObject(mesh)
    for name, values in (point_arrays or {}).items():
        wrapped.PointData.append(np.ascontiguousarray(values), name)
    for name, values in (cell_arrays or {}).items():
        wrapped.CellData.append(np.ascontiguousarray(values), name)
    producer = simple.PVTrivialProducer()
    producer.GetClientSideObject().SetOutput(mesh)
    producer.UpdatePipeline()
    return producer


def fetch(proxy):
    """The proxy's output as a wrapped vtkPolyData (numpy access)."""
    proxy.UpdatePipeline()
    return dsa.WrapDataObject(sm.Fetch(proxy))


def points(proxy):
    return np.array(fetch(proxy).Points, dtype=float)


def save(proxy, directory, name):
    # Binary, not appended: appended XML from this VTK does not read back (vtk/vtk#19258).
    path = os.path.join(directory, name)
    simple.SaveData(path, proxy=proxy, DataMode="Binary")
    return path


def cell_selection(cells):
    """An ID selection of the given cells; each edge-connected patch becomes one anchor,
    numbered by its smallest cell id."""
    return simple.IDSelectionSource(IDs=[v for c in np.asarray(cells).ravel() for v in (0, int(c))],
                                    FieldType="CELL")


class Panel:
    """One picture panel: a proxy, its caption, what colors it (an (association, array) pair,
    a component), whether it shows the color legend (True: at the bottom, or a ParaView
    window location) and, optionally, its own camera direction and up vector."""

    def __init__(self, proxy, caption, color=None, component=None, legend=False, direction=None, up=None):
        self.proxy, self.caption, self.color, self.component = proxy, caption, color, component
        self.legend, self.direction, self.up = legend, direction, up


def picture(path, panels, luts, rows=1, size=(900, 450), direction=(0, 0, 1), up=(0, 1, 0), margin=1.15,
            font_size=11):
    """Renders the panels in a rows x columns grid with one shared scale (parallel projection:
    the same length is the same number of pixels in every panel) and saves the PNG.
    luts: array name -> (preset, range, log scale); direction, up: the camera of the panels
    that do not set their own."""
    columns = -(-len(panels) // rows)
    width, height = size[0] / columns, size[1] / rows
    # One scale for all panels: the largest half-extent any panel needs.
    cameras = []
    for panel in panels:
        d = np.asarray(panel.direction or direction, float)
        d /= np.linalg.norm(d)
        right = np.cross(np.asarray(panel.up or up, float), d)
        right /= np.linalg.norm(right)
        b = np.array(fetch(panel.proxy).GetBounds()).reshape(3, 2)
        corners = np.array(np.meshgrid(*b, indexing="ij")).reshape(3, -1).T
        u, v = corners @ right, corners @ np.cross(d, right)
        cameras.append((corners.mean(axis=0), d, np.cross(d, right),
                        max(0.5 * (v.max() - v.min()), 0.5 * (u.max() - u.min()) * height / width)))
    scale = margin * max(c[3] for c in cameras)

    layout = simple.CreateLayout(os.path.basename(path))
    split_grid(layout, rows, columns)
    for k, (panel, (centre, d, true_up, _)) in enumerate(zip(panels, cameras)):
        view = simple.CreateView("RenderView")
        view.OrientationAxesVisibility = 0
        view.UseColorPaletteForBackground = 0
        view.Background = [1, 1, 1]
        simple.AssignViewToLayout(view=view, layout=layout, hint=grid_cell(k // columns, k % columns, rows, columns))
        rep = simple.Show(panel.proxy, view)
        rep.Specular = 0.2
        if panel.color:
            simple.ColorBy(rep, panel.color)
            if panel.component is not None:
                rep.LookupTable.VectorMode = "Component"
                rep.LookupTable.VectorComponent = panel.component
            if panel.legend:
                legend = simple.GetScalarBar(rep.LookupTable, view)
                legend.Title, legend.ComponentTitle = panel.color[1], ""
                legend.TitleColor = legend.LabelColor = [0, 0, 0]
                legend.TitleFontSize = legend.LabelFontSize = 11
                legend.Orientation = "Horizontal"
                legend.WindowLocation = "Lower Center" if panel.legend is True else panel.legend
                legend.ScalarBarLength = 0.6 if panel.legend is True else 0.25
                legend.ScalarBarThickness = 10
                legend.AutomaticLabelFormat, legend.RangeLabelFormat = 0, "%.3g"
                legend.DrawTickLabels = 0
                rep.SetScalarBarVisibility(view, True)
        else:
            rep.ColorArrayName = ["POINTS", ""]
            rep.AmbientColor = rep.DiffuseColor = [0.85, 0.85, 0.8]
        caption = simple.Show(simple.Text(Text=panel.caption), view)
        caption.Color = [0, 0, 0]
        caption.FontSize = font_size
        caption.WindowLocation = "Upper Center"
        view.CameraFocalPoint = list(centre)
        view.CameraPosition = list(centre + 100 * scale * d)
        view.CameraViewUp = list(true_up)
        view.CameraParallelProjection = 1
        view.CameraParallelScale = scale
    # After ColorBy, which rescales a new color map to the data.
    for name, (preset, value_range, log) in luts.items():
        lut = simple.GetColorTransferFunction(name)
        lut.ApplyPreset(preset, True)
        lut.AutomaticRescaleRangeMode = "Never"
        lut.RescaleTransferFunction(*value_range)
        lut.UseLogScale = int(log)
    simple.SaveScreenshot(path, layout, ImageResolution=list(size))
    print("wrote", path)


def split_grid(layout, rows, columns):
    """Splits the layout into rows x columns equal cells (rows first, then each row)."""
    def split(cell, count, horizontal):
        # A binary split tree: cell c has children 2c + 1 (left/top) and 2c + 2.
        leaves = [cell]
        while count > 1:
            (layout.SplitHorizontal if horizontal else layout.SplitVertical)(cell, 1.0 / count)
            leaves[-1:] = [2 * cell + 1, 2 * cell + 2]
            cell, count = 2 * cell + 2, count - 1
        return leaves

    for row_cell in split(0, rows, False):
        split(row_cell, columns, True)


def grid_cell(row, column, rows, columns):
    """The layout cell index of (row, column) after split_grid."""
    def leaf(cell, index, count):
        for _ in range(index):
            cell = 2 * cell + 2
        return cell if index == count - 1 else 2 * cell + 1

    return leaf(leaf(0, row, rows), column, columns)


def cross_sections(V, length, count):
    """Point ids of the bar's lattice cross-sections x = i length / count, i = 0..count."""
    return [np.flatnonzero(np.isclose(V[:, 0], length * i / count)) for i in range(count + 1)]


def angle_about(axis, rest, deformed):
    """Best-fit rotation angle (radians) about the unit axis taking the rest points (about their
    centroid) to the deformed ones, both projected onto the plane normal to the axis."""
    axis = np.asarray(axis, float)
    r, d = rest - rest.mean(axis=0), deformed - deformed.mean(axis=0)
    r, d = r - np.outer(r @ axis, axis), d - np.outer(d @ axis, axis)
    return np.arctan2(np.sum(np.cross(r, d) @ axis), np.sum(r * d))


def rotation_vector(rest, deformed):
    """The best-fit rotation (Kabsch) from rest to deformed points, as a rotation vector."""
    H = (deformed - deformed.mean(axis=0)).T @ (rest - rest.mean(axis=0))
    U, _, Wt = np.linalg.svd(H)
    R = U @ np.diag([1, 1, np.sign(np.linalg.det(U @ Wt))]) @ Wt
    angle = np.arccos(np.clip(0.5 * (np.trace(R) - 1), -1, 1))
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return angle * axis / max(np.linalg.norm(axis), 1e-300)


failures = []


def check(condition, what):
    """Prints the check; the example exits non-zero at finish() if any failed."""
    print(("ok   " if condition else "FAIL ") + what)
    if not condition:
        failures.append(what)


def finish():
    if failures:
        print(f"{len(failures)} check(s) failed")
        sys.exit(1)
    print("all checks passed")
