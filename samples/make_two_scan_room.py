#!/usr/bin/env python3
"""Writes two-scan-room.ptx: a small furnished room (floor, ceiling, four walls with a window, a
table, a ball) ray-cast from two scanner positions on 60 x 120 panoramic grids, as a Leica PTX file
with both scans concatenated. Made by this project for scripts/run; deterministic (seed 7).

Each scan is written in its own local frame with a registration matrix (rotation about z plus a
translation), so loading it exercises the PTX registration path. Rays through the window and beyond
the maximum range are invalid points ("0 0 0 0.5 0 0 0")."""
import math
import random

ROOM = (-3.0, 3.0, -2.5, 2.5, 0.0, 2.6)  # xmin xmax ymin ymax zmin zmax, metres
WINDOW = ("ymax", -1.0, 1.0, 0.9, 2.0)   # wall, x range, z range
TABLE = (-0.6, 0.9, -0.4, 0.5, 0.70, 0.75)  # box
BALL = ((1.6, -1.2, 0.35), 0.35)
ROWS, COLS = 60, 120
MAX_RANGE = 12.0


def ray_box(o, d, box):
    tmin, tmax = -1e30, 1e30
    normal = None
    for axis in range(3):
        lo, hi = box[2 * axis], box[2 * axis + 1]
        if abs(d[axis]) < 1e-12:
            if o[axis] < lo or o[axis] > hi:
                return None
            continue
        t1, t2 = (lo - o[axis]) / d[axis], (hi - o[axis]) / d[axis]
        n = [0, 0, 0]
        n[axis] = -1 if t1 < t2 else 1
        if t1 > t2:
            t1, t2 = t2, t1
        if t1 > tmin:
            tmin, normal = t1, n
        tmax = min(tmax, t2)
    if tmin > tmax or tmin < 1e-6:
        return None
    return tmin, normal


def trace(o, d):
    hits = []
    # Room from inside: the exit distance of the box.
    best = None
    for axis in range(3):
        if abs(d[axis]) < 1e-12:
            continue
        bound = ROOM[2 * axis + 1] if d[axis] > 0 else ROOM[2 * axis]
        t = (bound - o[axis]) / d[axis]
        if t > 0 and (best is None or t < best[0]):
            n = [0, 0, 0]
            n[axis] = -1 if d[axis] > 0 else 1
            best = (t, n, ("wall", axis, d[axis] > 0))
    if best:
        t, n, tag = best
        p = [o[k] + t * d[k] for k in range(3)]
        if tag[1] == 1 and tag[2] and WINDOW[1] <= p[0] <= WINDOW[2] and WINDOW[3] <= p[2] <= WINDOW[4]:
            best = None  # through the window: nothing within range
    if best:
        hits.append(best)
    table = ray_box(o, d, TABLE)
    if table:
        hits.append((table[0], table[1], ("table",)))
    c, r = BALL
    oc = [o[k] - c[k] for k in range(3)]
    b = sum(oc[k] * d[k] for k in range(3))
    disc = b * b - (sum(v * v for v in oc) - r * r)
    if disc >= 0:
        t = -b - math.sqrt(disc)
        if t > 1e-6:
            p = [o[k] + t * d[k] for k in range(3)]
            hits.append((t, [(p[k] - c[k]) / r for k in range(3)], ("ball",)))
    if not hits:
        return None
    return min(hits, key=lambda h: h[0])


def colour(tag, p):
    if tag[0] == "table":
        return (150, 100, 60)
    if tag[0] == "ball":
        return (200, 40, 40)
    axis = tag[1]
    if axis == 2:
        return (120, 120, 125) if not tag[2] else (235, 235, 230)  # floor / ceiling
    return (200, 190, 160) if axis == 0 else (170, 190, 200)


def write_scan(out, position, yaw, rng):
    cy, sy = math.cos(yaw), math.sin(yaw)
    # Local frame: global = R * local + t, R a rotation by yaw about z.
    out.write(f"{COLS}\n{ROWS}\n")
    out.write(f"{position[0]:.6f} {position[1]:.6f} {position[2]:.6f}\n")
    out.write(f"{cy:.6f} {sy:.6f} 0.000000\n{-sy:.6f} {cy:.6f} 0.000000\n0.000000 0.000000 1.000000\n")
    out.write(f"{cy:.6f} {sy:.6f} 0.000000 0\n{-sy:.6f} {cy:.6f} 0.000000 0\n0.000000 0.000000 1.000000 0\n")
    out.write(f"{position[0]:.6f} {position[1]:.6f} {position[2]:.6f} 1\n")
    for col in range(COLS):
        az = 2 * math.pi * col / COLS
        for row in range(ROWS):
            el = -math.radians(60) + math.radians(150) * row / (ROWS - 1)
            dl = (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el))
            dg = (cy * dl[0] - sy * dl[1], sy * dl[0] + cy * dl[1], dl[2])
            hit = trace(position, dg)
            if hit is None or hit[0] > MAX_RANGE:
                out.write("0 0 0 0.500000 0 0 0\n")
                continue
            t = hit[0] + rng.gauss(0.0, 0.003)
            n = hit[1]
            incidence = abs(sum(n[k] * dg[k] for k in range(3)))
            lx, ly, lz = (t * v for v in dl)
            r, g, b = colour(hit[2], None)
            out.write(f"{lx:.5f} {ly:.5f} {lz:.5f} {0.2 + 0.6 * incidence:.5f} {r} {g} {b}\n")


def main():
    rng = random.Random(7)
    with open("two-scan-room.ptx", "w", newline="\n") as out:
        write_scan(out, (-1.5, -1.0, 1.4), 0.3, rng)
        write_scan(out, (1.8, 1.2, 1.5), -1.1, rng)


if __name__ == "__main__":
    main()
