#!/usr/bin/env python3
"""Bench-only comparison of spacearm's smoothed paths with OMPL (RRT* + PathSimplifier).

Not part of the tests. Needs `pip install ompl` (PyPI, OMPL 2.x nanobind bindings) and a
release build of host-sim. For each scene it plans with OMPL's RRT* for --time seconds per
seed, simplifies the path with OMPL's PathSimplifier, and checks the result with an exact
closed segment test against the inflated obstacles (the same rule as SPEC section 2; the
motion validator given to OMPL uses that same exact test, so OMPL's paths are held to our
validity rule). Then it runs `host-sim plan SCENE --objective length --algorithm optimal --smooth --json` and
prints both.

    pip install ompl
    cargo build --release -p host-sim
    python3 scripts/ompl_compare.py scenes/*.toml --seeds 20 --time 1
"""

import argparse
import itertools
import json
import math
import os
import statistics
import subprocess
import sys
import tomllib

from ompl import base as ob
from ompl import geometric as og

try:
    from ompl import util as ou
except ImportError:  # pragma: no cover
    ou = None


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def hull_planes(verts, clearance):
    """Face planes n.p <= d of the convex hull (brute force over vertex triples), inflated."""
    planes = []
    for i, j, k in itertools.combinations(range(len(verts)), 3):
        c = cross(sub(verts[j], verts[i]), sub(verts[k], verts[i]))
        n = math.sqrt(dot(c, c))
        if n < 1e-9:
            continue
        c = [x / n for x in c]
        d = dot(c, verts[i])
        side = [dot(c, v) - d for v in verts]
        if any(s > 1e-9 for s in side) and any(s < -1e-9 for s in side):
            continue
        if any(s > 1e-9 for s in side):
            c, d = [-x for x in c], -d
        if not any(math.dist(c, m) < 1e-9 and abs(d - e) < 1e-9 for m, e in planes):
            planes.append((c, d))
    return [(c, d + clearance) for c, d in planes]


class Scene:
    def __init__(self, path):
        with open(path, "rb") as f:
            t = tomllib.load(f)
        g = t["grid"]
        self.name = t["name"]
        self.lo = g["bounds"]["min"]
        self.hi = g["bounds"]["max"]
        self.start = g["start"]
        self.goal = g["goal"]
        self.hulls = [hull_planes(o["vertices"], g["clearance"]) for o in t["obstacle"]]

    def point_ok(self, p):
        if any(p[i] < self.lo[i] or p[i] > self.hi[i] for i in range(3)):
            return False
        return not any(all(dot(n, p) <= d for n, d in h) for h in self.hulls)

    def segment_ok(self, a, b):
        dr = sub(b, a)
        for h in self.hulls:
            t0, t1, hit = 0.0, 1.0, True
            for n, d in h:
                num, den = d - dot(n, a), dot(n, dr)
                if den == 0.0:
                    if num < 0.0:
                        hit = False
                        break
                elif den > 0.0:
                    t1 = min(t1, num / den)
                else:
                    t0 = max(t0, num / den)
                if t0 > t1:
                    hit = False
                    break
            if hit:
                return False
        return True


def ompl_plan(scene, seed, seconds):
    if ou is not None and hasattr(ou, "RNG"):
        ou.RNG.setSeed(seed)
    space = ob.RealVectorStateSpace(3)
    b = ob.RealVectorBounds(3)
    for i in range(3):
        b.setLow(i, scene.lo[i])
        b.setHigh(i, scene.hi[i])
    space.setBounds(b)
    si = ob.SpaceInformation(space)

    def pt(s):
        return [s[0], s[1], s[2]]

    si.setStateValidityChecker(lambda s: scene.point_ok(pt(s)))

    class Exact(ob.MotionValidator):
        def checkMotion(self, s1, s2, *rest):
            return scene.segment_ok(pt(s1), pt(s2))

    mv = Exact(si)
    si.setMotionValidator(mv)
    si.setup()
    pdef = ob.ProblemDefinition(si)
    s, g = space.allocState(), space.allocState()
    for i in range(3):
        s[i], g[i] = scene.start[i], scene.goal[i]
    pdef.setStartAndGoalStates(s, g)
    pdef.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    planner = og.RRTstar(si)
    planner.setProblemDefinition(pdef)
    planner.setup()
    if not planner.solve(seconds) or not pdef.hasExactSolution():
        return None
    path = pdef.getSolutionPath()
    og.PathSimplifier(si).simplify(path, 1.0)
    pts = [pt(path.getState(i)) for i in range(path.getStateCount())]
    valid = all(scene.point_ok(p) for p in pts) and all(
        scene.segment_ok(a, b) for a, b in zip(pts, pts[1:])
    )
    length = sum(math.dist(a, b) for a, b in zip(pts, pts[1:]))
    return length, valid


def ours(scene_path, host_sim):
    out = subprocess.run(
        [host_sim, "plan", scene_path, "--objective", "length", "--algorithm", "optimal", "--smooth", "--json"],
        check=True,
        capture_output=True,
        text=True,
    )
    return json.loads(out.stdout)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("scenes", nargs="+")
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--time", type=float, default=1.0, help="RRT* seconds per seed")
    ap.add_argument(
        "--host-sim",
        default=os.path.join(os.environ.get("CARGO_TARGET_DIR", "target"), "release", "host-sim"),
    )
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    rows = []
    for path in a.scenes:
        sc = Scene(path)
        lengths, invalid = [], 0
        for seed in range(1, a.seeds + 1):
            r = ompl_plan(sc, seed, a.time)
            if r is None:
                continue
            lengths.append(r[0])
            invalid += 0 if r[1] else 1
        o = ours(path, a.host_sim)
        row = {
            "scene": sc.name,
            "ompl_runs": len(lengths),
            "ompl_invalid": invalid,
            "ompl_best": min(lengths) if lengths else None,
            "ompl_median": statistics.median(lengths) if lengths else None,
            "ompl_seconds": a.time,
            "grid_optimum": o["length"],
            "smoothed": o["smoothed_length"],
            "plan_ms": o["elapsed_ms"],
            "smooth_ms": o["smooth_ms"],
        }
        rows.append(row)
        if not a.json:
            best = row["ompl_best"]
            gap = (row["smoothed"] / best - 1.0) * 100.0 if best else float("nan")
            print(
                f"{sc.name:<18} OMPL RRT*+simplify {a.time:g} s x {len(lengths)}: best {best:.4f} "
                f"median {row['ompl_median']:.4f} (invalid {invalid}) | ours: grid {o['length']:.4f} "
                f"smoothed {o['smoothed_length']:.4f} ({gap:+.2f}% vs OMPL best) "
                f"in {o['elapsed_ms'] + o['smooth_ms']:.2f} ms",
                flush=True,
            )
    if a.json:
        print(json.dumps(rows))


if __name__ == "__main__":
    sys.exit(main())
