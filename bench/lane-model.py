#!/usr/bin/python3
"""bench/lane-model.py: the useful-lane fraction of refill rules, replayed on the standard case.

Computes every point's iteration count for qjulia-bench's standard case (quadratic Julia,
c = (-0.2, 0.8, 0, 0), bailout 2, 32 iterations, the pure slice, a 128^3 grid over the bounding
sphere in 4x2x2 bricks) and replays them through ways of handing points to 16-lane vectors:
what fraction of the lane slots each leaves useful, and how often it sets lanes aside. A refill
scheme can be judged here before it is built; the kernels' measured fraction (the summary's
`useful` column) is the model's "pairs" line. It models lane slots only, not their cost.

usage: bench/lane-model.py [GRID]   (default 128; needs python3-numpy)
"""
import sys

import numpy as np

LANES = 16
MAX_ITERATIONS = 32


def brick_points(n):
    """The grid's points inside the bounding sphere, in qjulia-bench's brick order."""
    radius = (1 + np.sqrt(1 + 4 * np.hypot(-0.2, 0.8))) / 2  # the escape radius of z^2 + c
    coordinate = radius * (2 * (np.arange(n) + 0.5) / n - 1)
    # Axis order k (z), j (y), i (x), each split into bricks: 2 along z and y, 4 along x.
    k, j, i = (a.ravel() for a in np.meshgrid(np.arange(n), np.arange(n), np.arange(n),
                                               indexing="ij"))
    order = np.lexsort((i % 4, j % 2, k % 2, i // 4, j // 2, k // 2))
    x, y, z = coordinate[i[order]], coordinate[j[order]], coordinate[k[order]]
    inside = x * x + y * y + z * z <= radius * radius
    return x[inside].astype(np.float32), y[inside].astype(np.float32), z[inside].astype(np.float32)


def iteration_counts(x, y, z):
    """Updates each point gets before it escapes (MAX_ITERATIONS for points inside)."""
    w = np.zeros_like(x)
    a, b, c = x.copy(), y.copy(), z.copy()
    counts = np.zeros(len(x), np.int32)
    live = w * w + a * a + b * b + c * c <= 4
    for _ in range(MAX_ITERATIONS):
        two_w = 2 * w
        w, a, b, c = (np.where(live, w * w - a * a - b * b - c * c - 0.2, w),
                      np.where(live, two_w * a + 0.8, a), np.where(live, two_w * b, b),
                      np.where(live, two_w * c, c))
        counts += live
        live &= w * w + a * a + b * b + c * c <= 4
    return counts


def replay(counts, width, boundaries=(), limit=0):
    """Blocks of `width` lanes (16: one vector, 32: a pair refilled together) in stream order. At
    each boundary a block with at most `limit` live lanes sets them aside; lanes set aside at one
    boundary go on together from there. Returns (useful fraction, set-asides per point)."""
    issued, set_asides = 0, 0
    waiting = {b: [] for b in boundaries}

    def run(block, start):
        nonlocal issued, set_asides
        steps, live = start, block[block > start]
        while len(live):
            stop = min([b for b in boundaries if b > steps] + [MAX_ITERATIONS, live.max()])
            issued += width * (stop - steps)
            steps, live = stop, live[live > stop]
            if len(live) and steps in waiting and len(live) <= limit:
                waiting[steps].extend(live.tolist())
                set_asides += 1
                return

    padded = np.concatenate([counts, np.zeros(-len(counts) % width, np.int32)])
    for block in padded.reshape(-1, width):
        run(block, 0)
    for b in boundaries:
        lanes = np.array(waiting[b], np.int32)
        for first in range(0, len(lanes), width):
            run(lanes[first:first + width], b)
    return counts.sum() / issued, set_asides / len(counts)


def main():
    grid = int(sys.argv[1]) if len(sys.argv) > 1 else 128
    counts = iteration_counts(*brick_points(grid))
    print(f"{len(counts)} points, {counts.mean():.2f} iterations on average, "
          f"{(counts == MAX_ITERATIONS).mean():.1%} inside")
    schemes = [
        ("blocks of 16, refilled alone", LANES, (), 0),
        ("pairs of blocks, refilled together (the kernels)", 2 * LANES, (), 0),
        ("pairs, at most half live set aside at 16", 2 * LANES, (16,), LANES),
        ("pairs, at most half live set aside at 8, 16", 2 * LANES, (8, 16), LANES),
        ("pairs, at most half live set aside at 4, 8, 16, 24", 2 * LANES, (4, 8, 16, 24), LANES),
    ]
    for name, width, boundaries, limit in schemes:
        useful, set_asides = replay(counts, width, boundaries, limit)
        print(f"{name:52} useful {useful:.3f}  set-asides per point {set_asides:.4f}")


if __name__ == "__main__":
    main()
