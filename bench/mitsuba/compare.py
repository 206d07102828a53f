#!/usr/bin/env python3
"""Peer comparison of turbid against Mitsuba 3 (issue 2: "Agreement with Mitsuba 3" and "Speed").

For every scene in tests/scenes/ (default: cbox, bunny, spheres, glass, metal, roughgold)
this script

  1. renders it with Mitsuba 3 `scalar_spectral` at --spp with seeds 0 and 1 (the reference and
     its noise estimate) and, unless --no-llvm, with `llvm_ad_spectral` (seeds 0 and 1, plus a
     warm re-render of seed 0 for timing);
  2. renders it with turbid (`target/release/turbid render SCENE -o OUT.exr --spp N --seed S
     --threads T -D spp=N -D seed=S`) with seeds 0 and 1, and once more at --spp/4 (seed 2) so that
     start-up (parsing, mesh loading, BVH build) can be subtracted from the timing;
  3. compares the images:
       * per-channel image means of the seed-averaged renders; |relative difference| < 1 % passes;
       * a 4x4-block-averaged per-channel difference map, divided by the noise level of each
         block estimated from the two independent seeds of each renderer (see `block_test`);
         the fraction of blocks (x channels) beyond 3 sigma must stay below --max-outliers
         (default 1 %; pure Gaussian noise gives 0.27 %);
     and, as a calibration of the test itself, the same comparison of Mitsuba llvm_ad_spectral
     against Mitsuba scalar_spectral (two implementations of one renderer: must pass);
  4. reports samples per second (width*height*spp / seconds) for turbid `path` vs Mitsuba
     scalar_spectral and llvm_ad_spectral, and the ratios.

Timing definitions (all wall-clock, same thread count for everyone, default 2). The machine may be
shared, so every time is measured several times (--repeat R, default 2: R-1 timing-only renders
on top of the comparison renders) and the minimum, the least disturbed run, is used:
  * Mitsuba: `mi.render()` time in-process, i.e. after `mi.load_file` (parse, mesh load, BVH
    build) has finished. scalar: min over the seed-0/seed-1 renders and the repeats. llvm: min
    over the renders after the first (the first one JIT-compiles the kernel, or loads it from
    Dr.Jit's on-disk cache ~/.drjit; its time is printed first).
  * turbid: (spp - spp/4) * pixels / (min t(spp) - min t(spp/4)), t being the wall time of the
    whole CLI process; the difference removes start-up (parse, mesh load, BVH build, EXR write)
    the same way. The rate including start-up, spp*pixels / min t(spp), is shown too.
  * --rounds K (K > 1) adds K-1 interleaved timing rounds after the comparison, each one
    Mitsuba scalar_spectral render followed by turbid's two: the speed of a shared virtual
    machine drifts by tens of percent over minutes, and without interleaving a slow spell
    can fall on one renderer only. Every round's times enter the minima above; each round also
    gives a paired ratio of its own renders (turbid's rate from its two renders, Mitsuba's from
    its one, seconds apart), and the median and range of those are printed: the minima can
    come from different moments, the paired ratios cannot. A second paired ratio uses the render
    time turbid prints itself ("rendered in ... s", its render call alone, as mi.render() is
    Mitsuba's): one measurement per round instead of a difference of two.

Outputs go to bench/out/<scene>/ (gitignored): EXRs (linear sRGB, float32), PNG previews, a
block-z-score PNG, and bench/out/results.json + bench/out/report.txt.

Run it through bench/mitsuba/run.sh, which installs Mitsuba, numpy and libLLVM 19 if missing
and sets DRJIT_LIBLLVM_PATH. Exit status: 0 all passed, 1 a check failed, 2 turbid missing (the
Mitsuba references and timings are still produced).
"""

import argparse
import json
import os
import re
import resource
import subprocess
import sys
import time

# llvm_ad_spectral needs libLLVM >= 16; drjit reads this variable when it is imported.
LLVM_DEFAULT = "/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1"
if "DRJIT_LIBLLVM_PATH" not in os.environ and os.path.exists(LLVM_DEFAULT):
    os.environ["DRJIT_LIBLLVM_PATH"] = LLVM_DEFAULT

import numpy as np  # noqa: E402

try:
    import drjit as dr  # noqa: E402
    import mitsuba as mi  # noqa: E402
except ImportError:
    sys.exit("compare.py: the `mitsuba` Python package is missing: pip install mitsuba "
             "(or run bench/mitsuba/run.sh, which installs it)")

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SCENE_DIR = os.path.join(REPO, "tests", "scenes")
DEFAULT_SCENES = ["cbox", "bunny", "spheres", "glass", "metal", "roughgold"]
BLOCK = 4


# ----------------------------------------------------------------------------- image I/O

def read_exr(path):
    """Linear float32 HxWx3 array from an EXR (any channel layout Mitsuba's Bitmap understands)."""
    bmp = mi.Bitmap(path)
    bmp = bmp.convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.Float32, srgb_gamma=False)
    return np.array(bmp, dtype=np.float64)


def write_exr(path, img):
    mi.Bitmap(np.ascontiguousarray(img, dtype=np.float32)).write(path)


def write_png(path, img):
    """sRGB-encoded 8-bit preview of a linear image."""
    bmp = mi.Bitmap(np.ascontiguousarray(img, dtype=np.float32))
    bmp = bmp.convert(mi.Bitmap.PixelFormat.RGB, mi.Struct.Type.UInt8, srgb_gamma=True)
    bmp.write(path)


# ----------------------------------------------------------------------------- statistics

def block_means(img, b=BLOCK):
    h, w, c = img.shape
    h, w = h - h % b, w - w % b
    return img[:h, :w].reshape(h // b, b, w // b, b, c).mean(axis=(1, 3))


def smooth_blocks(v, r=1):
    """Mean over the (2r+1)^2 neighbourhood of each block (edge-replicated)."""
    p = np.pad(v, ((r, r), (r, r), (0, 0)), mode="edge")
    out = np.zeros_like(v)
    for dy in range(2 * r + 1):
        for dx in range(2 * r + 1):
            out += p[dy:dy + v.shape[0], dx:dx + v.shape[1]]
    return out / (2 * r + 1) ** 2


def block_var_of_mean(x0, x1, b=BLOCK):
    """Variance of the block mean of ONE render, per block and channel, from two seeds.

    d = x0 - x1 has per-pixel variance 2 sigma^2. The second moment of d inside a block, /(2 b^2),
    would be the variance of the block mean if pixels were independent; the reconstruction filter
    (gaussian, tent: one sample lands in several pixels) correlates neighbours, so a global factor
    k = sum_b (block mean of d)^2 / sum_b (within-block second moment / b^2) corrects for it (k is
    ~1 for the box filter, ~2 for Mitsuba's default gaussian). 16 correlated pixels alone give too
    few degrees of freedom: the heavy tail of z made identical renderers fail. So the estimate is
    max(own block, mean over the 3x3 neighbouring blocks); the max keeps blocks on a sharp edge
    (e.g. a light's outline, where the variance jumps) from borrowing their neighbours' low
    variance. Checked at 64 spp on the three scenes: Mitsuba scalar_spectral seeds 0,1 vs 2,3 and
    llvm_ad_spectral vs scalar_spectral give mean z^2 0.80-1.00 and 0.17-0.46 % of blocks beyond
    3 sigma.
    """
    d = x0 - x1
    within = block_means(d * d, b) / (b * b)      # ~ 2 var(block mean) if independent
    between = block_means(d, b) ** 2               # ~ 2 var(block mean), 1 degree of freedom
    k = between.sum() / max(within.sum(), 1e-300)
    k = float(np.clip(k, 0.25, float(b * b)))
    return k * np.maximum(within, smooth_blocks(within)) / 2.0, k


def block_test(a0, a1, b0, b1, max_outliers):
    """Compare renderer A (a0, a1: seeds 0, 1) with renderer B (b0, b1) block by block.

    z = (block mean of (a0+a1)/2 - block mean of (b0+b1)/2) / sqrt(var_A/2 + var_B/2)
    per 4x4 block and channel; reports the fraction |z| > 3, mean z (bias) and mean z^2.
    """
    va, ka = block_var_of_mean(a0, a1)
    vb, kb = block_var_of_mean(b0, b1)
    ma = block_means((a0 + a1) / 2)
    mb = block_means((b0 + b1) / 2)
    # floor: a relative 1e-4 of the image mean keeps exact-zero (noise-free) blocks finite
    floor = (1e-4 * max(float(np.abs(ma).mean()), 1e-8)) ** 2
    sigma = np.sqrt(va / 2 + vb / 2 + floor)
    z = (mb - ma) / sigma
    frac = float((np.abs(z) > 3).mean())
    return {
        "blocks": int(z.shape[0] * z.shape[1]),
        "frac_over_3sigma": frac,
        "frac_over_3sigma_per_channel": [float((np.abs(z[..., c]) > 3).mean()) for c in range(3)],
        "mean_z_per_channel": [float(z[..., c].mean()) for c in range(3)],
        "mean_z2": float((z * z).mean()),
        "max_abs_z": float(np.abs(z).max()),
        "k_ref": ka,
        "k_test": kb,
        "pass": frac < max_outliers,
    }, z


def mean_test(a0, a1, b0, b1, tol):
    ma = ((a0 + a1) / 2).reshape(-1, 3).mean(axis=0)
    mb = ((b0 + b1) / 2).reshape(-1, 3).mean(axis=0)
    rel = (mb - ma) / np.maximum(np.abs(ma), 1e-12)
    # statistical uncertainty of the relative difference of the means (from the seed pairs)
    va, _ = block_var_of_mean(a0, a1)
    vb, _ = block_var_of_mean(b0, b1)
    nb = va.shape[0] * va.shape[1]
    sig = np.sqrt(va.sum(axis=(0, 1)) / 2 / nb**2 + vb.sum(axis=(0, 1)) / 2 / nb**2)
    return {
        "mean_ref": ma.tolist(),
        "mean_test": mb.tolist(),
        "rel_diff": rel.tolist(),
        "rel_sigma": (sig / np.maximum(np.abs(ma), 1e-12)).tolist(),
        "pass": bool(np.all(np.abs(rel) < tol)),
    }


def z_png(path, z):
    """|z| map: black 0, grey 1.5, white >= 3; red where any channel is beyond 3 sigma."""
    m = np.abs(z).max(axis=2)
    img = np.repeat(np.clip(m / 3, 0, 1)[..., None], 3, axis=2) ** 2.2
    img[m > 3] = [1, 0, 0]
    img = np.repeat(np.repeat(img, BLOCK, axis=0), BLOCK, axis=1)
    write_png(path, img)


# ----------------------------------------------------------------------------- renderers

def mitsuba_render(variant, scene_path, spp, seeds, threads, outdir, warm_repeat=False, extra=0):
    """Render seeds with one Mitsuba variant in-process. Returns images and timings.

    warm_repeat: render seeds[0] once more at the end (llvm: the first render JIT-compiles).
    extra: that many more timing-only renders of seeds[0]. The reported time is the minimum
    (the least disturbed on a shared machine) over all renders, excluding the first for llvm."""
    mi.set_variant(variant)
    dr.set_thread_count(threads)
    tag = "scalar" if variant.startswith("scalar") else "llvm"
    res = {"variant": variant, "renders": []}
    images = {}
    t = time.perf_counter()
    scene = mi.load_file(scene_path, spp=str(spp), seed="0")
    res["load_s"] = time.perf_counter() - t
    film = scene.sensors()[0].film()
    w, h = film.size()
    res["width"], res["height"] = int(w), int(h)
    runs = list(seeds) + [seeds[0]] * (int(warm_repeat) + extra)
    for i, seed in enumerate(runs):
        c = cpu_seconds(resource.RUSAGE_SELF)
        t = time.perf_counter()
        img = mi.render(scene, spp=spp, seed=seed)
        arr = np.array(img, dtype=np.float64)  # forces evaluation (llvm)
        dt = time.perf_counter() - t
        cpu = cpu_seconds(resource.RUSAGE_SELF) - c
        warm = i >= len(seeds)
        res["renders"].append({"seed": seed, "seconds": dt, "cpu_seconds": cpu, "warm_repeat": warm})
        if not warm:
            images[seed] = arr
            write_exr(os.path.join(outdir, f"mitsuba_{tag}_s{seed}.exr"), arr)
            if seed == seeds[0]:
                write_png(os.path.join(outdir, f"mitsuba_{tag}_s{seed}.png"), arr)
    del scene
    px = res["width"] * res["height"] * spp
    times = [r["seconds"] for r in res["renders"]]
    res["first_render_s"] = times[0]
    res["render_s"] = float(min(times[1:] if warm_repeat else times))
    cpus = [r["cpu_seconds"] for r in res["renders"]]
    res["render_cpu_s"] = float(min(cpus[1:] if warm_repeat else cpus))
    res["samples_per_cpu_s"] = px / res["render_cpu_s"]
    best = min(res["renders"][1:] if warm_repeat else res["renders"], key=lambda r: r["seconds"])
    res["best_utilisation"] = best["cpu_seconds"] / (best["seconds"] * threads)
    res["samples_per_s"] = px / res["render_s"]
    return images, res


def cpu_seconds(who):
    r = resource.getrusage(who)
    return r.ru_utime + r.ru_stime


def turbid_render(binary, scene_path, spp, seed, threads, out):
    cmd = [binary, "render", scene_path, "-o", out, "--spp", str(spp), "--seed", str(seed),
           "--threads", str(threads), "-D", f"spp={spp}", "-D", f"seed={seed}"]
    c = cpu_seconds(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    dt = time.perf_counter() - t
    cpu = cpu_seconds(resource.RUSAGE_CHILDREN) - c
    if p.returncode != 0:
        raise RuntimeError(f"turbid failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr[-2000:]}")
    tail = (p.stdout + p.stderr).strip().splitlines()[-1:] if (p.stdout + p.stderr).strip() else []
    return dt, tail, cpu


# ----------------------------------------------------------------------------- main

def fmt3(v, f="{:+.3%}"):
    return "(" + ", ".join(f.format(x) for x in v) + ")"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenes", nargs="*", default=DEFAULT_SCENES, help="scene names in tests/scenes (default: %(default)s)")
    ap.add_argument("--rounds", type=int, default=1,
                    help="interleaved timing rounds after the comparison: each renders Mitsuba "
                         "scalar_spectral once, then turbid at spp and spp/4; every time enters the "
                         "minimum, so that a slow spell of a shared machine does not fall on one "
                         "renderer only (default %(default)s: no extra rounds)")
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--turbid", default=os.path.join(REPO, "target", "release", "turbid"))
    ap.add_argument("--out", default=os.path.join(REPO, "bench", "out"))
    ap.add_argument("--repeat", type=int, default=2,
                    help="R: R-1 timing-only renders per renderer on top of the comparison renders; "
                         "the minimum time is used (default %(default)s)")
    ap.add_argument("--no-llvm", action="store_true", help="skip llvm_ad_spectral")
    ap.add_argument("--mitsuba-only", action="store_true", help="only render the Mitsuba references")
    ap.add_argument("--mean-tol", type=float, default=0.01, help="relative tolerance on channel means")
    ap.add_argument("--max-outliers", type=float, default=0.01, help="allowed fraction of blocks beyond 3 sigma")
    args = ap.parse_args()

    os.makedirs(args.out, exist_ok=True)
    have_turbid = os.access(args.turbid, os.X_OK)
    if not have_turbid and not args.mitsuba_only:
        print(f"NOTE: turbid binary not found at {args.turbid}.\n"
              f"      Build it with `cargo build --release -p turbid` (from {REPO}), then rerun.\n"
              f"      Rendering the Mitsuba references and timings only.\n", flush=True)
    run_turbid = have_turbid and not args.mitsuba_only
    use_llvm = not args.no_llvm
    if use_llvm and "llvm_ad_spectral" not in mi.variants():
        print("NOTE: this Mitsuba build has no llvm_ad_spectral variant; skipping it")
        use_llvm = False
    if use_llvm and not os.path.exists(os.environ.get("DRJIT_LIBLLVM_PATH", "")):
        print("NOTE: DRJIT_LIBLLVM_PATH does not point at a libLLVM (apt-get install libllvm19); "
              "llvm_ad_spectral may fail")

    results = {"spp": args.spp, "threads": args.threads, "mitsuba_version": mi.__version__,
               "scenes": {}}
    ok = True
    lines = []

    def say(s=""):
        print(s, flush=True)
        lines.append(s)

    say(f"Mitsuba {mi.__version__} vs turbid, spp {args.spp}, {args.threads} threads, "
        f"{os.cpu_count()} CPUs visible, load average {os.getloadavg()[0]:.2f} at start")
    results["loadavg_start"] = os.getloadavg()
    for name in args.scenes:
        scene_path = os.path.join(SCENE_DIR, name + ".xml")
        outdir = os.path.join(args.out, name)
        os.makedirs(outdir, exist_ok=True)
        r = {}
        say(f"\n=== {name} ({os.path.relpath(scene_path, REPO)}) ===")

        ms, r["mitsuba_scalar"] = mitsuba_render("scalar_spectral", scene_path, args.spp, [0, 1],
                                                 args.threads, outdir, extra=args.repeat - 1)
        ts = r["mitsuba_scalar"]
        w, h = ts["width"], ts["height"]
        px = w * h * args.spp
        say(f"resolution {w}x{h}, {args.spp} spp = {px / 1e6:.2f} M samples")
        say(f"mitsuba scalar_spectral : load {ts['load_s']:.2f} s, render "
            + ", ".join(f"{x['seconds']:.2f}" for x in ts["renders"])
            + f" s, best {ts['render_s']:.2f} s -> {ts['samples_per_s'] / 1e6:.3f} M samples/s "
            f"({ts['samples_per_cpu_s'] / 1e6:.3f} per CPU-s; CPU utilisation of the best run "
            f"{ts['best_utilisation']:.0%} of {args.threads} threads)")

        if use_llvm:
            try:
                ml, r["mitsuba_llvm"] = mitsuba_render("llvm_ad_spectral", scene_path, args.spp,
                                                       [0, 1], args.threads, outdir, warm_repeat=True,
                                                       extra=args.repeat - 1)
                tl = r["mitsuba_llvm"]
                say(f"mitsuba llvm_ad_spectral: load {tl['load_s']:.2f} s, render (first incl. JIT) "
                    + ", ".join(f"{x['seconds']:.2f}" for x in tl["renders"])
                    + f" s, best warm {tl['render_s']:.2f} s "
                    f"-> {tl['samples_per_s'] / 1e6:.3f} M samples/s "
                    f"({tl['samples_per_cpu_s'] / 1e6:.3f} per CPU-s; "
                    f"{tl['samples_per_s'] / ts['samples_per_s']:.2f}x scalar)")
                mt = mean_test(ms[0], ms[1], ml[0], ml[1], args.mean_tol)
                bt, _ = block_test(ms[0], ms[1], ml[0], ml[1], args.max_outliers)
                r["calibration_llvm_vs_scalar"] = {"means": mt, "blocks": bt}
                say(f"  calibration llvm vs scalar: means {fmt3(mt['rel_diff'])}, blocks > 3 sigma "
                    f"{bt['frac_over_3sigma']:.2%}, mean z^2 {bt['mean_z2']:.2f} "
                    f"[{'pass' if mt['pass'] and bt['pass'] else 'FAIL (test too strict?)'}]")
            except Exception as e:  # keep going without the llvm variant
                say(f"mitsuba llvm_ad_spectral: FAILED: {e}")
                r["mitsuba_llvm"] = {"error": str(e)}

        if run_turbid:
            try:
                t_full, tails, c_full, c_lows = [], [], [], []
                imgs = {}
                for seed in (0, 1):
                    out = os.path.join(outdir, f"turbid_s{seed}.exr")
                    dt, tail, cpu = turbid_render(args.turbid, scene_path, args.spp, seed, args.threads, out)
                    t_full.append(dt)
                    c_full.append(cpu)
                    tails += tail
                    imgs[seed] = read_exr(out)
                spp_lo = max(1, args.spp // 4)
                t_lows = []
                for i in range(args.repeat):
                    if i > 0:  # timing-only repeats of the full render
                        dt, _, cpu = turbid_render(args.turbid, scene_path, args.spp, 0, args.threads,
                                                   os.path.join(outdir, "turbid_timing.exr"))
                        t_full.append(dt)
                        c_full.append(cpu)
                    dt, _, cpu = turbid_render(args.turbid, scene_path, spp_lo, 2, args.threads,
                                               os.path.join(outdir, f"turbid_spp{spp_lo}_s2.exr"))
                    t_lows.append(dt)
                    c_lows.append(cpu)
                write_png(os.path.join(outdir, "turbid_s0.png"), imgs[0])
                tf, t_lo = float(min(t_full)), float(min(t_lows))
                dt = tf - t_lo
                rate = (args.spp - spp_lo) * w * h / dt if dt > 0 else float("nan")
                dc = min(c_full) - min(c_lows)
                rate_cpu = (args.spp - spp_lo) * w * h / dc if dc > 0 else float("nan")
                r["turbid"] = {"wall_s": t_full, "wall_s_low_spp": t_lows, "low_spp": spp_lo,
                               "samples_per_s": rate, "samples_per_s_incl_startup": px / tf,
                               "cpu_s": c_full, "cpu_s_low_spp": c_lows, "samples_per_cpu_s": rate_cpu,
                               "last_line": tails[-1] if tails else ""}
                say(f"turbid                  : wall {', '.join(f'{x:.2f}' for x in t_full)} s "
                    f"({spp_lo} spp: {', '.join(f'{x:.2f}' for x in t_lows)} s; best of each used) -> {rate / 1e6:.3f} M samples/s excl. start-up, "
                    f"{px / tf / 1e6:.3f} incl. ({rate_cpu / 1e6:.3f} per CPU-s)")
                if imgs[0].shape != ms[0].shape:
                    raise RuntimeError(f"image size differs: turbid {imgs[0].shape}, mitsuba {ms[0].shape}")
                mt = mean_test(ms[0], ms[1], imgs[0], imgs[1], args.mean_tol)
                bt, z = block_test(ms[0], ms[1], imgs[0], imgs[1], args.max_outliers)
                z_png(os.path.join(outdir, "z_turbid_vs_mitsuba.png"), z)
                r["turbid_vs_mitsuba"] = {"means": mt, "blocks": bt}
                say(f"  means mitsuba {fmt3(mt['mean_ref'], '{:.4f}')} turbid {fmt3(mt['mean_test'], '{:.4f}')}")
                say(f"  relative difference {fmt3(mt['rel_diff'])} (noise {fmt3(mt['rel_sigma'], '{:.3%}')}, "
                    f"tolerance {args.mean_tol:.0%}) [{'pass' if mt['pass'] else 'FAIL'}]")
                say(f"  4x4 blocks beyond 3 sigma: {bt['frac_over_3sigma']:.2%} of {bt['blocks']}x3 "
                    f"(per channel {fmt3(bt['frac_over_3sigma_per_channel'], '{:.2%}')}, allowed "
                    f"{args.max_outliers:.0%}); mean z {fmt3(bt['mean_z_per_channel'], '{:+.3f}')}, "
                    f"mean z^2 {bt['mean_z2']:.2f} [{'pass' if bt['pass'] else 'FAIL'}]")
                if args.rounds > 1:
                    os.makedirs(os.path.join(outdir, "rounds"), exist_ok=True)
                    paired = []  # per round: (wall ratio, CPU ratio) of its own renders
                    paired_own = []  # per round: against the render time turbid prints itself
                    for _ in range(args.rounds - 1):
                        _, extra_res = mitsuba_render("scalar_spectral", scene_path, args.spp, [0],
                                                      args.threads, os.path.join(outdir, "rounds"))
                        ts["renders"] += extra_res["renders"]
                        dt_hi, tail_hi, cpu_hi = turbid_render(args.turbid, scene_path, args.spp, 0,
                                                               args.threads,
                                                               os.path.join(outdir, "turbid_timing.exr"))
                        t_full.append(dt_hi)
                        c_full.append(cpu_hi)
                        dt_lo, _, cpu_lo = turbid_render(args.turbid, scene_path, spp_lo, 2, args.threads,
                                                         os.path.join(outdir, "turbid_timing_lo.exr"))
                        t_lows.append(dt_lo)
                        c_lows.append(cpu_lo)
                        m = extra_res["renders"][0]
                        n_tail = (args.spp - spp_lo) * w * h
                        if dt_hi > dt_lo and cpu_hi > cpu_lo:
                            paired.append(((n_tail / (dt_hi - dt_lo)) / (px / m["seconds"]),
                                           (n_tail / (cpu_hi - cpu_lo)) / (px / m["cpu_seconds"])))
                        # turbid's summary line: "... rendered in 1.23 s (...)", the time of its
                        # render call alone, as mi.render() is Mitsuba's.
                        own = re.search(r"rendered in ([0-9.]+) s", tail_hi[-1] if tail_hi else "")
                        if own and float(own.group(1)) > 0:
                            paired_own.append(m["seconds"] / float(own.group(1)))
                    best = min(ts["renders"], key=lambda x: x["seconds"])
                    ts["render_s"] = best["seconds"]
                    ts["render_cpu_s"] = min(x["cpu_seconds"] for x in ts["renders"])
                    ts["samples_per_s"] = px / ts["render_s"]
                    ts["samples_per_cpu_s"] = px / ts["render_cpu_s"]
                    dt = min(t_full) - min(t_lows)
                    rate = (args.spp - spp_lo) * w * h / dt if dt > 0 else float("nan")
                    dc = min(c_full) - min(c_lows)
                    rate_cpu = (args.spp - spp_lo) * w * h / dc if dc > 0 else float("nan")
                    r["turbid"].update({"wall_s": t_full, "wall_s_low_spp": t_lows, "samples_per_s": rate,
                                        "cpu_s": c_full, "cpu_s_low_spp": c_lows,
                                        "samples_per_cpu_s": rate_cpu})
                    say(f"  after {args.rounds - 1} interleaved round(s): mitsuba scalar_spectral "
                        + ", ".join(f"{x['seconds']:.2f}" for x in ts["renders"])
                        + f" s -> {ts['samples_per_s'] / 1e6:.3f} M samples/s "
                        f"({ts['samples_per_cpu_s'] / 1e6:.3f} per CPU-s); turbid wall "
                        + ", ".join(f"{x:.2f}" for x in t_full) + f" s ({spp_lo} spp: "
                        + ", ".join(f"{x:.2f}" for x in t_lows) + f" s) -> {rate / 1e6:.3f} M samples/s "
                        f"({rate_cpu / 1e6:.3f} per CPU-s)")
                    if paired:
                        wall_r = sorted(x[0] for x in paired)
                        cpu_r = sorted(x[1] for x in paired)
                        r["paired_round_ratios_vs_scalar"] = {"wall": wall_r, "cpu": cpu_r}
                        say(f"  paired rounds (each round's Mitsuba render against the turbid renders "
                            f"right after it): turbid / scalar_spectral median {float(np.median(wall_r)):.2f}x "
                            f"(range {wall_r[0]:.2f}-{wall_r[-1]:.2f}), per CPU-s median "
                            f"{float(np.median(cpu_r)):.2f}x (range {cpu_r[0]:.2f}-{cpu_r[-1]:.2f})")
                    if paired_own:
                        own_r = sorted(paired_own)
                        r["paired_round_ratios_own_render_time"] = own_r
                        say(f"  paired rounds, turbid's own render time (the 'rendered in' of its summary, "
                            f"against mi.render()): median {float(np.median(own_r)):.2f}x "
                            f"(range {own_r[0]:.2f}-{own_r[-1]:.2f})")
                ratio_s = rate / ts["samples_per_s"]
                r["speed_ratio_vs_scalar"] = ratio_s
                r["cpu_ratio_vs_scalar"] = rate_cpu / ts["samples_per_cpu_s"]
                s = f"  speed (samples/s, wall): turbid / mitsuba scalar_spectral = {ratio_s:.2f}x"
                s2 = (f"  per CPU-second (less sensitive to other load): turbid / scalar_spectral = "
                      f"{r['cpu_ratio_vs_scalar']:.2f}x")
                if use_llvm and "samples_per_s" in r.get("mitsuba_llvm", {}):
                    ratio_l = rate / r["mitsuba_llvm"]["samples_per_s"]
                    r["speed_ratio_vs_llvm"] = ratio_l
                    r["cpu_ratio_vs_llvm"] = rate_cpu / r["mitsuba_llvm"]["samples_per_cpu_s"]
                    s += f", turbid / llvm_ad_spectral = {ratio_l:.2f}x"
                    s2 += f", turbid / llvm_ad_spectral = {r['cpu_ratio_vs_llvm']:.2f}x"
                say(s)
                say(s2)
                ok &= mt["pass"] and bt["pass"]
            except Exception as e:
                say(f"turbid: FAILED: {e}")
                r["turbid"] = {"error": str(e)}
                ok = False
        results["scenes"][name] = r

    results["loadavg_end"] = os.getloadavg()
    if results["loadavg_start"][0] > 0.5:
        say(f"\nNOTE: load average was {results['loadavg_start'][0]:.2f} before this run started: other "
            "work shares the CPUs, so the wall-clock rates are unreliable; compare the per-CPU-second "
            "figures (and the CPU utilisation printed per renderer) or rerun when idle")
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(results, f, indent=2)
    with open(os.path.join(args.out, "report.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")
    say(f"\nwrote {os.path.relpath(args.out, REPO)}/results.json, report.txt and per-scene EXR/PNG")
    if not run_turbid:
        if not args.mitsuba_only:
            say("turbid was not run (binary missing): exit 2")
            return 2
        return 0
    say("ALL PASSED" if ok else "SOME CHECKS FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
