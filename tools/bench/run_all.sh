#!/usr/bin/env bash
# One command for all of rigid's benchmarks: configure a Release build with the benchmarks and
# the peers (Bullet, ODE, MuJoCo) on, build what the runs need, run everything with
# repetitions, and write JSON + PNG into benchmarks/results/<machine>/ and the tables into
# benchmarks/RESULTS.md.
#
#   tools/bench/run_all.sh [--quick] [--sections step,collision,precision,bounce,scenes,joints,world]
#                          [--build-dir DIR] [--machine NAME] [--no-peers] [--no-build]
#
#   --quick      few sizes, one repetition (a few minutes): checks the pipeline, not a result;
#                written to benchmarks/results/<machine>-quick/ and its report.md, so it never
#                overwrites the recorded results
#   --sections   run only these (the others' JSON from an earlier run is kept and reported)
#   --machine    the results folder's name (default: <os><version>-<cores>cpu)
#   --no-peers   configure without RIGID_BENCH_PEERS (no Bullet / ODE / MuJoCo needed)
#
# Needs, beyond the project's own packages: python3-matplotlib, and for the peers
# libbullet-dev libode-dev libmujoco-dev (apt-get install -y ...).
set -euo pipefail
cd "$(dirname "$0")/../.."

quick=0
sections=step,collision,precision,bounce,scenes,joints,world
build_dir=build/bench
peers=ON
do_build=1
. /etc/os-release
machine="${ID}${VERSION_ID}-$(nproc)cpu"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --sections) sections="$2"; shift ;;
    --build-dir) build_dir="$2"; shift ;;
    --machine) machine="$2"; shift ;;
    --no-peers) peers=OFF ;;
    --no-build) do_build=0 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "run_all.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
# Debian's interpreter, the one python3-matplotlib installs into (a pyenv or venv python3
# earlier on PATH would not see it); PYTHON=... overrides.
python="${PYTHON:-/usr/bin/python3}"
[ -x "$python" ] || python=python3
if ! "$python" -c "import matplotlib" 2>/dev/null; then
  echo "run_all.sh: python3-matplotlib is missing (apt-get install -y python3-matplotlib)" >&2
  exit 2
fi

results="benchmarks/results/${machine}"
markdown="benchmarks/RESULTS.md"
if [ "$quick" = 1 ]; then
  results="benchmarks/results/${machine}-quick"
  markdown="${results}/report.md"
fi
mkdir -p "$results"

if [ "$do_build" = 1 ]; then
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DRIGID_WARNINGS_AS_ERRORS=ON \
        -DRIGID_BUILD_BENCHMARKS=ON -DRIGID_BENCH_SWEEPS=ON -DRIGID_BENCH_PEERS="$peers" -DRIGID_BUILD_EXAMPLES=ON
  targets="bench_step bench_exact_integrators collision_bench bench_mesh_mass bench_world work_precision pile stack bounce pendulum chain"
  [ "$peers" = ON ] && targets="$targets peer_bullet peer_ode peer_mujoco"
  # shellcheck disable=SC2086
  cmake --build "$build_dir" --target $targets -j "$(nproc)"
fi

# The record of what ran where (report.py puts it at the top of RESULTS.md).
flags=$(grep -E '^CMAKE_CXX_FLAGS_RELEASE:' "$build_dir/CMakeCache.txt" | cut -d= -f2-)
extra=$(grep -E '^CMAKE_CXX_FLAGS:' "$build_dir/CMakeCache.txt" | cut -d= -f2-)
compiler=$(grep -E '^CMAKE_CXX_COMPILER:' "$build_dir/CMakeCache.txt" | cut -d= -f2-)
dirty=false
git diff --quiet HEAD -- 2>/dev/null || dirty=true
"$python" - "$results/env.json" <<EOF
import json, sys
json.dump({
  "machine": "$machine",
  "cpu": """$(lscpu | sed -n 's/^Model name: *//p' | head -1)""",
  "cores": "$(nproc)",
  "os": "$PRETTY_NAME",
  "compiler": """$($compiler --version | head -1)""",
  "flags": "Release: $flags $extra -Wall -Wextra -Wpedantic (no -march)",
  "date": "$(date -u +%Y-%m-%dT%H:%MZ)",
  "commit": "$(git rev-parse --short HEAD 2>/dev/null || echo unknown)",
  "dirty": $( [ "$dirty" = true ] && echo True || echo False ),
  "peers": """$(dpkg-query -W -f='${Package} ${Version}; ' libbullet-dev libode-dev libmujoco-dev 2>/dev/null || true)""",
}, open(sys.argv[1], "w"), indent=1)
EOF

quick_flag=()
[ "$quick" = 1 ] && quick_flag=(--quick)
status=0
"$python" tools/bench/run.py --build-dir "$build_dir" --out "$results" --sections "$sections" "${quick_flag[@]}" || status=$?
"$python" tools/bench/report.py --results "$results" --markdown "$markdown"
exit $status
