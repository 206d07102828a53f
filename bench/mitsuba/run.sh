#!/usr/bin/env bash
# Mitsuba 3 peer comparison for turbid (issue 2). Run from anywhere:
#     bench/mitsuba/run.sh [scene ...] [--spp N] [--threads N] [--repeat R] [--rounds K] [--no-llvm]
#                          [--mitsuba-only] [--turbid BINARY]
# Scenes are tests/scenes/<name>.xml (default: cbox bunny spheres glass metal roughgold);
# results in bench/out/.
#
# What it sets up (idempotently; each step is skipped when already satisfied):
#   1. Python packages `mitsuba` (3.x, gives scalar_spectral and llvm_ad_spectral) and `numpy`:
#        pip install mitsuba numpy
#   2. LLVM >= 16 for Dr.Jit's LLVM backend (llvm_ad_spectral), from Debian:
#        apt-get install -y libllvm19        (apt-get update first if the package is unknown)
#      and DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1
#      Without it only scalar_spectral is measured (compare.py reports the llvm failure).
#   3. turbid itself is NOT built here: `cargo build --release -p turbid` first. If
#      target/release/turbid is missing, the Mitsuba references and timings are still
#      produced and the script exits with status 2.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
cd "$repo"
PY="${PYTHON:-python3}"

if ! "$PY" -c 'import mitsuba, numpy' 2>/dev/null; then
    echo "run.sh: installing mitsuba and numpy with pip" >&2
    "$PY" -m pip install --quiet mitsuba numpy
fi

LLVM_SO="${DRJIT_LIBLLVM_PATH:-}"
if [ -z "$LLVM_SO" ] || [ ! -e "$LLVM_SO" ]; then
    for cand in /usr/lib/x86_64-linux-gnu/libLLVM.so.19.1 /usr/lib/x86_64-linux-gnu/libLLVM-19.so \
                /usr/lib/llvm-19/lib/libLLVM.so.19.1 /usr/lib/aarch64-linux-gnu/libLLVM.so.19.1; do
        if [ -e "$cand" ]; then LLVM_SO="$cand"; break; fi
    done
fi
if [ -z "$LLVM_SO" ] || [ ! -e "$LLVM_SO" ]; then
    SUDO=""
    [ "$(id -u)" -ne 0 ] && command -v sudo >/dev/null && SUDO="sudo"
    if [ "$(id -u)" -eq 0 ] || [ -n "$SUDO" ]; then
        echo "run.sh: installing libllvm19 (apt-get) for llvm_ad_spectral" >&2
        $SUDO apt-get install -y -q libllvm19 >/dev/null 2>&1 \
            || { $SUDO apt-get update -q >/dev/null 2>&1 && $SUDO apt-get install -y -q libllvm19 >/dev/null; } \
            || echo "run.sh: could not install libllvm19; llvm_ad_spectral will be skipped or fail" >&2
    fi
    LLVM_SO="$(dpkg -L libllvm19 2>/dev/null | grep -m1 'libLLVM\.so\.19' || true)"
fi
if [ -n "$LLVM_SO" ] && [ -e "$LLVM_SO" ]; then
    export DRJIT_LIBLLVM_PATH="$LLVM_SO"
else
    echo "run.sh: no libLLVM 19 found; pass --no-llvm to silence the llvm_ad_spectral failure" >&2
fi

if [ ! -x target/release/turbid ]; then
    echo "run.sh: target/release/turbid is not built yet (cargo build --release -p turbid);" >&2
    echo "        rendering the Mitsuba references and timings only." >&2
fi

exec "$PY" "$here/compare.py" "$@"
