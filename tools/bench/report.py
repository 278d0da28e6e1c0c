#!/usr/bin/env python3
"""Plots and tables from the JSON that run.py wrote: PNG figures next to the JSON, and
benchmarks/RESULTS.md (machine, compiler, flags, date, commit, medians, ratios).

Usage: report.py --results benchmarks/results/<machine> [--markdown benchmarks/RESULTS.md]

Every figure is a median over repetitions within one run (Google Benchmark: the iterations of
--benchmark_repetitions; the scene programs: separate runs); every ratio divides two figures of
the same run.
"""

import argparse
import json
import math
import os
import statistics
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

TIMING = ("Times from Google Benchmark programs and from the work-precision sweeps (rigid and peers) are "
          "the CPU time of the stepping thread (Google Benchmark's cpu_time; CLOCK_THREAD_CPUTIME_ID): at the "
          "load averages above, wall time was 2 to 6 times larger and varied by tens of percent between "
          "repetitions, while CPU time varied by about 1 %. The contact-scene table uses wall time, "
          "because the examples it runs (pile, stack, bounce) report wall time and the peers are measured "
          "the same way for it.")
RIGID_INTEGRATORS = ["euler", "semi-implicit-euler", "midpoint", "heun", "rk3", "rk4", "lie-euler", "lie-rk4",
                     "gyroscopic-implicit-euler", "split2", "split4", "exact-free", "exact-free-kick"]
# The integrators issue 8 asks to see beside RK4 and the peers in the headline figure.
HEADLINE = ["semi-implicit-euler", "rk4", "lie-rk4", "split2", "split4", "exact-free"]
# Peers: dashed lines in greys and browns with a marker per engine and settings, so they read
# apart from rigid's coloured lines.
PEER_STYLE = {("bullet", "default"): ("s", "black"), ("ode", "step"): ("D", "dimgray"),
              ("ode", "quickstep"): ("d", "gray"), ("mujoco", "euler"): ("^", "saddlebrown"),
              ("mujoco", "implicit"): ("v", "peru"), ("mujoco", "rk4"): ("o", "sienna")}


def peer_style(engine, variant):
    return PEER_STYLE.get((engine, variant), ("x", "gray"))


def rigid_colour(integrator):
    """A fixed, saturated colour per integrator (the same in every figure)."""
    palette = list(plt.cm.tab10.colors) + [plt.cm.Dark2(i) for i in range(8)]
    return palette[RIGID_INTEGRATORS.index(integrator) % len(palette)] if integrator in RIGID_INTEGRATORS else "gray"


def load(results, name):
    path = os.path.join(results, f"{name}.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


# ---- Google Benchmark JSON -----------------------------------------------------------------

def gbench_medians(data, field="cpu_time"):
    """run_name -> (median over the repetitions of `field` in ms, the entry) from the
    iteration entries (present with or without --benchmark_repetitions). CPU time by default:
    on the shared machine wall time counts the waits for a core (see TIMING below)."""
    if not data:
        return {}
    samples = defaultdict(list)
    entries = {}
    scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
    for b in data["benchmarks"]:
        if b.get("run_type") != "iteration" or b.get("error_occurred"):
            continue
        name = b.get("run_name", b["name"])
        samples[name].append(b[field] * scale[b.get("time_unit", "ns")])
        entries[name] = b
    return {k: (statistics.median(v), entries[k]) for k, v in samples.items()}


def strip_iterations(name):
    return name.split("/iterations:")[0]


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return ""
    if x == 0:
        return "0"
    if abs(x) >= 1e4 or abs(x) < 1e-3:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


# ---- free bodies ---------------------------------------------------------------------------

def free_bodies_section(results, md):
    med = gbench_medians(load(results, "bench_step"))
    if not med:
        return
    # free_bodies/<scalar>/<rep>/<integrator>/<N>: ns per body-step = time per iteration / N
    ns = {}
    for name, (ms, _) in med.items():
        parts = name.split("/")
        if len(parts) != 5 or parts[0] != "free_bodies":
            continue
        _, scalar, rep, integrator, n = parts
        ns[(scalar, rep, integrator, int(n))] = ms * 1e6 / int(n)
    sizes = sorted({k[3] for k in ns})
    fig, axes = plt.subplots(2, 2, figsize=(12, 9), sharex=True, sharey=True)
    for ax, (scalar, rep) in zip(axes.flat, [("double", "matrix"), ("double", "quaternion"),
                                             ("float", "matrix"), ("float", "quaternion")]):
        for i, integ in enumerate(RIGID_INTEGRATORS):
            xs = [n for n in sizes if (scalar, rep, integ, n) in ns]
            if xs:
                ax.plot(xs, [ns[(scalar, rep, integ, n)] for n in xs], marker="o", ms=3, label=integ,
                        color=rigid_colour(integ), ls="-" if i < 10 else ":")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{scalar}, {rep}")
        ax.grid(True, which="both", alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("bodies N")
    for ax in axes[:, 0]:
        ax.set_ylabel("ns per body-step (median)")
    axes[0, 1].legend(fontsize=7, ncol=2)
    fig.suptitle("Free torque-free bodies: cost per body-step against N (bench_step)")
    fig.tight_layout()
    fig.savefig(os.path.join(results, "free_bodies.png"), dpi=110)
    plt.close(fig)

    md.append("## Free bodies: ns per body-step (bench_step)\n")
    md.append("N torque-free 1 x 2 x 3 m boxes, h = 1 ms, no loads; median over the repetitions of the CPU time "
              "per iteration divided by N. Heap allocations in the loop: the benchmark fails if any "
              "(counter `allocations`).\n")
    show = [n for n in (1, 1000, 100000) if n in sizes]
    for scalar in ("double", "float"):
        header = ["integrator"] + [f"{rep} N={n:,}" for rep in ("matrix", "quaternion") for n in show]
        rows = []
        for integ in RIGID_INTEGRATORS:
            row = [integ] + [fmt(ns.get((scalar, rep, integ, n))) for rep in ("matrix", "quaternion") for n in show]
            rows.append(row)
        md.append(f"### {scalar}\n")
        md.append(table(header, rows) + "\n")
    md.append("![free bodies](results/{}/free_bodies.png)\n".format(os.path.basename(results)))

    exact = gbench_medians(load(results, "bench_exact"))
    if exact:
        md.append("### One body, exact and splitting integrators (bench_exact_integrators, double)\n")
        rows = [[name, fmt(ms * 1e6)] for name, (ms, _) in sorted(exact.items())]
        md.append(table(["benchmark", "ns per step"], rows) + "\n")


# ---- collision and mesh --------------------------------------------------------------------

def collision_section(results, md):
    med = gbench_medians(load(results, "collision"))
    if med:
        md.append("## Collision (collision_bench)\n")
        rows = [[name.removeprefix("narrow/"), fmt(ms * 1e3), int(e.get("contacts", 0))]
                for name, (ms, e) in sorted(med.items()) if name.startswith("narrow/")]
        md.append("Narrow phase per pair kind (a body resting 2 cm deep on another; full manifold):\n")
        md.append(table(["pair", "us per pair", "contacts"], rows) + "\n")
        rows = [[name, fmt(ms), int(e.get("pairs", 0))] for name, (ms, e) in sorted(med.items())
                if name.startswith("broad")]
        md.append("Broad phase (incremental AABB tree refit) and broad + narrow phase over N mixed bodies:\n")
        md.append(table(["benchmark / N", "ms", "pairs"], rows) + "\n")
    mesh = gbench_medians(load(results, "mesh"))
    if mesh:
        md.append("## Mesh mass properties (bench_mesh_mass)\n")
        rows = []
        for name, (ms, e) in sorted(mesh.items()):
            tri = e.get("triangles", 0)
            rows.append([name, int(tri), fmt(ms), fmt(tri / (ms * 1e-3) / 1e6) if ms > 0 else ""])
        md.append(table(["benchmark", "triangles", "ms", "M triangles/s"], rows) + "\n")


# ---- work-precision ------------------------------------------------------------------------

ERROR_LABEL = {"angle_error_rad": "orientation error |log(R_exact^T R)| (rad)",
               "omega_rel_error": "relative angular velocity error",
               "energy_rel_drift": "relative energy drift",
               "momentum_rel_drift": "relative angular momentum drift",
               "position_error": "position error (m)"}


def work(point):
    """The x of a work-precision point: CPU seconds per simulated second (wall if absent)."""
    return point.get("cpu_seconds_per_simulated_second", point["wall_seconds_per_simulated_second"])


def floor_for_log(v):
    return max(v, 1e-17)


def plot_work_precision(ax, rigid, peers, problem, scalar, rep, error, integrators):
    for i, integ in enumerate(RIGID_INTEGRATORS):
        if integ not in integrators:
            continue
        pts = sorted((work(p), p[error]) for p in rigid
                     if p["problem"] == problem and p["scalar"] == scalar and p["rotation"] == rep and p["integrator"] == integ)
        if pts:
            ax.plot([x for x, _ in pts], [floor_for_log(y) for _, y in pts], marker="o", ms=3, label=integ,
                    color=rigid_colour(integ), lw=2 if integ in HEADLINE else 1, ls="-" if i < 10 else ":")
    if scalar == "double":  # the peers are all double precision
        groups = defaultdict(list)
        for p in peers:
            if p["problem"] == problem:
                groups[(p["engine"], p["variant"])].append((work(p), p[error]))
        for (engine, variant), pts in sorted(groups.items()):
            pts.sort()
            marker, color = peer_style(engine, variant)
            name = engine if variant in ("default", "step") else f"{engine} {variant}"
            ax.plot([x for x, _ in pts], [floor_for_log(y) for _, y in pts], marker=marker, ms=6, ls="--",
                    color=color, mfc="none", label=name)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)


def work_precision_section(results, md):
    wp = load(results, "work_precision")
    peers = load(results, "peers_free_body") or []
    if not wp:
        return
    rigid = wp["points"]
    tag = os.path.basename(results)
    md.append("## Work-precision: error against run time\n")
    md.append("Each point is one whole trajectory at one step size (the sizes of "
              "benchmarks/precision/free_body_problems.hpp); x is the CPU time of the step loop per "
              "simulated second (median of >= 3 runs), y the error at the end against the closed-form "
              "solution (Jacobi elliptic functions, torque_free_solution.hpp, evaluated in long double). "
              "Peers (Bullet, ODE, MuJoCo; all double) run the same problems through benchmarks/peers/. "
              "Errors below 1e-17 are drawn at 1e-17.\n")
    for prob in wp["problems"]:
        md.append(f"- **{prob['name']}**: {prob['description']}")
    md.append("")
    problems = [p["name"] for p in wp["problems"]]
    for problem in problems:
        errors = ["angle_error_rad", "energy_rel_drift"] + (["position_error"] if problem == "projectile" else [])
        for error in errors:
            fig, axes = plt.subplots(2, 2, figsize=(13, 10), sharex=True, sharey=True)
            for ax, (scalar, rep) in zip(axes.flat, [("double", "matrix"), ("double", "quaternion"),
                                                     ("float", "matrix"), ("float", "quaternion")]):
                plot_work_precision(ax, rigid, peers, problem, scalar, rep, error, RIGID_INTEGRATORS)
                ax.set_title(f"{scalar}, {rep}")
            for ax in axes[1]:
                ax.set_xlabel("CPU seconds per simulated second")
            for ax in axes[:, 0]:
                ax.set_ylabel(ERROR_LABEL[error])
            axes[0, 0].legend(fontsize=6, ncol=2)
            fig.suptitle(f"{problem}: {ERROR_LABEL[error]} against run time")
            fig.tight_layout()
            fig.savefig(os.path.join(results, f"wp_{problem}_{error.removesuffix('_rad')}.png"), dpi=100)
            plt.close(fig)
        # The headline: double, matrix, the integrators issue 8 names, and every peer.
        fig, ax = plt.subplots(figsize=(8, 6))
        plot_work_precision(ax, rigid, peers, problem, "double", "matrix", "angle_error_rad", HEADLINE)
        ax.set_xlabel("CPU seconds per simulated second")
        ax.set_ylabel(ERROR_LABEL["angle_error_rad"])
        ax.set_title(f"{problem} (double): rigid's integrators and the peers")
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(results, f"wp_{problem}_headline.png"), dpi=110)
        plt.close(fig)
        md.append(f"### {problem}\n")
        md.append(f"![{problem} headline](results/{tag}/wp_{problem}_headline.png)\n")
        md.append(f"All integrators, representations and scalars: [angle](results/{tag}/wp_{problem}_angle_error.png), "
                  f"[energy](results/{tag}/wp_{problem}_energy_rel_drift.png)"
                  + (f", [position](results/{tag}/wp_{problem}_position_error.png)" if problem == "projectile" else "")
                  + "\n")
        # A table at one step size: 1 ms where the problem has it, else its fourth.
        dts = sorted({p["dt"] for p in rigid if p["problem"] == problem}, reverse=True)
        dt = 1e-3 if 1e-3 in dts else (dts[min(3, len(dts) - 1)] if dts else None)
        if dt is None:
            continue
        rows = []
        for p in rigid:
            if p["problem"] == problem and p["dt"] == dt and p["scalar"] == "double":
                rows.append([p["integrator"], p["rotation"], fmt(p["angle_error_rad"]), fmt(p["omega_rel_error"]),
                             fmt(p["energy_rel_drift"]), fmt(p["momentum_rel_drift"]), fmt(p["position_error"]),
                             fmt(work(p) * 1e3)])
        for p in peers:
            if p["problem"] == problem and abs(p["dt"] - dt) < 1e-15:
                rows.append([f"**{p['engine']} {p['variant']}**", "", fmt(p["angle_error_rad"]), fmt(p["omega_rel_error"]),
                             fmt(p["energy_rel_drift"]), fmt(p["momentum_rel_drift"]), fmt(p["position_error"]),
                             fmt(work(p) * 1e3)])
        md.append(f"At dt = {dt:g} s (double):\n")
        md.append(table(["integrator", "rotation", "angle (rad)", "omega rel", "energy drift", "momentum drift",
                         "position (m)", "CPU ms per simulated s"], rows) + "\n")
    if wp.get("reference_check"):
        md.append("### The reference, cross-checked\n")
        md.append("The closed-form solution against an independent long double RK4 run on the racket problem "
                  "(work_precision's reference_check). Halving the step does not shrink the difference: RK4's "
                  "own error there is below 1e-11 rad (fourth order from about 1e-5 rad at 1 ms), so what is "
                  "left is long double round-off amplified near the separatrix, far below every error plotted "
                  "above 1e-10.\n")
        rows = [[c["dt"], c["steps"], fmt(c["angle_rad_vs_closed_form"]), fmt(c["omega_rel_vs_closed_form"]),
                 fmt(c["energy_rel_drift"])] for c in wp["reference_check"]]
        md.append(table(["dt (s)", "steps", "angle (rad)", "omega rel", "energy drift"], rows) + "\n")


def bounce_section(results, md):
    runs = load(results, "bounce_sweep")
    if not runs:
        return
    tag = os.path.basename(results)
    groups = defaultdict(list)
    for r in runs:
        apex, expected = r.get("apex_heights", []), r.get("expected_apex_heights", [])
        k = min(3, len(apex), len(expected))
        if k == 0:
            continue
        err = max(abs(a - e) / e for a, e in zip(apex[:k], expected[:k]))
        sim = r.get("steps", 0) * r["dt"]
        wall = r.get("wall_seconds", (r.get("ms_per_step", 0) * 1e-3) * r.get("steps", 0))
        groups[(r["engine"], r["variant"])].append((wall / sim if sim else float("nan"), err, r["dt"], apex[:3]))
    fig, axes = plt.subplots(1, 2, figsize=(14, 6), sharex=True, sharey=True)
    for panel, toi in zip(axes, ("exact", "none")):
        for (engine, variant), pts in sorted(groups.items()):
            pts = sorted(pts)
            xs, ys = [p[0] for p in pts], [floor_for_log(p[1]) for p in pts]
            if engine == "rigid":
                integ, _, mode = variant.partition(", toi ")
                if mode == toi:
                    panel.plot(xs, ys, marker="o", ms=3, color=rigid_colour(integ), label=integ,
                               lw=2 if integ in HEADLINE else 1, ls="-" if RIGID_INTEGRATORS.index(integ) < 10 else ":")
            else:
                marker, color = peer_style(engine, variant)
                panel.plot(xs, ys, marker=marker, ls="--", color=color, mfc="none", label=f"{engine} {variant}")
        panel.set_xscale("log")
        panel.set_yscale("log")
        panel.grid(True, which="both", alpha=0.3)
        panel.set_xlabel("wall seconds per simulated second")
        panel.set_title(f"rigid with --toi {toi}" + (" (exact collision times)" if toi == "exact" else ""))
    axes[0].set_ylabel("max relative error of the first 3 apex heights")
    axes[1].legend(fontsize=6, ncol=2)
    fig.suptitle("Bouncing ball (r = 0.1 m, from 1 m, e = 0.5), dt from 1/60 to 1/3840 s; peers in both panels")
    fig.tight_layout()
    fig.savefig(os.path.join(results, "wp_bounce.png"), dpi=110)
    plt.close(fig)
    md.append("### Bouncing ball, with and without exact collision times\n")
    md.append("Apex heights against h_k = e^(2k) h_0 (0.25, 0.0625, 0.015625 m); rigid through the `bounce` "
              "example (`--toi exact|none`), the peers through benchmarks/peers/ (the same apex measure). "
              "The wall time is the example's own `wall_seconds` (median of 3 runs) over the simulated time "
              "until the ball fell asleep.\n")
    md.append(f"![bounce](results/{tag}/wp_bounce.png)\n")
    rows = []
    for (engine, variant), pts in sorted(groups.items()):
        for wall, err, dt, apex in sorted(pts, key=lambda p: -p[2]):
            if abs(dt - 1 / 240) < 1e-12:
                rows.append([engine, variant, ", ".join(f"{a:.6g}" for a in apex), fmt(err)])
    md.append("At dt = 1/240 s:\n")
    md.append(table(["engine", "settings", "apex heights (m)", "max rel error"], rows) + "\n")


# ---- scenes, world -------------------------------------------------------------------------

def scenes_section(results, md):
    rows = load(results, "scenes")
    if not rows:
        return
    md.append("## Contact scenes beside the peers (issue 5's targets)\n")
    md.append("The examples `pile`, `stack`, `bounce` for rigid and `peer_<engine> --scene ...` for the peers, on "
              "the same scenes (recorded from scenes/scenes.hpp). ms/step: the median over all steps of a "
              "run, then the median over the repeated runs. Penetration: rigid's narrow phase on every "
              "engine's final poses (pile), or the deepest after any step (stack, bounce).\n")
    pile = [r for r in rows if r.get("scene") == "pile"]
    if pile:
        t = [[r["label"], r["engine"], r.get("variant", ""), fmt(r.get("ms_per_step")),
              ", ".join(fmt(x) for x in r.get("ms_per_step_samples", []) if x is not None),
              fmt(r.get("max_penetration", 0) * 1e3), r.get("bodies_moving_end", ""), fmt(r.get("max_speed_end"))]
             for r in pile]
        md.append(table(["scene", "engine", "settings", "ms/step", "runs (ms/step)", "max penetration (mm)",
                         "moving at end (> 1 cm/s)", "max speed at end (m/s)"], t) + "\n")
    stack = [r for r in rows if r.get("scene") == "stack"]
    if stack:
        t = [[r["engine"], r.get("variant", ""), r.get("stood"), fmt(r.get("top_drift_xy")), fmt(r.get("top_drift_z")),
              fmt(r.get("max_penetration", 0) * 1e3), fmt(r.get("ms_per_step"))] for r in stack]
        md.append("Stack of 10 (1 m cubes, dt = 1/60, 10 s, sleeping off):\n")
        md.append(table(["engine", "settings", "stood", "top drift xy (m)", "top drift z (m)",
                         "max penetration (mm)", "ms/step"], t) + "\n")
    bounce = [r for r in rows if r.get("scene") == "bounce"]
    if bounce:
        t = [[r["engine"], r.get("variant", ""), ", ".join(f"{a:.6g}" for a in r.get("apex_heights", [])[:4]),
              fmt(r.get("max_penetration", 0) * 1e3)] for r in bounce]
        md.append("Bounce (r = 0.1 m from 1 m, e = 0.5, dt = 1/240; exact 0.25, 0.0625, 0.015625, 0.00390625):\n")
        md.append(table(["engine", "settings", "apex heights (m)", "max penetration (mm)"], t) + "\n")


def joints_section(results, md):
    rows = load(results, "joints")
    if not rows:
        return
    md.append("## Joints beside the peers (issue 19's scenes)\n")
    md.append("The examples `pendulum` and `chain` for rigid and `peer_<engine> --scene pendulum|chain` for the "
              "peers, on the same scenes (recorded from scenes/joints.hpp) and measured by the same code: the "
              "period from the bob's passes through the lowest point against the exact (elliptic-integral) period, "
              "the energy drift max |E - E0| / E0, and the joint error as the distance between a joint's two "
              "anchors after every step (for a rod, its length error), computed from each engine's poses. "
              "MuJoCo's joints are reduced coordinates (the error is zero by construction); Bullet and MuJoCo have "
              "no rod between two points, so only ODE runs the distance pendulum. The period error of a symplectic "
              "Euler step (MuJoCo's) is O(h^2) with a coefficient that changes sign near 90 degrees: compare its "
              "170-degree rows. ms/step: the mean of the step calls of one run (rigid's pendulum: its wall time "
              "per step, measurement included).\n")
    pend = [r for r in rows if r.get("scene") == "pendulum"]
    if pend:
        t = [[r.get("joint"), fmt(r.get("amplitude_deg")), r["engine"], r.get("variant", ""), fmt(r.get("period_rel_error")),
              fmt(r.get("energy_rel_drift")), fmt(r.get("max_joint_error")), fmt(r.get("ms_per_step", 1e3 * r.get("wall_seconds", 0) / max(r.get("steps", 1), 1)))]
             for r in pend]
        md.append("Pendulum (L = 1 m, a 1 kg solid sphere of radius 0.01 m, dt = 1/240, 100 s; targets: period error "
                  "and joint error below 1e-4 and 1e-6 m, energy drift below 1e-3):\n")
        md.append(table(["joint", "amplitude (deg)", "engine", "settings", "period rel error", "energy drift",
                         "max joint error (m)", "ms/step"], t) + "\n")
    chain = [r for r in rows if r.get("scene") == "chain"]
    if chain:
        t = [[fmt(r.get("end_mass")), fmt(r.get("dt")), r["engine"], r.get("variant", ""), fmt(r.get("max_joint_error")),
              fmt(r.get("energy_rel_drift")), fmt(r.get("ms_per_step")), r.get("engine_warnings", "")] for r in chain]
        md.append("Chain (20 capsule links of 0.1 m and 0.1 kg, hinged, released horizontally, 10 s; targets at "
                  "dt = 1/60: joint error below 1e-4 m, and 1e-3 m with the 10 kg end mass):\n")
        md.append(table(["end mass (kg)", "dt (s)", "engine", "settings", "max joint error (m)", "energy drift",
                         "ms/step", "engine warnings"], t) + "\n")


def fit_exponent(ns, ts):
    """Least-squares slope of log t against log N."""
    xs = [math.log(n) for n in ns]
    ys = [math.log(t) for t in ts]
    mx, my = statistics.mean(xs), statistics.mean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


def world_section(results, md):
    med = gbench_medians(load(results, "bench_world"))
    if not med:
        return
    tag = os.path.basename(results)
    med = {strip_iterations(k): v for k, v in med.items()}
    md.append("## World step (bench_world)\n")
    md.append("Each benchmark builds its scene, advances it untimed, then times a fixed window of steps "
              "(see bench_world.cpp); median over the repetitions.\n")
    rows = [[name.removeprefix("scene/"), fmt(ms), int(e.get("bodies", 0)), int(e.get("contacts", 0)),
             int(e.get("awake", 0))] for name, (ms, e) in sorted(med.items()) if name.startswith("scene/")]
    md.append(table(["scene / size", "ms per step", "bodies", "contacts", "awake"], rows) + "\n")

    fig, ax = plt.subplots(figsize=(7, 5))
    rows = []
    for shape in ("sphere", "box"):
        everything = sorted((int(e.get("bodies", 0)), ms, int(e.get("awake", e.get("bodies", 0))))
                            for name, (ms, e) in med.items() if name.startswith(f"scaling/pile_{shape}/"))
        # A pile that has fallen asleep by the window costs next to nothing: the exponent is
        # fitted over the piles still awake in it, or it would measure sleeping, not the step.
        pts = [(n, t) for n, t, awake in everything if awake == n and t > 0]
        label = f"pile of {shape}es" if shape == "box" else f"pile of {shape}s"
        if everything:
            k = fit_exponent([n for n, _ in pts], [t for _, t in pts]) if len(pts) >= 2 else float("nan")
            ax.plot([n for n, _, _ in everything], [max(t, 1e-6) for _, t, _ in everything], marker="o",
                    label=f"{label}: t ~ N^{k:.2f} (awake piles)")
            rows.append([label, ", ".join(f"{n}: {fmt(t)}" + ("" if awake == n else f" ({awake} awake)")
                                          for n, t, awake in everything),
                         f"{k:.2f} over {len(pts)} awake piles" if len(pts) >= 2 else "n/a (fewer than 2 awake piles)"])
    if rows:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_xlabel("bodies N")
        ax.set_ylabel("ms per step (steps 241-360 after release)")
        ax.legend()
        ax.set_title("World step against N (bench_world scaling/)")
        fig.tight_layout()
        fig.savefig(os.path.join(results, "world_scaling.png"), dpi=110)
        md.append("### Time per step against N\n")
        md.append("Piles of grid^3 bodies, 1 s after release (landing), least-squares exponent of t = c N^k over "
                  "the piles whose bodies are all awake in the window (a pile asleep by then costs microseconds: "
                  "that is the sleeping, not the step):\n")
        md.append(table(["scene", "N: ms per step", "fitted k"], rows) + "\n")
        md.append(f"![world scaling](results/{tag}/world_scaling.png)\n")
    plt.close(fig)

    def ms_of(name):
        return med.get(name, (None, {}))[0]

    pairs = [("1 000 boxes resting on the ground: sleeping vs awake", "skip/carpet_box_sleeping/1000", "skip/carpet_box_awake/1000"),
             ("1 000 bodies resting on the ground: spheres vs boxes (awake)", "skip/carpet_sphere_awake/1000", "skip/carpet_box_awake/1000"),
             ("1 000 bodies in free flight: rigid::core world vs collision world", "skip/free_flight_core/1000", "skip/free_flight_collision/1000"),
             ("pile of 1 000, landed: spheres (awake) vs boxes (asleep by then)", "scene/pile_sphere_landed/10", "scene/pile_box_landed/10")]
    rows = []
    for label, a, b in pairs:
        ta, tb = ms_of(a), ms_of(b)
        if ta is not None and tb is not None:
            rows.append([label, fmt(ta), fmt(tb), fmt(ta / tb if tb else float("nan"))])
    if rows:
        md.append("### The skips (issue 5): the same bodies with and without the work\n")
        md.append(table(["skip", "with the skip (ms/step)", "without (ms/step)", "ratio"], rows) + "\n")


def header(results, md, markdown_path):
    env = load(results, "env") or {}
    run = load(results, "run") or {}
    md.append("# Benchmark results\n")
    md.append("Generated by `tools/bench/run_all.sh` (tools/bench/report.py) from the JSON in "
              f"[{os.path.relpath(results, os.path.dirname(markdown_path))}/]({os.path.relpath(results, os.path.dirname(markdown_path))}/). "
              "Re-run everything with `tools/bench/run_all.sh` (25 minutes here at load average 6 to 16), or one part with "
              "`tools/bench/run_all.sh --sections world` (sections: step, collision, precision, bounce, scenes, joints, world); "
              "`--quick` is a few minutes' check, not a result.\n")
    rows = [["machine", env.get("machine", "")], ["cpu", env.get("cpu", "")], ["cores", env.get("cores", "")],
            ["os", env.get("os", "")], ["compiler", env.get("compiler", "")],
            ["flags", env.get("flags", "")], ["date", env.get("date", "")],
            ["commit", env.get("commit", "") + (" (with uncommitted changes)" if env.get("dirty") else "")],
            ["peers", env.get("peers", "")], ["mode", "quick" if run.get("quick") else "full (3 repetitions)"]]
    md.append(table(["", ""], rows) + "\n")
    if run.get("sections"):
        md.append("Load average (1, 5, 15 min) at the start and end of each section; the machine is shared, "
                  "so absolute times carry the noise of the other jobs, and ratios within a section are "
                  "more reliable than absolute values:\n")
        rows = [[name, ", ".join(f"{x:.1f}" for x in s["load_average_before"]),
                 ", ".join(f"{x:.1f}" for x in s["load_average_after"]), s["seconds"],
                 s.get("commit", env.get("commit", "")) + (" " + s["date"] if s.get("date") else "")]
                for name, s in run["sections"].items()]
        md.append(table(["section", "load before", "load after", "seconds", "commit (date) of the run"], rows) + "\n")
    md.append(TIMING + "\n")
    if run.get("failures"):
        md.append(f"**{len(run['failures'])} program run(s) failed**; see run.json.\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--results", required=True, help="the folder run.py wrote")
    parser.add_argument("--markdown", help="where to write the Markdown report (default: results/report.md)")
    args = parser.parse_args()
    if not os.path.isdir(args.results):
        parser.error(f"{args.results} is not a folder")
    results = os.path.abspath(args.results)
    markdown = os.path.abspath(args.markdown or os.path.join(results, "report.md"))
    md = []
    header(results, md, markdown)
    work_precision_section(results, md)
    bounce_section(results, md)
    scenes_section(results, md)
    joints_section(results, md)
    world_section(results, md)
    free_bodies_section(results, md)
    collision_section(results, md)
    notes_section(results, md)
    text = "\n".join(md)
    # Image links are written relative to benchmarks/; fix them for a report written elsewhere.
    rel = os.path.relpath(os.path.dirname(results), os.path.dirname(markdown))
    if rel != "results":
        text = text.replace("](results/", f"]({rel}/")
    with open(markdown, "w") as f:
        f.write(text + "\n")
    print(f"report.py: wrote {markdown} and the PNGs in {results}")


def notes_section(results, md):
    """Hand-run measurements kept beside the generated ones (notes.md in the results folder),
    copied verbatim so that a regenerated report keeps them."""
    path = os.path.join(results, "notes.md")
    if os.path.isfile(path):
        with open(path) as f:
            md.append(f.read().rstrip("\n"))
        md.append("")


if __name__ == "__main__":
    main()
