#!/usr/bin/env python3
"""Writes scenes/meshes/torus.obj: a torus of quads, our own mesh for the sample scenes.

    python3 scripts/make-torus-obj.py [output.obj] [major segments] [minor segments]

Quads are written as such (the scene reader triangulates polygons), with vertices shared, each
with its exact normal (vn) for smooth shading and texture coordinates (vt) that run once around
each circle: u along the ring, v around the tube, with a seam of their own where they wrap.
"""
import math
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "scenes/meshes/torus.obj"
major_segments = int(sys.argv[2]) if len(sys.argv) > 2 else 32
minor_segments = int(sys.argv[3]) if len(sys.argv) > 3 else 12
major, minor = 1.0, 0.35

with open(out, "w") as f:
    f.write(f"# torus R={major} r={minor}, {major_segments}x{minor_segments} quads; "
            "made by scripts/make-torus-obj.py\n")
    for i in range(major_segments):
        u = 2 * math.pi * i / major_segments
        for j in range(minor_segments):
            v = 2 * math.pi * j / minor_segments
            r = major + minor * math.cos(v)
            f.write(f"v {r * math.cos(u):.6f} {minor * math.sin(v):.6f} {r * math.sin(u):.6f}\n")
            f.write(f"vn {math.cos(v) * math.cos(u):.6f} {math.sin(v):.6f} "
                    f"{math.cos(v) * math.sin(u):.6f}\n")
    # (major + 1) x (minor + 1) texture coordinates: the last row and column repeat the first
    # positions with u or v = 1, so no face's coordinates jump back across the seam.
    for i in range(major_segments + 1):
        for j in range(minor_segments + 1):
            f.write(f"vt {i / major_segments:.6f} {j / minor_segments:.6f}\n")
    for i in range(major_segments):
        for j in range(minor_segments):
            a = i * minor_segments + j
            b = ((i + 1) % major_segments) * minor_segments + j
            c = ((i + 1) % major_segments) * minor_segments + (j + 1) % minor_segments
            d = i * minor_segments + (j + 1) % minor_segments
            ta = i * (minor_segments + 1) + j
            tb = (i + 1) * (minor_segments + 1) + j
            tc = (i + 1) * (minor_segments + 1) + j + 1
            td = i * (minor_segments + 1) + j + 1
            f.write(f"f {a + 1}/{ta + 1}/{a + 1} {d + 1}/{td + 1}/{d + 1} "
                    f"{c + 1}/{tc + 1}/{c + 1} {b + 1}/{tb + 1}/{b + 1}\n")
