#!/usr/bin/env python3
"""Independent check of `pcannotate simulate`'s files against docs/formats.md ("PTX" and
"Simulation truth"), written from that page alone, with no code shared with the C++ reader:
every valid PTX point lies on the primitive that its pixel's instance id names (within 6 sigma of
the range noise) and every invalid pixel ("0 0 0 ...") has id 0xFFFFFFFF.

    check_truth.py PCANNOTATE WORK_DIR
"""
import json
import math
import os
import struct
import subprocess
import sys


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a):
    return math.sqrt(dot(a, a))


def radial(v, axis):
    s = dot(v, axis)
    return [v[0] - s * axis[0], v[1] - s * axis[1], v[2] - s * axis[2]]


def distance(kind, q, p):
    """Unsigned distance from p to the primitive's surface (parameter order of the GLF table)."""
    if kind == "plane":
        return abs(dot(q[0:3], p) + q[3]) / norm(q[0:3])
    if kind == "sphere":
        return abs(norm(sub(p, q[0:3])) - q[3])
    if kind == "cylinder":
        return abs(norm(radial(sub(p, q[0:3]), q[3:6])) - q[6])
    if kind == "cone":
        w = sub(p, q[0:3])
        s, r, a = dot(w, q[3:6]), norm(radial(w, q[3:6])), q[6]
        along = s * math.cos(a) + r * math.sin(a)
        return abs(r * math.cos(a) - s * math.sin(a)) if along >= 0 else math.hypot(s, r)
    if kind == "torus":
        w = sub(p, q[0:3])
        return abs(math.hypot(norm(radial(w, q[3:6])) - q[7], dot(w, q[3:6])) - q[6])
    raise ValueError("unknown primitive " + kind)


def read_scans(path):
    """Yields (cols, rows, matrix columns, list of point lines) per scan of a PTX file."""
    with open(path) as f:
        lines = f.read().split("\n")
    at = 0
    while at < len(lines) and lines[at].strip():
        cols, rows = int(lines[at]), int(lines[at + 1])
        matrix = [[float(v) for v in lines[at + 6 + c].split()] for c in range(4)]  # line c: column c
        points = lines[at + 10: at + 10 + cols * rows]
        yield cols, rows, matrix, points
        at += 10 + cols * rows


def main():
    pcannotate, work = sys.argv[1], sys.argv[2]
    out = os.path.join(work, "room")
    subprocess.run([pcannotate, "simulate", "-q", "-o", out, "--scans", "2", "--rows", "60", "--cols", "120",
                    "--seed", "3", "--single-file"], check=True)
    truth = json.load(open(os.path.join(out, "truth.json")))
    assert truth["format"] == "pcannotate-simulation-truth" and truth["version"] == 1
    instances = {o["instance"]: o for o in truth["instances"]}
    sigma = truth["rangeNoiseM"]
    scans = list(read_scans(os.path.join(out, "scans.ptx")))
    assert len(scans) == len(truth["scans"]) == 2, "two scans in scans.ptx"
    checked = 0
    kinds = set()
    for number, (cols, rows, m, points) in enumerate(scans):
        info = truth["scans"][number]
        assert info["ptx"] == "scans.ptx" and info["scanInFile"] == number
        assert (info["rows"], info["cols"]) == (rows, cols)
        assert [m[3][0], m[3][1], m[3][2]] == info["position"], "the translation is the scanner position"
        raw = open(os.path.join(out, info["truth"]), "rb").read()
        assert len(raw) == 4 * rows * cols, "one uint32 per pixel"
        ids = struct.unpack("<%dI" % (rows * cols), raw)
        for k, line in enumerate(points):
            v = [float(x) for x in line.split()]
            if v[0] == 0 and v[1] == 0 and v[2] == 0:
                assert ids[k] == 0xFFFFFFFF, "invalid pixel %d of scan %d has id %d" % (k, number, ids[k])
                continue
            g = [m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2] + m[3][i] for i in range(3)]
            o = instances[ids[k]]
            d = distance(o["primitive"], o["parameters"], g)
            assert d < 6 * sigma, "scan %d pixel %d: %.4f m from its %s (%s)" % (number, k, d, o["primitive"], o["object"])
            kinds.add(o["primitive"])
            checked += 1
    assert checked > 8000, "only %d valid points" % checked
    assert kinds == {"plane", "sphere", "cylinder", "cone", "torus"}, sorted(kinds)
    print("check_truth: %d points on their true primitives" % checked)


if __name__ == "__main__":
    main()
