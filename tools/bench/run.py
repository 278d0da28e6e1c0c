#!/usr/bin/env python3
"""Runs every benchmark of rigid and its peers from a build directory and writes their JSON.

Called by tools/bench/run_all.sh (which configures and builds first); report.py turns the JSON
into plots and tables. Sections run in this order, the World's benchmarks last (its timings
move while the contact solver is being worked on, so they are the ones re-run most often):

  step        bench_step, bench_exact_integrators       free bodies, ns per body-step
  collision   collision_bench, bench_mesh_mass          narrow / broad phase, mesh mass properties
  precision   work_precision; the peers on the same free-body problems
  bounce      the bouncing ball, dt swept: rigid's bounce example (every integrator, with and
              without exact collision times) and the peers
  scenes      pile / stack / bounce: rigid's examples and the peers, repeated (medians)
  joints      pendulum / chain: rigid's examples and the peers on the same scenes
  world       bench_world                               scenes, N scaling, the skips

Usage: run.py --build-dir DIR --out DIR [--quick] [--sections step,world,...]
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

SECTIONS = ["step", "collision", "precision", "bounce", "scenes", "joints", "world"]


def log(message):
    print(f"[bench {time.strftime('%H:%M:%S')}] {message}", flush=True)


def commit():
    """The checkout's short commit, marked where the work tree differs from it."""
    try:
        head = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "diff", "--quiet", "HEAD", "--"]).returncode != 0
        return head + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def load_average():
    return list(os.getloadavg())


class Runner:
    def __init__(self, build, out, quick):
        self.build = build
        self.out = out
        self.quick = quick
        self.failures = []

    def program(self, *parts):
        path = os.path.join(self.build, *parts)
        if not os.path.exists(path):
            raise SystemExit(f"run.py: {path} is missing: build it first (tools/bench/run_all.sh builds everything)")
        return path

    def optional_program(self, *parts):
        path = os.path.join(self.build, *parts)
        return path if os.path.exists(path) else None

    def json_of(self, command):
        """Runs a program that prints one JSON object; a failure is recorded, not fatal."""
        result = subprocess.run(command, capture_output=True, text=True)
        if result.returncode != 0:
            self.failures.append({"command": command, "stderr": result.stderr[-2000:]})
            log(f"FAILED ({result.returncode}): {' '.join(command)}\n{result.stderr[-500:]}")
            return None
        try:
            return json.loads(result.stdout)
        except json.JSONDecodeError:
            pass
        # Else the object is the last line; anything a library printed before it is not ours.
        lines = [l for l in result.stdout.splitlines() if l.startswith("{")]
        if not lines:
            self.failures.append({"command": command, "stdout": result.stdout[-2000:]})
            log(f"FAILED (no JSON): {' '.join(command)}")
            return None
        return json.loads(lines[-1])

    def google_benchmark(self, name, binary, extra=()):
        """A Google Benchmark program, its JSON written by the library itself."""
        path = os.path.join(self.out, f"{name}.json")
        repetitions = 1 if self.quick else 3
        min_time = 0.01 if self.quick else 0.1
        command = [binary, f"--benchmark_out={path}", "--benchmark_out_format=json",
                   f"--benchmark_repetitions={repetitions}", f"--benchmark_min_time={min_time}",
                   "--benchmark_report_aggregates_only=false"] + list(extra)
        log(f"{name}: {' '.join(command[1:])}")
        result = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if result.returncode != 0:
            self.failures.append({"command": command, "stderr": result.stderr[-2000:]})
            log(f"FAILED: {name}\n{result.stderr[-500:]}")

    def write(self, name, data):
        with open(os.path.join(self.out, f"{name}.json"), "w") as f:
            json.dump(data, f, indent=1)


def section_step(r):
    r.google_benchmark("bench_step", r.program("benchmarks/core/bench_step"),
                       ["--benchmark_filter=/(1|10|100|1000|10000)$"] if r.quick else [])
    r.google_benchmark("bench_exact", r.program("benchmarks/exact/bench_exact_integrators"))


def section_collision(r):
    r.google_benchmark("collision", r.program("benchmarks/collision/collision_bench"),
                       ["--benchmark_filter=narrow/|/1000$|/100$"] if r.quick else [])
    r.google_benchmark("mesh", r.program("benchmarks/mesh/bench_mesh_mass"),
                       ["--benchmark_filter=/(48|10000)$"] if r.quick else [])


def peer_programs(r):
    peers = {}
    for engine in ("bullet", "ode", "mujoco"):
        path = r.optional_program("benchmarks/peers", f"peer_{engine}")
        if path:
            peers[engine] = path
    if not peers:
        log("no peer programs in the build (configure with -DRIGID_BENCH_PEERS=ON): peers skipped")
    return peers


# The peers' variants on free bodies: ODE's two steppers integrate a free body identically
# (no constraints), so only its direct one runs.
FREE_BODY_VARIANTS = {"bullet": ["default"], "ode": ["step"], "mujoco": ["euler", "rk4", "implicit"]}
PROBLEM_STEPS = {  # as benchmarks/precision/free_body_problems.hpp
    "racket": [1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5],
    "thin": [2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5],
    "projectile": [1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5],
}
INTEGRATORS = ["euler", "semi-implicit-euler", "midpoint", "heun", "rk3", "rk4", "lie-euler", "lie-rk4",
               "gyroscopic-implicit-euler", "split2", "split4", "exact-free", "exact-free-kick"]
BOUNCE_STEPS = [1 / 60, 1 / 120, 1 / 240, 1 / 480, 1 / 960, 1 / 1920, 1 / 3840]


def section_precision(r):
    steps = 3 if r.quick else 8
    command = [r.program("benchmarks/precision/work_precision"), "--steps", str(steps),
               "--min-time", "0.01" if r.quick else "0.05"]
    if r.quick:
        command += ["--reference-check", "no"]
    log("work_precision " + " ".join(command[1:]))
    rigid = r.json_of(command)
    if rigid is not None:
        r.write("work_precision", rigid)

    peers = peer_programs(r)
    points = []
    for engine, path in peers.items():
        for variant in FREE_BODY_VARIANTS[engine]:
            for problem, dts in PROBLEM_STEPS.items():
                for dt in dts[:steps]:
                    log(f"peer {engine} {variant} {problem} dt={dt:g}")
                    j = r.json_of([path, "--scene", problem, "--variant", variant, "--dt", repr(dt),
                                   "--repeat", "1" if r.quick else "3", "--json"])
                    if j is not None:
                        points.append(j)
    r.write("peers_free_body", points)


def section_bounce(r):
    """The bouncing ball: rigid's bounce example (integrator and --toi) and the peers, dt swept."""
    peers = peer_programs(r)
    bounce = r.optional_program("examples/bounce/bounce")
    runs = []
    dts = BOUNCE_STEPS[1:5] if r.quick else BOUNCE_STEPS
    repeats = 1 if r.quick else 3
    integrators = ["semi-implicit-euler", "rk4"] if r.quick else INTEGRATORS
    for dt in dts:
        log(f"bounce dt={dt:g}")
        if bounce:
            for integrator in integrators:
                for toi in ("exact", "none"):
                    samples = [r.json_of([bounce, "--radius", "0.1", "--height", "1", "--restitution", "0.5",
                                          "--dt", repr(dt), "--toi", toi, "--integrator", integrator, "--json"])
                               for _ in range(repeats)]
                    samples = [s for s in samples if s]
                    if samples:
                        j = samples[0]
                        j["wall_seconds"] = statistics.median(s["wall_seconds"] for s in samples)
                        j.update({"engine": "rigid", "variant": f"{integrator}, toi {toi}", "dt": dt})
                        runs.append(j)
        for engine, path in peers.items():
            for variant in {"bullet": ["default"], "ode": ["step"], "mujoco": ["euler"]}[engine]:
                j = r.json_of([path, "--scene", "bounce", "--variant", variant, "--dt", repr(dt), "--json"])
                if j is not None:
                    runs.append(j)
    r.write("bounce_sweep", runs)


def median_record(samples, keys):
    out = dict(samples[0])
    for k in keys:
        values = [s[k] for s in samples if k in s]
        if values:
            out[k] = statistics.median(values)
    out["repetitions"] = len(samples)
    out["ms_per_step_samples"] = [s.get("ms_per_step") for s in samples]
    return out


def section_scenes(r):
    """Issue 5's comparison: the same scenes, rigid's examples beside the peers."""
    repeats = 1 if r.quick else 3
    steps = "240" if r.quick else "1200"
    peers = peer_programs(r)
    rows = []

    def repeated(label, command, extra=None):
        samples = [s for s in (r.json_of(command) for _ in range(repeats)) if s]
        if samples:
            rec = median_record(samples, ["ms_per_step", "wall_seconds"])
            rec["label"] = label
            rec["command"] = " ".join(os.path.relpath(c, r.build) if os.path.isabs(c) else c for c in command)
            rec.update(extra or {})
            rows.append(rec)

    examples = {name: r.optional_program("examples", name, name) for name in ("pile", "stack", "bounce")}
    for shape in ("sphere", "box"):
        log(f"scene pile {shape}")
        if examples["pile"]:
            repeated(f"pile {shape}", [examples["pile"], "--shape", shape, "--steps", steps, "--json"],
                     {"engine": "rigid", "variant": "default", "scene": "pile", "shape": shape})
        for engine, path in peers.items():
            if engine == "mujoco":
                continue  # see below: far too slow at 1 000 bodies in MuJoCo 2.2
            variant = "quickstep" if engine == "ode" else "default"
            repeated(f"pile {shape}", [path, "--scene", "pile", "--shape", shape, "--variant", variant,
                                       "--steps", steps, "--json"])
    # MuJoCo 2.2.2 on a 125-body pile (grid 5), the size it can run in reasonable time, beside
    # the others on the same small pile.
    for shape in ("sphere", "box"):
        log(f"scene small pile {shape}")
        if examples["pile"]:
            repeated(f"pile-125 {shape}", [examples["pile"], "--shape", shape, "--grid", "5", "--steps", steps, "--json"],
                     {"engine": "rigid", "variant": "default", "scene": "pile", "shape": shape})
        for engine, path in peers.items():
            variant = {"ode": "quickstep", "mujoco": "euler"}.get(engine, "default")
            repeated(f"pile-125 {shape}", [path, "--scene", "pile", "--shape", shape, "--grid", "5",
                                           "--variant", variant, "--steps", steps, "--json"])
    log("scene stack")
    if examples["stack"]:
        repeated("stack 10", [examples["stack"], "--boxes", "10", "--json"],
                 {"engine": "rigid", "variant": "default", "scene": "stack"})
    for engine, path in peers.items():
        for variant in {"bullet": ["default"], "ode": ["step", "quickstep"], "mujoco": ["euler", "implicit"]}[engine]:
            repeated("stack 10", [path, "--scene", "stack", "--variant", variant, "--json"])
    log("scene bounce")
    if examples["bounce"]:
        for toi in ("exact", "none"):
            repeated(f"bounce toi {toi}", [examples["bounce"], "--radius", "0.1", "--height", "1", "--restitution", "0.5",
                                           "--toi", toi, "--json"],
                     {"engine": "rigid", "variant": f"rk4, toi {toi}", "scene": "bounce"})
    for engine, path in peers.items():
        for variant in {"bullet": ["default"], "ode": ["step"], "mujoco": ["euler"]}[engine]:
            repeated("bounce", [path, "--scene", "bounce", "--variant", variant, "--json"])
    r.write("scenes", rows)


def section_joints(r):
    """The jointed scenes (scenes/joints.hpp): rigid's pendulum and chain examples beside the peers.
    One run each: the figures are deterministic but for ms/step, which is a mean over the run's steps."""
    peers = peer_programs(r)
    rows = []
    examples = {name: r.optional_program("examples", name, name) for name in ("pendulum", "chain")}
    variants = {"bullet": ["default"], "ode": ["step", "quickstep"], "mujoco": ["euler", "implicit"]}
    # A rod between two points is a joint of ODE (DBall) only; the others refuse the scene.
    has_rod = {"bullet": False, "ode": True, "mujoco": False}

    def run(label, command, extra=None):
        rec = r.json_of(command)
        if rec:
            rec["label"] = label
            rec["command"] = " ".join(os.path.relpath(c, r.build) if os.path.isabs(c) else c for c in command)
            rec.update(extra or {})
            rows.append(rec)

    time = "20" if r.quick else "100"
    for joint in ("hinge", "ball", "distance"):
        for amplitude in ("90", "170"):
            label = f"pendulum {joint} {amplitude}"
            log(f"scene {label}")
            common = ["--length", "1", "--amplitude", amplitude, "--dt", str(1 / 240), "--time", time, "--joint", joint]
            if examples["pendulum"]:
                run(label, [examples["pendulum"], *common, "--json"],
                    {"engine": "rigid", "variant": "default", "scene": "pendulum", "amplitude_deg": float(amplitude)})
            for engine, path in peers.items():
                if joint == "distance" and not has_rod[engine]:
                    continue
                for variant in variants[engine]:
                    run(label, [path, "--scene", "pendulum", "--variant", variant, *common, "--json"])
    for end_mass in ("0", "10"):
        for dt in (1 / 60, 1 / 240):
            label = f"chain 20 end {end_mass} dt {dt:.4g}"
            log(f"scene {label}")
            common = ["--links", "20", "--link-length", "0.1", "--end-mass", end_mass, "--dt", str(dt), "--time", "10"]
            if examples["chain"]:
                run(label, [examples["chain"], *common, "--json"],
                    {"engine": "rigid", "variant": "default", "scene": "chain", "dt": dt, "end_mass": float(end_mass)})
            for engine, path in peers.items():
                for variant in variants[engine]:
                    run(label, [path, "--scene", "chain", "--variant", variant, *common, "--json"])
    r.write("joints", rows)


def section_world(r):
    r.google_benchmark("bench_world", r.program("benchmarks/world/bench_world"),
                       ["--benchmark_filter=scene/|skip/|scaling/.*/(5|7|10)/"] if r.quick else [])


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--quick", action="store_true", help="few sizes, one repetition: minutes, not a result")
    parser.add_argument("--sections", default=",".join(SECTIONS), help="comma-separated subset of " + ",".join(SECTIONS))
    args = parser.parse_args()
    wanted = args.sections.split(",")
    unknown = [s for s in wanted if s not in SECTIONS]
    if unknown:
        parser.error(f"unknown section(s) {', '.join(unknown)}; known: {', '.join(SECTIONS)}")
    os.makedirs(args.out, exist_ok=True)
    r = Runner(os.path.abspath(args.build_dir), os.path.abspath(args.out), args.quick)
    loads = {}
    for name, run in (("step", section_step), ("collision", section_collision), ("precision", section_precision),
                      ("bounce", section_bounce), ("scenes", section_scenes), ("joints", section_joints),
                      ("world", section_world)):
        if name in wanted:
            before = load_average()
            started = time.time()
            run(r)
            loads[name] = {"load_average_before": before, "load_average_after": load_average(),
                           "seconds": round(time.time() - started, 1), "commit": commit(),
                           "date": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime())}
    # Merged with an earlier run's record, so that re-running one section keeps the others'.
    record_path = os.path.join(r.out, "run.json")
    record = {}
    if os.path.exists(record_path):
        with open(record_path) as f:
            record = json.load(f)
    record.setdefault("sections", {}).update(loads)
    record["quick"] = args.quick
    record["failures"] = r.failures
    with open(record_path, "w") as f:
        json.dump(record, f, indent=1)
    if r.failures:
        log(f"{len(r.failures)} program run(s) failed; see {record_path}")
        sys.exit(1)


if __name__ == "__main__":
    main()
