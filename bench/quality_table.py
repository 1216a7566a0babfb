"""Quality of every shared test mesh, with the columns of the paper's tables.

    /usr/bin/python3 bench/quality_table.py [MESH_DIR]

Prints a markdown table; the benchmark report (bench/README.md) collects these tables.
"""
import glob
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "addon"))

from livewire_remesh import core  # noqa: E402

COLUMNS = [
    ("#v", "vertices", "{:d}"),
    ("#f", "faces", "{:d}"),
    ("Q_min", "q_min", "{:.4f}"),
    ("Q_avg", "q_avg", "{:.4f}"),
    ("θ_min", "angle_min", "{:.2f}"),
    ("mean θ_min", "angle_min_avg", "{:.2f}"),
    ("θ_max", "angle_max", "{:.2f}"),
    ("θ<30°", "small_angle_percent", "{:.2f}%"),
    ("AR_max", "ar_max", "{:.2f}"),
    ("AR_avg", "ar_avg", "{:.3f}"),
    ("regular v's", "regular_percent", "{:.1f}%"),
]


def header(first=("Model", "Method"), extra=()):
    names = list(first) + [c[0] for c in COLUMNS] + list(extra)
    return "| " + " | ".join(names) + " |\n|" + "---|" * len(names)


def row(cells, q):
    values = [fmt.format(q[key]) for _, key, fmt in COLUMNS]
    return "| " + " | ".join(list(cells) + values) + " |"


def main():
    mesh_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "..", "shared", "data", "meshes")
    paths = sorted(glob.glob(os.path.join(mesh_dir, "*.off")))
    if not paths:
        sys.exit(f"no .off meshes in {mesh_dir}")
    print(header())
    for path in paths:
        V, F = core.read_mesh(path)
        print(row((os.path.splitext(os.path.basename(path))[0], "Input"), core.quality(V, F)))


if __name__ == "__main__":
    main()
