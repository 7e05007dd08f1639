#!/usr/bin/env python3
"""Writes the seed corpus of FuzzDeformer (Testing/Fuzz/corpus) in the byte layout that
FuzzDeformerInput.h decodes. Seeds named ok-* must prepare and deform successfully (checked by
the gtest FuzzRegressions.SeedsReachDeform); the others exercise rejections.

Usage: make_corpus.py [output directory]   (default: the corpus/ folder next to this script)
"""
import math
import os
import struct
import sys

SPECIAL = [0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 1e-300, 1e300, -1e300, 1e-12, 1e12, "nan", "inf", "-inf",
           5e-324, sys.float_info.max, -sys.float_info.max, 1e-8, 1e8, 1e154, 1e-154, 3.0, 10.0, 100.0]


def real(v):
    """ByteReader::real: a special index, a moderate value (b - 144) / 8, or raw IEEE bits."""
    if isinstance(v, str):
        return [SPECIAL.index(v)]
    for i, s in enumerate(SPECIAL):
        if not isinstance(s, str) and s == v and math.copysign(1, s) == math.copysign(1, v):
            return [i]
    b = v * 8 + 144
    if b == int(b) and 32 <= b <= 255:
        return [int(b)]
    return [24] + list(struct.pack(">d", v))


def stiffness(v):
    """ByteReader::stiffness for v = 0.05 + (b - 8) / 32."""
    b = round((v - 0.05) * 32 + 8)
    assert 8 <= b <= 255
    return [b]


def angle(deg):
    """decode_transforms' angle byte: 15-degree steps."""
    a = deg / 15 + 136
    assert a == int(a) and 16 <= a <= 255
    return [int(a)]


def scale(s):
    """decode_transforms' scale byte: exp((b - 136) / 24)."""
    b = round(math.log(s) * 24 + 136)
    assert 16 <= b <= 255
    return [b]


NO_FAULT = [2]  # faulty_size: b % 16 not in {0, 1}


def transform(axis=(0, 0, 1), deg=0, s=1.0, t=(0, 0, 0)):
    return sum((real(a) for a in axis), []) + angle(deg) + scale(s) + sum((real(x) for x in t), [])


def transforms(*ts):
    return NO_FAULT + sum(ts, [])


def runs(*first_length):
    """Anchor mode 1: per anchor (first face, length 1..4)."""
    out = [1]
    for first, length in first_length:
        out += [first, length - 1]
    return out


def pinned(*flags):
    return NO_FAULT + [1 if f else 0 for f in flags]


UNIT_FIELD = NO_FAULT + [0]          # faulty_size, mode 0: all 1
NO_REGION, NO_LABELS, NO_AXES = [1], [1], [2]
ONE_CALL, TWO_CALLS = [0], [1]
IDENTITY_AXES = [0]
NO_LEARNING = [1]

seeds = {}

# Grid 3 x 2 (12 faces), anchors: faces 0-3 and 8-11, anchor 0 pinned; the other turns 90 degrees.
seeds["ok-grid-bend"] = ([0, 2, 1, 2, 1] + [0]               # grid nx=3 ny=2 lx=3 ly=2, no mutation
                         + [2] + NO_FAULT + runs((0, 4), (8, 4)) + pinned(1, 0)
                         + UNIT_FIELD + UNIT_FIELD + NO_REGION + NO_LABELS + NO_AXES
                         + ONE_CALL + transforms(transform(), transform(deg=90)) + IDENTITY_AXES
                         + NO_LEARNING)

# Box 2 x 2 x 2, two anchors, none pinned, one scaled 2x and turned, two deform() calls,
# random-ish shear and bending.
seeds["ok-box-scale"] = ([1, 1, 1, 1, 0, 0, 0] + [0]
                         + [2] + NO_FAULT + runs((0, 4), (40, 4)) + pinned(0, 0)
                         + NO_FAULT + [2] + stiffness(3.05)          # shear: all 3.05
                         + NO_FAULT + [1] + [8 + (i * 37) % 200 for i in range(72)]  # bending per dual
                         + NO_REGION + NO_LABELS + NO_AXES
                         + TWO_CALLS
                         + transforms(transform(deg=45, s=2.0), transform(axis=(1, 0, 0), deg=-30)) + IDENTITY_AXES
                         + transforms(transform(deg=720), transform(s=0.5)) + IDENTITY_AXES
                         + NO_LEARNING)

# Capped tube (5 around, 3 along), three anchors, anisotropic bending, a rotated axes frame.
tube = [2, 2, 2, 1, 2] + [2, 4, 6, 8]   # nAround 5, nAlong 3, capped, length 3, radii
seeds["ok-tube-anisotropic"] = (tube + [0]
                                + [3] + NO_FAULT + runs((0, 3), (14, 2), (29, 4)) + pinned(1, 0, 0)
                                + UNIT_FIELD + UNIT_FIELD + NO_REGION + NO_LABELS
                                + [0] + (NO_FAULT + [2] + stiffness(0.55)) + (NO_FAULT + [0])
                                + (NO_FAULT + [2] + stiffness(4.05))
                                + ONE_CALL + transforms(transform(), transform(axis=(1, 1, 0), deg=60),
                                                        transform(axis=(0, 1, 0), deg=-120, s=1.5))
                                + [1] + real(0.5) + real(0.25) + real(-1.0)
                                + NO_LEARNING)

# Torus 5 x 4 with a region of interest and face labels, one pinned anchor translated.
region = NO_FAULT + [1 if (f % 7) else 0 for f in range(40)]
seeds["ok-torus-region"] = ([3, 2, 1, 1, 2] + [0]
                            + [2] + NO_FAULT + runs((0, 4), (20, 4)) + pinned(1, 1)
                            + UNIT_FIELD + UNIT_FIELD + [0] + region + [0] + NO_FAULT + NO_AXES
                            + ONE_CALL
                            + transforms(transform(t=(1, 0, 0)), transform(axis=(0, 0, 1), deg=30, t=(0, 2, 0)))
                            + IDENTITY_AXES + NO_LEARNING)

# One triangle, one anchor, then learning from a rotated and a jittered pose.
seeds["ok-triangle-learn"] = ([5] + [0] + [1] + NO_FAULT + [3] + pinned(0)
                              + UNIT_FIELD + UNIT_FIELD + NO_REGION + NO_LABELS + NO_AXES
                              + ONE_CALL + transforms(transform(deg=15)) + IDENTITY_AXES
                              + [0] + real(1.0) + [1] + real(0.01) + [1] + [1] + [1]
                              + [0] + real(0.5) + real(0.0) + real(1.0)
                              + [1] + [128 + (i * 29) % 60 for i in range(9)])

# Grid with mutations: a NaN point, a duplicate point, an out-of-range index (must be rejected).
seeds["bad-grid-mutations"] = ([0, 3, 3, 0, 0] + [3] + [0, 2, 1] + real("nan") + [1, 3, 4] + [2, 5, 1, 4]
                               + [1] + NO_FAULT + [3, 0] + pinned(0)
                               + UNIT_FIELD + UNIT_FIELD + NO_REGION + NO_LABELS + NO_AXES
                               + ONE_CALL + transforms(transform()) + IDENTITY_AXES + NO_LEARNING)

# Point soup with degenerate and repeated faces, hazardous stiffness values.
soup = [4, 6] + sum((real(x) for x in [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 1, 1, 0, 2, 0, 1]), [])
soup += [6] + [1, 2, 3, 2, 4, 3, 4, 5, 6, 1, 1, 2, 1, 2, 3, 5, 4, 6]
seeds["bad-soup-stiffness"] = (soup + [0]
                               + [2] + NO_FAULT + [2] + [2, 3, 0, 1, 2, 3] + pinned(1, 1)
                               + NO_FAULT + [1] + [0, 1, 2, 3, 4, 5] + UNIT_FIELD
                               + NO_REGION + NO_LABELS + NO_AXES
                               + ONE_CALL + transforms(transform(), transform()) + IDENTITY_AXES
                               + NO_LEARNING)

# Grid with hazardous transforms: a huge angle, a zero axis with an angle, a huge scale.
seeds["bad-grid-transforms"] = ([0, 1, 1, 0, 0] + [0]
                                + [2] + NO_FAULT + runs((0, 2), (6, 2)) + pinned(0, 1)
                                + UNIT_FIELD + UNIT_FIELD + NO_REGION + NO_LABELS + NO_AXES
                                + TWO_CALLS
                                + NO_FAULT + (real(0) * 3 + [0] + real(1e300) + scale(1.0) + real(0) * 3)
                                + (real(0) + real(0) + real(1) + [200] + [0] + real(1e300) + real(0) * 3)
                                + IDENTITY_AXES
                                + [0] + transform(deg=90) + transform() + transform() + IDENTITY_AXES
                                + NO_LEARNING)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "corpus")
    os.makedirs(out, exist_ok=True)
    for name, data in sorted(seeds.items()):
        assert all(0 <= b <= 255 for b in data), name
        with open(os.path.join(out, name), "wb") as f:
            f.write(bytes(data))
        print(f"{name}: {len(data)} bytes")


if __name__ == "__main__":
    main()
