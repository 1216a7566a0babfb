"""Sweep of CGAL's mesh data set through the batch script, one Blender process per mesh.

    /usr/bin/python3 bench/dataset_sweep.py [--timeout S] [--only NAME ...] [--out TABLE.md]
        [--cache DIR] [--work DIR] [--blender PATH] [-- EXTRA remesh.py ARGUMENTS]

The data set is Debian's ``libcgal-demo`` (``usr/share/doc/libcgal-dev/data.tar.gz``), fetched
once with ``apt-get download`` and extracted to the cache (default
/var/cache/livewire-remesh/cgal-data). Every mesh of ``data/meshes`` gets a plane-cut curve: the
plane across the longest bounding-box axis, slightly off centre (no vertex lies on it), cuts the
mesh's edges; the longest chain of cut edges, walked face to face, gives the control vertices
(closed when the chain closes). .ply/.stl/.obj inputs are written as .off first so that the
curve's vertex indices are those the batch script reads. Each mesh runs
``blender -b --factory-startup --python blender_scripts/remesh.py -- MESH.off --curves C.json
--report R.json`` (uniform, defaults) under --timeout seconds (the whole process group is killed
past it).

Writes a Markdown table (time, theta_min, share of angles below 30 degrees, Q_avg, Hausdorff
distance and bound in % of the diagonal, bound met) and ends with one summary line, also printed.
The Hausdorff distance is the report's (sampled as the batch script samples it) and, measured
here again, a dense one (``hausdorff_percent(..., spacing=DENSE_SPACING)``, as
``pipeline_table.py --dense``); the summary counts the results that pass with the larger of both.
"""

import argparse
import glob
import json
import os
import shutil
import signal
import subprocess
import sys
import tarfile
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.environ.get("LWR_ADDON_DIR", os.path.join(ROOT, "addon")))
from livewire_remesh import constants as C, core  # noqa: E402
from pipeline_table import DENSE_SPACING  # noqa: E402

DEFAULT_CACHE = "/var/cache/livewire-remesh/cgal-data"
PACKAGE = "libcgal-demo"
DATA_MEMBER = "usr/share/doc/libcgal-dev/data.tar.gz"
MESH_SUFFIXES = (".off", ".ply", ".stl", ".obj")
# The plane's position along the longest axis, as a fraction of the extent: off centre by an
# irrational-looking amount, so that symmetric meshes have no vertex on it.
PLANE_FRACTION = 0.5131
CONTROL_VERTICES = 8
SLOW_SECONDS, SLOW_FACES = 30.0, 50000   # the bar: nothing under 50k faces over 30 s
PASS_THETA, PASS_HAUSDORFF = 30.0, 0.3    # and a result passes with theta_min and Hausdorff % these


# ---- the data set ------------------------------------------------------------------------------


def fetch(cache):
    """The folder of the data set's meshes, fetched and extracted into `cache` if missing."""
    meshes = os.path.join(cache, "meshes")
    if os.path.isdir(meshes) and os.listdir(meshes):
        return meshes
    os.makedirs(cache, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=cache) as tmp:
        subprocess.run(["apt-get", "download", PACKAGE], cwd=tmp, check=True)
        deb = glob.glob(os.path.join(tmp, PACKAGE + "_*.deb"))[0]
        subprocess.run(["dpkg-deb", "-x", deb, os.path.join(tmp, "x")], check=True)
        staging = os.path.join(tmp, "meshes")
        os.makedirs(staging)
        with tarfile.open(os.path.join(tmp, "x", DATA_MEMBER)) as tar:
            for member in tar.getmembers():
                parts = member.name.split("/")
                if (member.isfile() and len(parts) >= 2 and parts[-2] == "meshes"
                        and parts[-1].lower().endswith(MESH_SUFFIXES)):
                    src = tar.extractfile(member)
                    with open(os.path.join(staging, parts[-1]), "wb") as out:
                        shutil.copyfileobj(src, out)
        os.replace(staging, meshes)  # only a complete set becomes the cache
    return meshes


# ---- the curve ---------------------------------------------------------------------------------


def plane_cut_curve(V, F, count=CONTROL_VERTICES):
    """(control vertices, closed) of the longest chain of edges cut by the plane across the
    longest axis, or None when the plane cuts fewer than 3 edges in one chain."""
    axis = int(np.argmax(V.max(0) - V.min(0)))
    c = V[:, axis].min() + PLANE_FRACTION * (V[:, axis].max() - V[:, axis].min())
    side = V[:, axis] > c
    # Cut edges by face: each cut face has two cut edges, which link into chains.
    links = {}
    for f in F:
        cut = [tuple(sorted((int(f[k]), int(f[(k + 1) % 3])))) for k in range(3)
               if side[f[k]] != side[f[(k + 1) % 3]]]
        if len(cut) == 2:
            a, b = cut
            links.setdefault(a, []).append(b)
            links.setdefault(b, []).append(a)
    seen, best = set(), None
    for start in links:
        if start in seen:
            continue
        component, todo = [], [start]
        seen.add(start)
        while todo:
            e = todo.pop()
            component.append(e)
            for n in links[e]:
                if n not in seen:
                    seen.add(n)
                    todo.append(n)
        if best is None or len(component) > len(best):
            best = component
    if best is None or len(best) < 3:
        return None
    inside = set(best)
    ends = [e for e in best if len(links[e]) < 2]
    closed = not ends and all(len(links[e]) == 2 for e in best)
    order, prev, e = [], None, ends[0] if ends else best[0]
    visited = set()
    while e is not None and e not in visited:
        visited.add(e)
        order.append(e)
        nxt = [n for n in links[e] if n in inside and n != prev and n not in visited]
        prev, e = e, (nxt[0] if nxt else None)
    ring = []
    for a, b in order:   # the end nearer the plane
        v = a if abs(V[a, axis] - c) <= abs(V[b, axis] - c) else b
        if not ring or ring[-1] != v:
            ring.append(v)
    if closed and len(ring) > 1 and ring[0] == ring[-1]:
        ring.pop()
    step = max(1, len(ring) // count)
    controls = ring[::step]
    if not closed and controls[-1] != ring[-1]:
        controls.append(ring[-1])
    controls = [int(v) for i, v in enumerate(controls) if v not in controls[:i]]
    if len(controls) < (3 if closed else 2):
        return None
    return controls, closed


def prepare(path, work):
    """(input for remesh.py, curves JSON path or None, input faces or None, note)."""
    stem = os.path.splitext(os.path.basename(path))[0]
    try:
        V, F = core.read_mesh(path)
    except (ValueError, OSError, RuntimeError) as exc:
        return path, None, None, "read_mesh: %s" % str(exc).splitlines()[0][:80]
    V, F = np.asarray(V, dtype=np.float64), np.asarray(F, dtype=np.int64)
    mesh = path
    if not path.lower().endswith(".off"):
        mesh = os.path.join(work, stem + "." + path.rsplit(".", 1)[1].lower() + ".off")
        core.write_mesh(mesh, V, F)
    curve = plane_cut_curve(V, F) if len(F) else None
    if curve is None:
        return mesh, None, len(F), "no plane cut"
    curves = os.path.join(work, stem + "_curves.json")
    with open(curves, "w") as f:
        json.dump({"curves": [{"vertices": curve[0], "closed": curve[1]}]}, f)
    return mesh, curves, len(F), "" if curve[1] else "open curve"


# ---- the input's corners -----------------------------------------------------------------------
#
# Checked on every result: an output vertex at each border vertex where the border turns by more
# than TURN_DEG (the bar) or where more than two border edges meet; and, at each corner (a
# vertex where more than two creases of the batch script's crease angle meet, or an interior
# vertex whose angles sum to 360 degrees +- more than CONE_DEFECT_DEG), the output surface within
# the bound. (A scan's noise spikes are cones too: the remesh may pass beside them, within the bound.)

TURN_DEG = 30.0
CONE_DEFECT_DEG = 40.0
SAME_POINT = 1e-9   # of the diagonal: an output vertex this near an input vertex is that vertex


def _angle_deg(a, b):
    return np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b), axis=-1), (a * b).sum(-1)))


def corner_angles(V, F):
    """Per face of (V, F), its three angles in degrees (column i: at corner F[:, i])."""
    return np.stack([_angle_deg(V[F[:, (i + 1) % 3]] - V[F[:, i]], V[F[:, (i + 2) % 3]] - V[F[:, i]])
                     for i in range(3)], axis=1)


def _sectors(F, pair_rows, joined):
    """Per corner of F (index 3 f + i), a label shared by the corners of its vertex that lie in
    one sector: faces around the vertex joined across the halfedge pairs pair_rows (rows of the
    halfedge list of input_corners) where joined holds; borders, creases and non-manifold edges
    bound sectors."""
    nf = len(F)
    r1, r2 = pair_rows[:, 0][joined], pair_rows[:, 1][joined]

    def ends(r):  # the corners at the from and to vertices of halfedge row r (k nf + f)
        f, k = r % nf, r // nf
        return 3 * f + k, 3 * f + (k + 1) % 3, F[f, k]
    a1, b1, v1 = ends(r1)
    a2, b2, v2 = ends(r2)
    same = v1 == v2  # unoriented neighbours run the same way
    u = np.concatenate([a1, b1])
    w = np.concatenate([np.where(same, a2, b2), np.where(same, b2, a2)])
    label = np.arange(3 * nf)
    while True:  # smallest label over each sector, with pointer jumping
        m = np.minimum(label[u], label[w])
        before = label.copy()
        np.minimum.at(label, u, m)
        np.minimum.at(label, w, m)
        label = label[label]
        if np.array_equal(label, before):
            return label


def input_corners(V, F, crease_deg, min_angle):
    """(border turns, corners, tips): vertex index arrays of the input (V, F), as described
    above; tips are vertices with a sector (a border vertex's fan, or the faces between two of
    the vertex's creases or borders) whose angles sum to less than min_angle: a result that keeps
    the vertex, its creases and its borders cannot open it. (V, F) is the input as the batch
    script repairs it, parts touching at a vertex apart (core.split_nonmanifold_vertices), so that
    each fan's border turns alone."""
    try:
        F = np.asarray(core.orient_faces(V, F)[0], dtype=np.int64)  # a sharp edge needs agreeing normals
    except ValueError:
        pass
    n = len(V)
    half = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
    face = np.tile(np.arange(len(F)), 3)
    key = np.minimum(half[:, 0], half[:, 1]) * n + np.maximum(half[:, 0], half[:, 1])
    order = np.argsort(key, kind="stable")
    _, first, count = np.unique(key[order], return_index=True, return_counts=True)
    border = half[order[first[count == 1]]]
    ends = np.bincount(border.ravel(), minlength=n)
    turns = set(np.nonzero(ends > 2)[0].tolist())
    nxt = dict(zip(border[:, 0].tolist(), border[:, 1].tolist()))
    prv = dict(zip(border[:, 1].tolist(), border[:, 0].tolist()))
    for v in np.nonzero(ends == 2)[0].tolist():
        if v in nxt and v in prv and _angle_deg(V[v] - V[prv[v]], V[nxt[v]] - V[v]) > TURN_DEG:
            turns.add(v)
    normal = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    pair = first[count == 2]
    bend = _angle_deg(normal[face[order[pair]]], normal[face[order[pair + 1]]])
    sharp = np.bincount(half[order[pair]][bend > crease_deg].ravel(), minlength=n)
    angles = corner_angles(V, F).ravel()
    angle_sum = np.bincount(F.ravel(), weights=angles, minlength=n)
    interior = (np.bincount(F.ravel(), minlength=n) > 0) & (ends == 0)
    cones = interior & (np.abs(360.0 - angle_sum) > CONE_DEFECT_DEG)
    sector = _sectors(F, np.stack([order[pair], order[pair + 1]], axis=1), bend <= crease_deg)
    narrow = (np.bincount(sector, weights=angles, minlength=3 * len(F)) < min_angle)[sector]
    return (np.array(sorted(turns), dtype=np.int64), np.nonzero((sharp > 2) | cones)[0],
            np.unique(F.ravel()[narrow]))


def nearest_vertex(P, V2):
    """Per point of P, the distance to the nearest vertex of V2 and that vertex's index."""
    dist, index = np.empty(len(P)), np.empty(len(P), dtype=np.int64)
    for i in range(0, len(P), 256):  # blocks keep the distance matrix small
        block = ((P[i:i + 256, None, :] - V2[None]) ** 2).sum(-1)
        index[i:i + 256] = block.argmin(1)
        dist[i:i + 256] = np.sqrt(block[np.arange(len(block)), index[i:i + 256]])
    return dist, index


def nearest_vertex_distance(P, V2):
    return nearest_vertex(P, V2)[0]


def surface_distance(P, V2, F2):
    """Distance of each point to the triangle of (V2, F2) that core.closest_faces finds."""
    tri = V2[F2[np.asarray(core.closest_faces(V2, F2, P)).ravel()]]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    # the nearest point on each triangle: inside it, or else on the nearest of its three edges
    n = np.cross(b - a, c - a)
    nn = np.maximum((n * n).sum(1), 1e-300)
    q = P - ((P - a) * n).sum(1)[:, None] * n / nn[:, None]
    inside = np.ones(len(P), dtype=bool)
    for u, w in ((a, b), (b, c), (c, a)):
        inside &= (np.cross(w - u, q - u) * n).sum(1) >= 0
    best = np.where(inside, np.linalg.norm(P - q, axis=1), np.inf)
    for u, w in ((a, b), (b, c), (c, a)):
        d = w - u
        t = np.clip(((P - u) * d).sum(1) / np.maximum((d * d).sum(1), 1e-300), 0, 1)
        best = np.minimum(best, np.linalg.norm(P - (u + t[:, None] * d), axis=1))
    return best


def corner_check(V, F, V2, F2, bound_percent, min_angle):
    """The result (V2, F2) against its input's corners: border turns and of them those without an
    output vertex; corners and of them those beyond the bound; theta_min of the result's angles
    but those at the input's tips (None when no angle is left)."""
    V, F, _ = (np.asarray(x) for x in core.split_nonmanifold_vertices(V, F))
    V, F = V.astype(np.float64), F.astype(np.int64)
    turns, corners, tips = input_corners(V, F, C.DEFAULT_CREASE_ANGLE, min_angle)
    diagonal = np.linalg.norm(V.max(0) - V.min(0))
    same = SAME_POINT * diagonal
    far = surface_distance(V[corners], V2, F2) > bound_percent / 100 * diagonal if len(corners) else np.zeros(0)
    tip_vertex = np.zeros(len(V2), dtype=bool)
    for p in V[tips]:
        tip_vertex |= np.linalg.norm(V2 - p, axis=1) <= same
    rest = corner_angles(V2, F2)[~tip_vertex[F2]]
    moved = nearest_vertex_distance(V[turns], V2) > same
    return {"turns": len(turns), "turns_moved": int(moved.sum()),
            "corners": len(corners), "corners_far": int(far.sum()),
            "theta_rest": float(rest.min()) if rest.size else None}


# ---- one run -----------------------------------------------------------------------------------


def run_one(blender, path, work, timeout, extra):
    name = os.path.basename(path)
    row = {"mesh": name, "faces": None, "status": "", "seconds": None, "note": ""}
    mesh, curves, faces, row["note"] = prepare(path, work)
    row["faces"] = faces
    report = os.path.join(work, name + "_report.json")
    output = os.path.join(work, name + "_remeshed.obj")
    for p in (report, output):
        if os.path.exists(p):
            os.remove(p)
    cmd = [blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
           os.path.join(ROOT, "blender_scripts", "remesh.py"), "--", mesh, "--report", report,
           "--output", output] + (["--curves", curves] if curves else []) + extra
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)   # Blender and anything it started
        proc.communicate()
        row.update(status="timeout", seconds=time.perf_counter() - t0)
        return row
    row["seconds"] = time.perf_counter() - t0
    errors = [l for l in err.splitlines() if l.startswith("remesh.py:")]
    if proc.returncode != 0 or not os.path.exists(report):
        row["status"] = "error"
        row["note"] = (errors[-1][len("remesh.py: "):] if errors else
                       "exit %d" % proc.returncode)[:120]
        return row
    with open(report) as f:
        r = json.load(f)
    q = r.get("remeshed") or {}
    row["status"] = "ok"
    row["theta_min"] = q.get("angle_min")
    row["small_percent"] = q.get("small_angle_percent")
    row["q_avg"] = q.get("q_avg")
    row["hausdorff"] = r.get("hausdorff_percent")
    bound = r.get("bound") or {}
    row["bound"] = bound.get("max_error_percent")
    row["bound_met"] = bound.get("met")
    row["warnings"] = sum(l.startswith("WARNING") for l in out.splitlines())
    if os.path.exists(output) and row["bound"] is not None:
        V, F = (np.asarray(x) for x in core.read_mesh(mesh))
        V, F = V.astype(np.float64), F.astype(np.int64)
        V2, F2 = (np.asarray(x) for x in core.read_mesh(output))
        V2, F2 = V2.astype(np.float64), F2.astype(np.int64)
        row.update(corner_check(V, F, V2, F2, row["bound"], r["parameters"]["min_angle"]))
        row["dense"] = core.hausdorff_percent(V, F, V2, F2, spacing=DENSE_SPACING)
    return row


# ---- the table ---------------------------------------------------------------------------------


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def table(rows):
    lines = ["| mesh | faces | status | s | θmin | % < 30° | Q_avg | Hausdorff % | dense % | bound % | "
             "bound met | border turns (moved) | corners (beyond the bound) | θmin but at tips | note |",
             "|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---|"]
    for r in rows:
        met = r.get("bound_met")
        turns = "-" if r.get("turns") is None else "%d (%d)" % (r["turns"], r["turns_moved"])
        corners = "-" if r.get("corners") is None else "%d (%d)" % (r["corners"], r["corners_far"])
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["mesh"], fmt(r["faces"], "d"), r["status"], fmt(r["seconds"], ".1f"),
            fmt(r.get("theta_min"), ".1f"), fmt(r.get("small_percent"), ".2f"),
            fmt(r.get("q_avg"), ".3f"), fmt(r.get("hausdorff"), ".3f"), fmt(r.get("dense"), ".3f"),
            fmt(r.get("bound"), ".3f"),
            "-" if met is None else ("yes" if met else "**no**"), turns, corners,
            fmt(r.get("theta_rest"), ".1f"), r["note"].replace("|", "/")))
    return "\n".join(lines)


def summary(rows):
    ok = [r for r in rows if r["status"] == "ok"]
    timeouts = [r["mesh"] for r in rows if r["status"] == "timeout"]
    errors = [r for r in rows if r["status"] == "error"]
    slow = [r["mesh"] for r in rows if r["seconds"] is not None and r["seconds"] > SLOW_SECONDS
            and (r["faces"] or 0) < SLOW_FACES]
    missed = [r["mesh"] for r in ok if r.get("bound_met") is False]
    unwarned = [r["mesh"] for r in ok if r.get("bound_met") is False and not r.get("warnings")]
    slowest = max((r for r in rows if r["seconds"] is not None), key=lambda r: r["seconds"],
                  default=None)
    theta = [r["theta_min"] for r in ok if r.get("theta_min") is not None]
    checked = [r for r in ok if r.get("turns") is not None]
    near = [r for r in ok if r.get("hausdorff") is not None and r["hausdorff"] <= PASS_HAUSDORFF]
    passed = [r for r in near if r.get("theta_min") is not None and r["theta_min"] >= PASS_THETA]
    tipped = [r["mesh"] for r in near if r not in passed and r.get("theta_rest") is not None
              and r["theta_rest"] >= PASS_THETA]
    dense_near = [r for r in near if (r.get("dense") or 0) <= PASS_HAUSDORFF]
    dense_passed = [r for r in passed if r in dense_near]
    dense_tipped = [r["mesh"] for r in dense_near if r["mesh"] in tipped]
    dense_out = [r["mesh"] for r in near if r not in dense_near]
    dense_missed = [r for r in ok if r.get("dense") is not None and r.get("bound") is not None
                    and r["dense"] > r["bound"]]
    silent = [r["mesh"] for r in ok if r not in passed and not r.get("warnings")]
    moved = [r["mesh"] for r in checked if r["turns_moved"]]
    far = [r["mesh"] for r in checked if r["corners_far"]]
    return ("%d meshes: %d ok, %d errors, %d timeouts%s; %d under %d faces over %g s; "
            "theta_min >= %g and Hausdorff <= %g %%: %d of %d results (and %d more but at the "
            "input's tips sharper than %g degrees%s; %d of the rest without a WARNING%s); "
            "with the dense Hausdorff: %d (and %d more but at tips)%s, the bound missed on %d; "
            "bound missed on %d (%d without a WARNING); border turns over %g deg: %d on %d "
            "meshes, %d moved%s; corners: %d on %d meshes, %d beyond the bound%s; "
            "theta_min median %s; slowest %s" % (
                len(rows), len(ok), len(errors), len(timeouts),
                " (%s)" % ", ".join(timeouts) if timeouts else "", len(slow), SLOW_FACES,
                SLOW_SECONDS, PASS_THETA, PASS_HAUSDORFF, len(passed), len(ok), len(tipped),
                PASS_THETA, ": %s" % ", ".join(tipped) if tipped else "",
                len(silent), " (%s)" % ", ".join(silent) if silent else "",
                len(dense_passed), len(dense_tipped),
                " (over %g %%: %s)" % (PASS_HAUSDORFF, ", ".join(dense_out)) if dense_out else "",
                len(dense_missed), len(missed), len(unwarned), TURN_DEG,
                sum(r["turns"] for r in checked), sum(1 for r in checked if r["turns"]),
                sum(r["turns_moved"] for r in checked), " (%s)" % ", ".join(moved) if moved else "",
                sum(r["corners"] for r in checked), sum(1 for r in checked if r["corners"]),
                sum(r["corners_far"] for r in checked), " (%s)" % ", ".join(far) if far else "",
                "%.1f" % float(np.median(theta)) if theta else "-",
                "%s %.1f s" % (slowest["mesh"], slowest["seconds"]) if slowest else "-"))


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        extra = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cache", default=DEFAULT_CACHE)
    p.add_argument("--work", default=os.path.join(tempfile.gettempdir(), "lwr-dataset-sweep"))
    p.add_argument("--timeout", type=float, default=180.0, help="seconds per mesh")
    p.add_argument("--only", nargs="*", help="mesh names (with or without suffix)")
    p.add_argument("--out", help="Markdown table (default: printed only)")
    p.add_argument("--blender", default=shutil.which("blender") or "blender")
    args = p.parse_args(argv)
    meshes = sorted(f for f in glob.glob(os.path.join(fetch(args.cache), "*"))
                    if f.lower().endswith(MESH_SUFFIXES))
    if args.only:
        want = set(args.only)
        meshes = [m for m in meshes if os.path.basename(m) in want
                  or os.path.splitext(os.path.basename(m))[0] in want]
    os.makedirs(args.work, exist_ok=True)
    rows = []
    for path in meshes:
        row = run_one(args.blender, path, args.work, args.timeout, extra)
        rows.append(row)
        print("%-36s %-8s %6s s  θmin %5s  H %6s%%  bound %6s%%  %s" % (
            row["mesh"], row["status"], fmt(row["seconds"], ".1f"), fmt(row.get("theta_min"), ".1f"),
            fmt(row.get("hausdorff"), ".3f"), fmt(row.get("bound"), ".3f"), row["note"]),
            flush=True)
    text = table(rows) + "\n\n" + summary(rows) + "\n"
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    print(summary(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
