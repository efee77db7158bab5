"""SubdivisionMesh on every shape file against the command-line tool, whose output the ctests
`osd_cli_*` compare with OpenSubdiv: the same refined points, faces (holes left out) and
face-varying data, and the same limits, so Python's results are OpenSubdiv's too.

The shapes are read here, from the format's description (../shared/conformance/README.md),
independently of knotwork's own OBJ reader: `v`, `vt`, `f v/t`, and the tags crease, corner,
hole, interpolateboundary, facevaryinginterpolateboundary, creasemethod and smoothtriangles.
The repository's tests/shapes always run; the OpenSubdiv corpus (KNOTWORK_CONFORMANCE_DIR,
default ../shared/conformance beside the checkout) and the random shapes of the C++ suite's
build (KNOTWORK_BUILD_DIR, default build/) when present. The tool is taken from
KNOTWORK_CLI, else build/prefix/bin or target/release (scripts/test.sh installs it); without
it these tests are skipped, saying so.
"""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import knotwork

ROOT = pathlib.Path(__file__).resolve().parents[3]
LEVELS = 2

# Tag numbers of interpolateboundary (not the enum's values) and facevaryinginterpolateboundary.
BOUNDARY = {0: "none", 1: "edge-and-corner", 2: "edge-only"}
FVAR = {0: "none", 1: "corners-only", 2: "corners-plus1", 3: "corners-plus2", 4: "boundaries", 5: "all"}


def _cli():
    for p in (os.environ.get("KNOTWORK_CLI"), ROOT / "build/prefix/bin/knotwork", ROOT / "target/release/knotwork"):
        if p and pathlib.Path(p).is_file():
            return pathlib.Path(p)
    return None


def _shapes():
    files = sorted((ROOT / "tests/shapes").glob("*.obj"))
    corpus = pathlib.Path(os.environ.get("KNOTWORK_CONFORMANCE_DIR", ROOT.parent / "shared/conformance")) / "shapes"
    files += sorted(corpus.glob("*.obj"))
    # The random shapes the C++ suite generates at configure time (scripts/random_shapes.py).
    build = pathlib.Path(os.environ.get("KNOTWORK_BUILD_DIR", ROOT / "build"))
    files += sorted((build / "cpp/osd/random_shapes").glob("*.obj"))
    return files


def read_obj(path):
    """Points, `vt` values, face sizes, face vertices and per-corner `vt` indices (-1 where a
    corner has none) of an OBJ file (0-based), and its tag records split into words."""
    pts, uvs, counts, verts, corner_uvs, tags = [], [], [], [], [], []
    for line in path.read_text().splitlines():
        w = line.split()
        if not w:
            continue
        if w[0] == "v":
            pts.append([float(x) for x in w[1:4]])
        elif w[0] == "vt":
            uvs.append([float(x) for x in w[1:3]])
        elif w[0] == "f":
            counts.append(len(w) - 1)
            for c in w[1:]:
                parts = c.split("/")
                verts.append(int(parts[0]) - 1)
                corner_uvs.append(int(parts[1]) - 1 if len(parts) > 1 and parts[1] else -1)
        elif w[0] == "t":
            tags.append(w[1:])
    return np.array(pts).reshape(-1, 3), uvs, counts, verts, corner_uvs, tags


def read_shape(path):
    """A SubdivisionMesh of an OBJ-with-tags file, with the options its tags set."""
    pts, uvs, counts, verts, corner_uvs, tags = read_obj(path)
    creases, corners, holes = [], [], []
    opts = {"boundary": "edge-only", "fvar_interpolation": "all", "crease_method": "uniform",
            "triangle_subdivision": "catmark"}
    for w in tags:
        name = w[0]
        ni, nf, ns = (int(x) for x in w[1].split("/"))
        ints = [int(x) for x in w[2:2 + ni]]
        floats = [float(x) for x in w[2 + ni:2 + ni + nf]]
        words = w[2 + ni + nf:2 + ni + nf + ns]
        if name == "crease":
            pairs = list(zip(ints[0::2], ints[1::2]))
            sharp = floats if len(floats) == len(pairs) else floats[:1] * len(pairs)
            creases += [(a, b, max(s, 0.0)) for (a, b), s in zip(pairs, sharp)]
        elif name == "corner":
            sharp = floats if len(floats) == len(ints) else floats[:1] * len(ints)
            corners += [(v, max(s, 0.0)) for v, s in zip(ints, sharp)]
        elif name == "hole":
            holes += ints
        elif name == "interpolateboundary":
            opts["boundary"] = BOUNDARY[ints[0]]
        elif name == "facevaryinginterpolateboundary":
            opts["fvar_interpolation"] = FVAR[ints[0]]
        elif name == "creasemethod":
            opts["crease_method"] = "chaikin" if words[0] == "chaikin" else "uniform"
        elif name == "smoothtriangles":
            opts["triangle_subdivision"] = "smooth" if words[0] == "smooth" else "catmark"
    fvar = None
    if uvs and corner_uvs and min(corner_uvs) >= 0:
        fvar = (corner_uvs, np.array(uvs))
    scheme = next((s for s in ("catmark", "loop", "bilinear") if path.name.startswith(s + "_")), "catmark")
    return knotwork.SubdivisionMesh(
        counts, verts, pts, scheme=scheme, creases=creases or None, corners=corners or None,
        holes=holes or None, fvar=fvar, allow_repeated_vertices=True, **opts)


SHAPES = _shapes()


@pytest.mark.parametrize("path", SHAPES, ids=[p.stem for p in SHAPES])
def test_shape_equals_the_command_line_tool(path, tmp_path):
    cli = _cli()
    if cli is None:
        pytest.skip("the knotwork command-line tool is not built (scripts/install.sh; KNOTWORK_CLI)")
    refined = read_shape(path).refine(LEVELS)
    for limit in (False, True):
        out = tmp_path / "out.obj"
        args = [str(cli), "subdivide", "--levels", str(LEVELS)] + (["--limit"] if limit else [])
        subprocess.run(args + [str(path), "-o", str(out)], check=True, capture_output=True)
        pts, uvs, counts, verts, corner_uvs, _ = read_obj(out)
        want = refined.limit_points() if limit else refined.points
        # The same core on both sides, the file written to round-trip: equal to the bit.
        assert np.array_equal(pts, want), f"{path.name}: points (limit={limit})"
        assert list(refined.face_counts) == counts, f"{path.name}: face sizes"
        assert list(refined.face_indices) == verts, f"{path.name}: faces"
        if refined.fvar_values is None:
            assert max(corner_uvs, default=-1) < 0, f"{path.name}: the tool wrote face-varying indices"
            continue
        values = refined.limit_fvar() if limit else refined.fvar_values
        assert np.array_equal(np.array(uvs).reshape(-1, 2), values), f"{path.name}: fvar values (limit={limit})"
        if counts:
            assert list(refined.fvar_indices) == corner_uvs, f"{path.name}: fvar indices"


def test_shapes_are_found():
    # tests/shapes is part of the repository: an empty list would make the test above vacuous.
    assert len([p for p in SHAPES if p.parent == ROOT / "tests/shapes"]) >= 30
