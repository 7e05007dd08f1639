"""Paper Fig. 16: cloth with stiff letters. A flat sheet gets its stiffness from a texture:
the letters "VTK" rasterized into a 0..1 point array, mapped by Paint Stiffness (Source
Texture) onto stiffness 1 (cloth) to 1000 (letters). Both short edges are pinned and the
right one is turned by 180 degrees about the sheet's axis: the cloth twists and stretches,
the letters stay flat and rigid.

Measured and asserted: each face's strain (the largest |singular value - 1| of its in-plane
deformation gradient) over the letters and over the cloth, and the letters' flatness (the
largest angle between a letter face's normal and its letter's mean normal).

    pvpython --force-offscreen-rendering fig16_cloth_letters.py --plugin MaterialDeformation.so
"""
import numpy as np
from paraview import simple

import example_shapes as shapes
import example_tools as tools

LX, LY, NX, NY = 8.0, 2.4, 200, 60
TWIST = 180.0
ORIGIN, SPACING = 1.5, 2.0  # the first letter's left edge, the distance between letters

output = tools.setup(__doc__)
V, F = shapes.sheet(LX, LY, NX, NY)
letters = shapes.letter_texture(V, "VTK", origin=(ORIGIN, 0.5), height=1.4, stroke=0.16, spacing=SPACING)
x = V[F].mean(axis=1)[:, 0]
anchors = np.where(x < 0.1, 0, np.where(x > LX - 0.1, 1, -1)).astype(np.int32)
cloth = tools.source(V, F, point_arrays={"Letters": letters}, cell_arrays={"AnchorId": anchors})
textured = simple.PaintStiffness(Input=cloth, Source="Texture", TextureArray=["POINTS", "Letters"],
                                 TextureRange=[0.0, 1.0], StiffnessRange=[1.0, 1000.0])
plain = simple.PaintStiffness(Input=cloth, Value=1.0)

# Faces wholly inside a letter stroke, and the cloth well away from the letters.
in_letter = letters[F].min(axis=1) == 1.0
in_cloth = letters[F].max(axis=1) == 0.0
letter_of = np.where(in_letter, np.rint((x - ORIGIN - 0.5) / SPACING).astype(int), -1)  # the nearest letter


def twist(material):
    d = simple.MaterialDeform(Input=material, AnchorIdArray="AnchorId", PinnedAnchors=[0, 1])
    d.AnchorRotations = [1, 0, 0, 0, 1, 0, 0, TWIST]
    d.BendingStiffness = ["CELLS", "Stiffness"]
    d.ShearStiffness = ["CELLS", "Stiffness"]
    return d


def strain_and_flatness(d):
    X = tools.points(d)
    E = np.stack([V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]], axis=2)  # rest edges, #F x 3 x 2
    D = np.stack([X[F[:, 1]] - X[F[:, 0]], X[F[:, 2]] - X[F[:, 0]]], axis=2)
    # The singular values of the in-plane map D E+ are the square roots of eig((E'E)^-1 D'D).
    stretch = np.sqrt(np.linalg.eigvals(np.linalg.solve(E.transpose(0, 2, 1) @ E, D.transpose(0, 2, 1) @ D)).real)
    strain = np.abs(stretch - 1).max(axis=1)
    normal = np.cross(D[:, :, 0], D[:, :, 1])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    bend = 0.0
    for k in range(3):
        n = normal[letter_of == k]
        mean = n.mean(axis=0) / np.linalg.norm(n.mean(axis=0))
        bend = max(bend, np.degrees(np.arccos(np.clip(n @ mean, -1, 1))).max())
    return strain, bend


# Colored by the texture, so that the uniform sheet shows where its letters went.
letter = ("POINTS", "Letters")
panels = [tools.Panel(textured, "texture: stiffness 1 (cloth) to 1000 (letters)", letter)]
result = {}
for name, material in (("uniform", plain), ("stiff letters", textured)):
    d = twist(material)
    tools.save(d, output, f"fig16_{name.replace(' ', '_')}.vtp")
    strain, bend = strain_and_flatness(d)
    result[name] = strain[in_letter].max(), strain[in_cloth].max(), bend
    print(f"{name:14s}: max strain letters {strain[in_letter].max():.4f}, cloth {strain[in_cloth].max():.4f}; "
          f"letter faces within {bend:.2f} deg of their letter's plane")
    panels.append(tools.Panel(d, f"twisted, {name}: letters' max strain {100 * result[name][0]:.2f} %, "
                                 f"cloth's {100 * result[name][1]:.0f} %", letter))
letter_strain, cloth_strain, bend = result["stiff letters"]
tools.check(letter_strain < 0.1 * cloth_strain, "stiff letters: their max strain < 10 % of the cloth's")
tools.check(bend < 0.1 * result["uniform"][2], "stiff letters: < 10 % of the bending they get in uniform cloth")
tools.check(result["uniform"][0] > 0.3 * result["uniform"][1], "uniform cloth: the letter areas strain like the rest")

tools.picture(f"{output}/fig16_cloth_letters.png", panels, {"Letters": ("Cool to Warm", (0.0, 1.0), False)},
              rows=3, size=(900, 600), direction=(0.25, -1.0, 0.8), up=(0, 0, 1), margin=1.0, font_size=10)
tools.finish()
