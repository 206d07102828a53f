"""The population job of crates/mie/benches/mie_speed.rs done with miepython (numba back end).

Reads the radius quadrature that turbid-mie chose (radius µm, weight N(r) dr per µm³) for each
of the 40 wavelengths and evaluates the same Mie quantities with miepython: efficiencies
(Qext, Qsca, g) and the unpolarised phase function at the same 1000 cos θ, accumulated into σs,
g and the ensemble phase function. Timed after a warm-up that compiles the numba kernels.
Prints the time and the agreement with turbid-mie's numbers.
"""
import json
import os
import sys
import time

os.environ.setdefault("MIEPYTHON_USE_JIT", "1")
import numpy as np  # noqa: E402
import miepython  # noqa: E402


def run_job(jobs, n_host, m_rel):
    out = []
    for job in jobs:
        lam_um = job["wavelength_nm"] * 1e-3
        mu = np.asarray(job["cos_theta"])
        nodes = np.asarray(job["nodes"])
        sigma_s = 0.0
        g_sum = 0.0
        phase = np.zeros_like(mu)
        for r, w in nodes:
            x = 2 * np.pi * r * n_host / lam_um
            qext, qsca, qback, g = miepython.efficiencies_mx(m_rel, x)
            cs = qsca * np.pi * r * r  # µm²
            # Unpolarised phase function normalised to 1 over 4π sr.
            p = miepython.i_unpolarized(m_rel, x, mu, norm="one")
            sigma_s += cs * w
            g_sum += g * cs * w
            phase += cs * w * p
        out.append((sigma_s * 1e6, g_sum / sigma_s, phase / (sigma_s)))
    return out


def main():
    data = json.load(open(sys.argv[1]))
    n_host = data["n_host"]
    n_p = data["n_particle"]
    m_rel = complex(n_p[0], -n_p[1]) / n_host  # miepython: n − ik
    jobs = data["jobs"]
    print(f"miepython {miepython.__version__}, MIEPYTHON_USE_JIT={os.environ.get('MIEPYTHON_USE_JIT')}")
    run_job(jobs[:1], n_host, m_rel)  # warm-up: numba compilation
    t0 = time.perf_counter()
    res = run_job(jobs, n_host, m_rel)
    dt = time.perf_counter() - t0
    n_nodes = sum(len(j["nodes"]) for j in jobs)
    worst_s = max(abs(s / j["sigma_s"] - 1) for (s, _, _), j in zip(res, jobs))
    worst_g = max(abs(g - j["g"]) for (_, g, _), j in zip(res, jobs))
    # The ensemble phase functions, compared where they carry weight (relative, median over angles).
    rel = []
    for (_, _, p), j in zip(res, jobs):
        ours = np.asarray(j["phase"])
        p = p / np.trapezoid(p, j["cos_theta"]) / (2 * np.pi)
        rel.append(np.max(np.abs(p / ours - 1)))
    print(f"miepython population job: {dt:.3f} s for {len(jobs)} wavelengths, {n_nodes} radius nodes x {len(jobs[0]['cos_theta'])} angles")
    print(f"agreement with turbid-mie: sigma_s {worst_s:.2e} rel, g {worst_g:.2e} abs, phase max rel {max(rel):.2e}")
    print(f"MIEPYTHON_POPULATION_SECONDS {dt:.6f}")

    # Single sphere x = 1e4, 1000 angles (the Rust benchmark's first job).
    mu = np.cos(np.radians(np.linspace(0, 180, 1000)))
    m = complex(1.33, -1e-8)
    miepython.i_unpolarized(m, 10.0, mu, norm="one")
    ts = []
    for _ in range(5):
        t0 = time.perf_counter()
        miepython.efficiencies_mx(m, 1e4)
        miepython.i_unpolarized(m, 1e4, mu, norm="one")
        ts.append(time.perf_counter() - t0)
    print(f"miepython sphere x=1e4, 1000 angles: median {1e3 * sorted(ts)[2]:.3f} ms, best {1e3 * min(ts):.3f} ms")
    print(f"MIEPYTHON_SPHERE_SECONDS {sorted(ts)[2]:.6f}")


if __name__ == "__main__":
    main()
