#!/usr/bin/env python3
"""Writes scenes/meshes/torus.obj: a torus of quads, our own mesh for the sample scenes.

    python3 scripts/make-torus-obj.py [output.obj] [major segments] [minor segments]

Quads are written as such (the scene reader triangulates polygons), with vertices shared.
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
    for i in range(major_segments):
        for j in range(minor_segments):
            a = i * minor_segments + j
            b = ((i + 1) % major_segments) * minor_segments + j
            c = ((i + 1) % major_segments) * minor_segments + (j + 1) % minor_segments
            d = i * minor_segments + (j + 1) % minor_segments
            f.write(f"f {a + 1} {d + 1} {c + 1} {b + 1}\n")
