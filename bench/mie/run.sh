#!/usr/bin/env bash
# Benchmark turbid-mie against miepython (numba back end) in one run: the issue's single-sphere
# job (x = 1e4, 1000 angles, one core) and population job (40 wavelengths × power law
# 0.01–50 µm in water, σs to 1 %, × 1000 angles). Prints both times and the ratio.
#
# Usage: bench/mie/run.sh            (from the repository root; installs miepython if absent)
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${TMPDIR:-/tmp}/turbid-mie-bench"
mkdir -p "$out"

python3 -c "import miepython, numba" 2>/dev/null || pip install --quiet miepython numba

cargo bench -p turbid-mie --bench mie_speed -- --nodes "$out/nodes.json" | tee "$out/rust.txt"
MIEPYTHON_USE_JIT=1 python3 bench/mie/miepython_job.py "$out/nodes.json" | tee "$out/python.txt"

rust=$(awk '/^RUST_POPULATION_SECONDS/ {print $2}' "$out/rust.txt")
py=$(awk '/^MIEPYTHON_POPULATION_SECONDS/ {print $2}' "$out/python.txt")
python3 -c "print(f'population job: turbid-mie {float($rust):.3f} s, miepython numba {float($py):.3f} s, ratio {float($py)/float($rust):.1f}x')"
