#!/usr/bin/env python3
"""Plot an example's --csv time series: energy, momentum and penetration against time (PNG).

    python3 tools/plot_timeseries.py bounce.csv            # writes bounce.png
    python3 tools/plot_timeseries.py bounce.csv -o out.png

Reads the columns the examples write (examples/common/world_csv.hpp: t, kinetic_energy,
potential_energy, total_energy, px, py, pz, Lx, Ly, Lz, contacts, max_penetration; spin's own:
t, ..., energy, Lx, Ly, Lz) and draws one panel per group that is present. The energy panel's
title gives the relative drift of the total energy, max |E(t) - E(0)| / |E(0)|, so drift shows
at a glance. Empty cells (the contacts of the final state, which no step detected) are gaps.
"""
import argparse
import csv
import math
import sys


def read_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ValueError(f"{path}: needs a header and at least one row")
    header = [h.strip() for h in rows[0]]
    if "t" not in header:
        raise ValueError(f"{path}: no 't' column (header: {','.join(header)})")
    columns = {h: [] for h in header}
    for line, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise ValueError(f"{path}:{line}: {len(row)} fields, the header has {len(header)}")
        for h, cell in zip(header, row):
            columns[h].append(float(cell) if cell.strip() else math.nan)
    return columns


def relative_drift(values):
    finite = [v for v in values if math.isfinite(v)]
    if not finite or finite[0] == 0:
        return None
    return max(abs(v - finite[0]) for v in finite) / abs(finite[0])


def plot(columns, title, out):
    import matplotlib

    matplotlib.use("Agg")  # files only, no display needed
    import matplotlib.pyplot as plt

    t = columns["t"]
    if "total_energy" in columns:
        energy = [("kinetic", "kinetic_energy"), ("potential", "potential_energy"), ("total", "total_energy")]
        total = "total_energy"
    else:
        energy = [("kinetic", "energy")] if "energy" in columns else []
        total = "energy"
    momentum = [(name, name) for name in ("px", "py", "pz", "Lx", "Ly", "Lz") if name in columns]
    penetration = [("max penetration", "max_penetration")] if "max_penetration" in columns else []
    panels = [p for p in (("energy (J)", energy), ("momentum (kg m/s, kg m²/s)", momentum),
                          ("penetration (m)", penetration)) if p[1]]
    if not panels:
        raise ValueError("no energy, momentum or penetration columns to plot")

    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(9, 2.8 * len(panels) + 0.6), squeeze=False)
    for ax, (label, series) in zip(axes[:, 0], panels):
        for name, column in series:
            ax.plot(t, columns[column], label=name, linewidth=1.2)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize="small")
        if series is energy:
            drift = relative_drift(columns[total])
            ax.set_title("energy" + (f": total moved by up to {drift:.3g} of its initial value" if drift is not None else ""))
        if series is penetration and "contacts" in columns:
            twin = ax.twinx()
            twin.step(t, columns["contacts"], where="post", color="0.6", linewidth=0.8, label="contacts")
            twin.set_ylabel("contacts", color="0.4")
    axes[-1, 0].set_xlabel("t (s)")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv", help="a CSV file an example wrote with --csv")
    parser.add_argument("-o", "--output", help="PNG to write (default: the CSV's name with .png)")
    args = parser.parse_args(argv)
    out = args.output or (args.csv[:-4] if args.csv.lower().endswith(".csv") else args.csv) + ".png"
    try:
        plot(read_columns(args.csv), args.csv, out)
    except (OSError, ValueError) as e:
        print(f"plot_timeseries: {e}", file=sys.stderr)
        return 1
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
