#!/usr/bin/env python3
"""A stand-in for the turbid CLI that renders with Mitsuba 3 scalar_spectral.

Accepts `render SCENE.xml -o OUT.exr --spp N --seed S --threads T [-D k=v ...]` like turbid, so
compare.py's turbid path can be exercised before turbid exists (it must then pass, since it IS
Mitsuba with other seeds):
    bench/mitsuba/run.sh --turbid bench/mitsuba/mitsuba_as_turbid.py
"""
import argparse
import os

LLVM = "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"
if "DRJIT_LIBLLVM_PATH" not in os.environ and os.path.exists(LLVM):
    os.environ["DRJIT_LIBLLVM_PATH"] = LLVM

ap = argparse.ArgumentParser()
ap.add_argument("cmd", choices=["render"])
ap.add_argument("scene")
ap.add_argument("-o", "--output", required=True)
ap.add_argument("--spp", type=int)
ap.add_argument("--seed", type=int, default=0)
ap.add_argument("--threads", type=int, default=0)
ap.add_argument("-D", action="append", default=[])
ap.add_argument("--variant", default="scalar_spectral")
a = ap.parse_args()

import drjit as dr  # noqa: E402
import mitsuba as mi  # noqa: E402

mi.set_variant(a.variant)
if a.threads:
    dr.set_thread_count(a.threads)
defs = dict(kv.split("=", 1) for kv in a.D)
scene = mi.load_file(a.scene, **defs)
# offset the seed so that these renders are independent of compare.py's Mitsuba references
img = mi.render(scene, spp=a.spp or 0, seed=a.seed + 1000)
mi.Bitmap(img).write(a.output)
print(f"rendered {a.scene} -> {a.output}")
