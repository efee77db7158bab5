#!/usr/bin/env python3
"""Random meshes with tags for differential tests against OpenSubdiv (cpp-tests/osd).

    scripts/random_shapes.py --out DIR [--count N] [--first SEED]

writes N OBJ-with-tags files (OpenSubdiv's shape format, see tests/shapes) named
`<scheme>_random<seed>[_chaikin].obj`, the scheme cycling catmark, loop, bilinear. Each seed
always gives the same mesh. A mesh is a jittered grid of 2..5 x 2..5 quads, either open or
closed into a tube (two rows of a tube fold onto each other); Loop grids are triangulated and
Catmull-Clark ones have some quads split into triangles. Then, at random: a few faces deleted
(boundaries, faces joined only at a vertex), a fin on one edge (an edge of three faces),
semi-sharp and infinitely sharp creases, sharp corners, holes, a boundary rule, Chaikin
creasing, smooth triangles, and face-varying values with seams under a random
FVarLinearInterpolation rule. The harness compares knotwork with OpenSubdiv on each
(refinement, limit, face-varying data, stencil tables and Bfr limit evaluation; see README.md).
"""
import argparse
import math
import random
from pathlib import Path


def tube_or_grid(rng, scheme):
    nx, ny = rng.randint(2, 5), rng.randint(2, 5)
    closed = rng.random() < 0.4
    rows = ny if closed else ny + 1
    verts = []
    for j in range(rows):
        for i in range(nx + 1):
            if closed:
                a = 2 * math.pi * j / ny
                p = [i, 2 * math.cos(a), 2 * math.sin(a)]
            else:
                p = [i, j, 0.0]
            verts.append([x + rng.uniform(-0.2, 0.2) for x in p])

    def idx(i, j):
        return (j % ny if closed else j) * (nx + 1) + i

    faces = []
    for j in range(ny):
        for i in range(nx):
            q = [idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)]
            if scheme == "loop" or (scheme == "catmark" and rng.random() < 0.25):
                if rng.random() < 0.5:
                    faces += [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]
                else:
                    faces += [[q[0], q[1], q[3]], [q[1], q[2], q[3]]]
            else:
                faces.append(q)
    return verts, faces


def shape(seed):
    scheme = ("catmark", "loop", "bilinear")[seed % 3]
    rng = random.Random(seed)
    verts, faces = tube_or_grid(rng, scheme)
    if rng.random() < 0.5 and len(faces) > 4:
        for _ in range(rng.randint(1, 3)):
            faces.pop(rng.randrange(len(faces)))
    if rng.random() < 0.4:
        f = rng.choice(faces)
        k = rng.randrange(len(f))
        a, b = f[k], f[(k + 1) % len(f)]
        verts.append([(verts[a][0] + verts[b][0]) / 2, (verts[a][1] + verts[b][1]) / 2, 1.5])
        if scheme == "loop":
            faces.append([a, b, len(verts) - 1])
        else:
            verts.append([verts[a][0], verts[a][1], 1.5])
            faces.append([a, b, len(verts) - 1, len(verts) - 2])
    edges = sorted({(min(f[k], f[(k + 1) % len(f)]), max(f[k], f[(k + 1) % len(f)]))
                    for f in faces for k in range(len(f))})
    creases = [(a, b, round(rng.choice([0.5, 1, 1.3, 2, 2.7, 3.5, 10, rng.uniform(0, 4)]), 3))
               for a, b in rng.sample(edges, min(len(edges), rng.randint(0, 6)))]
    used = sorted({v for f in faces for v in f})
    corners = [(v, rng.choice([1, 2.5, 10])) for v in rng.sample(used, min(len(used), rng.randint(0, 2)))]
    holes = sorted(rng.sample(range(len(faces)), rng.randint(0, 2))) if rng.random() < 0.3 else []
    tags = []
    if rng.random() < 0.7:
        tags.append("t interpolateboundary 1/0/0 %d" % rng.choice([0, 1, 2]))
    chaikin = rng.random() < 0.4
    if chaikin:
        tags.append("t creasemethod 0/0/1 chaikin")
    if scheme == "catmark" and rng.random() < 0.4:
        tags.append("t smoothtriangles 0/0/1 smooth")
    uvs, face_uvs = None, None
    if rng.random() < 0.4:
        uvs, face_uvs, last = [], [], {}
        for f in faces:
            t = []
            for v in f:
                # A corner sometimes gets a value of its own: a seam.
                if v not in last or rng.random() < 0.15:
                    uvs.append([verts[v][0] * 0.1 + rng.uniform(0, 0.01), verts[v][1] * 0.1])
                    last[v] = len(uvs) - 1
                t.append(last[v])
            face_uvs.append(t)
        tags.append("t facevaryinginterpolateboundary 1/0/0 %d" % rng.randint(0, 5))

    lines = ["# Random shape %d (scripts/random_shapes.py)." % seed]
    lines += ["v %.6f %.6f %.6f" % tuple(p) for p in verts]
    if uvs:
        lines += ["vt %.6f %.6f" % tuple(t) for t in uvs]
    for i, f in enumerate(faces):
        if face_uvs:
            lines.append("f " + " ".join("%d/%d" % (a + 1, b + 1) for a, b in zip(f, face_uvs[i])))
        else:
            lines.append("f " + " ".join(str(a + 1) for a in f))
    lines += ["t crease 2/1/0 %d %d %s" % c for c in creases]
    lines += ["t corner 1/1/0 %d %s" % c for c in corners]
    if holes:
        lines.append("t hole %d/0/0 %s" % (len(holes), " ".join(map(str, holes))))
    lines += tags
    name = "%s_random%03d%s.obj" % (scheme, seed, "_chaikin" if chaikin else "")
    return name, "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--count", type=int, default=60)
    ap.add_argument("--first", type=int, default=0)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for old in args.out.glob("*_random*.obj"):
        old.unlink()
    for seed in range(args.first, args.first + args.count):
        name, text = shape(seed)
        (args.out / name).write_text(text)
    print("%d shapes written to %s" % (args.count, args.out))


if __name__ == "__main__":
    main()
