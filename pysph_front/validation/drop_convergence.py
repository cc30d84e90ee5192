"""Convergence of the drop itself (issue 15): the same physical drop at three
resolutions, h, H and dx scaled together by s (the particle count by s^-d,
the mass by s^d, the time step by s): its radius R, bulk density, surface
tension sigma and n = 2 frequency omega against s, with the order p and
the limit q0 of q(s) = q0 + C s^p through the three points.

Each resolution is laplace2d's drop (drop2d's 20 x 20 block: a box of side
20, T = 0.2, drop2d's physics) formed at rest to t = 150 (at s = 1 the
Laplace validation's own drop, shared through the cache), sampled at rest
over t = 10 (R, bulk density: validation._surface.bulk_state), then kicked
with the n = 2 potential flow (eps = 0.05 of R) and recorded for two
expected periods (omega from a damped cosine, as validation.oscillation
does).  sigma comes from slab2d at the same s (Kirkwood-Buff from libsph's
stress field, validation.slab's sampling), the drop's own physics.

What scaling H means: in this model the cohesive pressure -a rho^2 acts
through the kernel of width H, so H is the range of the attraction, a
physical length (the interface's width), not only a resolution: a mean-field
van der Waals fluid has sigma proportional to a rho_l^2 times its range,
so sigma is expected to fall in proportion to s, not to converge to a
non-zero value, and omega_Rayleigh ~ sigma^(1/2) with it.  The rows give the
fitted limits and orders as measured.
"""
import json
import math
import pathlib
import time

import numpy as np

from ..analysis import surface as asf
from ..run.load import load_case
from . import MEASURED, Result, Row
from . import slab as vslab
from ._surface import (bulk_state, figure, formed_drop, g, oscillate, pm, run_cached,
                       sample_static, with_stress)

TITLE = "Convergence of the drop: R, bulk density, sigma and omega at three resolutions"
ORDER = 52

#: the scale factors of h, H, dx per mode (s = 1 is laplace2d / slab2d as
#: they are; in 3D chosen so that every block edge is a whole number)
SCALES = {"quick": (1.0, 0.8), "full": (1.0, 0.8, 0.5)}
SCALES_3D = {"quick": (1.0, 0.8), "full": (1.0, 0.8, 2 / 3)}
#: the drop's block edge at s = 1 (laplace2d at dx = 1: R = 8.4; laplace3d's
#: lattice at dx = 0.825, a 12^3 block: R = 6.1), its spacing at s = 1, the
#: slab's lattice at s = 1 (slab2d: 24 x 30 at dx = 0.745; slab3d: 12 x 24 x 12
#: at dx = 0.825)
BLOCK = 20
BLOCK_3D = 12
DX = {2: 1.0, 3: 0.825}
SLAB = (24, 30)
SLAB_3D = (12, 24)
SLAB_DX = {2: 0.745, 3: 0.825}
T_FORM = {"quick": 80.0, "full": 150.0}
#: 3D: laplace3d's own t_end (round and at rest: a 3D drop settles faster)
T_FORM_3D = {"quick": 30.0, "full": 50.0}
T_SAMPLE, SAMPLES = 10.0, 6
SLAB_T_FORM = {"quick": 20.0, "full": 60.0}
SLAB_T_AVERAGE = {"quick": 10.0, "full": 40.0}
SLAB_SAMPLES = {"quick": 6, "full": 11}
#: 3D: the slab validation's own times (validation.slab T_FORM, T_AVERAGE, SAMPLES)
SLAB_3D_TIMES = {"quick": (4.0, 2.0, 3), "full": (20.0, 10.0, 6)}
EPS = 0.05
#: the n = 2 record: expected periods (omega ~ 1.25 Rayleigh in 2D, ~1.05 in
#: 3D: the report's oscillation section), samples per period
PERIODS = {"quick": 1.5, "full": 2.0}
OMEGA_GUESS = {2: 1.25, 3: 1.05}
SAMPLES_PER_PERIOD = 60
QUANTITIES = (("R", "radius R (equimolar)"), ("rho", "bulk density (long-range, r < R/2)"),
              ("rho_field", "bulk density field (r < R/2)"), ("sigma", "σ (slab, Kirkwood-Buff)"),
              ("omega", "n = 2 angular frequency ω"), ("ratio", "ω / ω_Rayleigh"))


def scaled(s, dim=2):
    """The overrides that scale h, H, dx (and mass, dt) by s."""
    return {"kernel.h": 1.0 * s, "kernel.H": 2.0 * s, "run.dt": 0.01 * s,
            "particles.mass": s**dim}


def _drop(s, mode, cache, dim=2):
    """The formed drop at scale s (cached): (sim, snapshot path)."""
    n = int(round((BLOCK if dim == 2 else BLOCK_3D) / s))
    t_form = (T_FORM if dim == 2 else T_FORM_3D)[mode]
    sim, _, path = formed_drop(f"laplace{dim}d", n, t_form, cache=cache,
                               **{**scaled(s, dim), "particles.dx": DX[dim] * s})
    return sim, path


def _slab(s, mode, cache, dim=2):
    """The formed slab at scale s (cached): (sim, snapshot path)."""
    edge, rows = SLAB if dim == 2 else SLAB_3D
    nx, ny = int(round(edge / s)), int(round(rows / s))
    dx = SLAB_DX[dim] * s
    if dim == 2:
        over = {"particles.n": [nx, ny], "domain.box_max_x": nx * dx,
                "particles.centre": [nx * dx / 2, 0.0]}
    else:   # square in x and z, periodic in both
        over = {"particles.n": [nx, ny, nx], "domain.box_max_x": nx * dx,
                "domain.box_max_z": nx * dx, "particles.centre": [nx * dx / 2, 0.0, nx * dx / 2]}
    sim = load_case(f"slab{dim}d", **scaled(s, dim), **over, **{"particles.dx": dx})
    t_form = SLAB_T_FORM[mode] if dim == 2 else SLAB_3D_TIMES[mode][0]
    return run_cached(sim, f"slab_s{s:g}", t_form, cache)


def _slab_sigma(sim, mode, dim=2):
    """Kirkwood-Buff sigma of a formed slab sampled over its averaging time."""
    t_average, n_samples = ((SLAB_T_AVERAGE[mode], SLAB_SAMPLES[mode]) if dim == 2
                            else SLAB_3D_TIMES[mode][1:])
    with_stress(sim)
    samples = []
    for t in np.linspace(sim.time, sim.time + t_average, n_samples):
        if t > sim.time:
            sim.run_until(t - 1e-9)
        samples.append(vslab.slab_sample(sim, dim))
    x = np.array([p["sigma"] for p in samples])
    mean, err = asf.mean_with_error(x)
    return float(mean), float(err)


def measure_scale(s, mode, cache, log=None, dim=2):
    """R, densities, sigma, omega of the drop at scale s.  The formed drop
    and slab come from (and go to) ``cache``; the measured point too, under
    the names of their snapshots (which hash every libsph parameter) and
    this module's settings, so a repeated report reads it back."""
    import hashlib
    t0 = time.perf_counter()
    slab_sim, slab_path = _slab(s, mode, cache, dim)
    try:
        n_slab = slab_sim.n
        sim, drop_path = _drop(s, mode, cache, dim)
    except BaseException:
        slab_sim.close()
        raise
    key = json.dumps([str(getattr(slab_path, "name", None)), str(getattr(drop_path, "name", None)),
                      s, mode, T_SAMPLE, SAMPLES, SLAB_T_AVERAGE[mode], SLAB_SAMPLES[mode], EPS,
                      PERIODS[mode], SAMPLES_PER_PERIOD] + ([] if dim == 2 else [dim]))
    point = (pathlib.Path(cache) / f"convergence_{hashlib.sha1(key.encode()).hexdigest()[:16]}.json"
             if cache is not None and slab_path is not None and drop_path is not None else None)
    if point is not None and point.is_file():
        slab_sim.close()
        sim.close()
        out = json.loads(point.read_text())
        if log:
            log(f"drop_convergence {dim}D s = {s:g}: read back")
        return out
    try:
        sigma, sigma_err = _slab_sigma(slab_sim, mode, dim)
    finally:
        slab_sim.close()
    try:
        st, _ = sample_static(sim, T_SAMPLE, SAMPLES)
        last = bulk_state(sim)
        R, rho = st["R"], st["rho"]
        wR = float(asf.rayleigh_omega(2, sigma, rho, R, dim))
        w_est = OMEGA_GUESS[dim] * wR
        t_run = PERIODS[mode] * 2 * math.pi / w_est
        rec = oscillate(sim, last, 2, EPS * w_est * R, t_run,
                        n_samples=int(PERIODS[mode] * SAMPLES_PER_PERIOD))
        N = sim.n
    finally:
        sim.close()
    fit = asf.fit_damped_cosine(rec["t"], rec["amplitude"])
    out = {"s": s, "dim": dim, "dx": DX[dim] * s, "N": N, "N_slab": n_slab, "R": R, "rho": rho, "rho_field": st["rho_field"],
           "T": st["T"], "sigma": sigma, "sigma_err": sigma_err, "omega": fit["omega"],
           "omega_err": fit["omega_err"], "gamma": fit["gamma"], "omega_R": wR,
           "ratio": fit["omega"] / wR, "seconds": time.perf_counter() - t0}
    if point is not None:
        point.write_text(json.dumps(out, default=float))
    if log:
        log(f"drop_convergence {dim}D s = {s:g}: R = {R:.3f}, rho = {rho:.4f}, sigma = {sigma:.4f} "
            f"+- {sigma_err:.4f}, omega = {fit['omega']:.5f}, ratio {out['ratio']:.3f}, "
            f"{out['seconds']:.0f} s")
    return out


def order_fit(s, q):
    """q(s) = q0 + C s^p through three points (any s_1 > s_2 > s_3): (p, q0),
    or None where the differences do not shrink as a power of s would (the
    ratio of successive differences outside the range p > 0 gives)."""
    s = np.asarray(s, dtype=np.float64)
    q = np.asarray(q, dtype=np.float64)
    if len(s) != 3 or not np.all(np.isfinite(q)):
        return None
    d1, d2 = q[0] - q[1], q[1] - q[2]
    if d2 == 0 or d1 / d2 <= 0:
        return None
    r = d1 / d2

    def f(p):
        return (s[0]**p - s[1]**p) / (s[1]**p - s[2]**p)

    lo, hi = 1e-6, 12.0
    if not f(lo) < r < f(hi):
        return None
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if f(mid) < r else (lo, mid)
    p = 0.5 * (lo + hi)
    C = d1 / (s[0]**p - s[1]**p)
    return float(p), float(q[0] - C * s[0]**p)


def measure(mode, out_dir, log=None, dim=2):
    cache = pathlib.Path(out_dir).parent / "_surface_drops"
    pts = [measure_scale(s, mode, cache, log, dim)
           for s in (SCALES if dim == 2 else SCALES_3D)[mode]]
    orders = {}
    for key, _ in QUANTITIES:
        f = order_fit([p["s"] for p in pts], [p[key] for p in pts])
        orders[key] = None if f is None else {"order": f[0], "limit": f[1]}
    return {"points": pts, "orders": orders}


def rows_for(res, dim=2):
    rows = []
    pts = res["points"]
    for key, label in QUANTITIES:
        vals = ", ".join(f"{p[key]:.5g} (s = {p['s']:g})" for p in pts)
        o = res["orders"][key]
        if o is None:
            err = ("no power law through the three points (the differences do not shrink)"
                   if len(pts) == 3 else "two resolutions: no order")
            # what was measured all the same: the change to the finest point
            a, b = pts[-2], pts[-1]
            ours = f"{b[key] / a[key] - 1:+.3%} from s = {a['s']:g} to {b['s']:g}"
        else:
            ours = f"order {o['order']:.2f}"
            if abs(o["limit"]) < 0.2 * abs(pts[-1][key]):
                err = f"limit s → 0: {g(o['limit'], 3)}, near 0 (the quantity vanishes with s)"
            else:
                err = f"limit s → 0: {g(o['limit'], 5)} ({o['limit'] / pts[-1][key] - 1:+.2%} " \
                      "from the finest)"
        rows.append(Row(f"laplace{dim}d / slab{dim}d", f"{label} at h, H, dx x s: {vals}",
                        "measured: q(s) = q0 + C s^p through the three points", ours, err,
                        MEASURED))
    return rows


def _figure(out_dir, res, dim=2):
    pts = res["points"]
    fig = figure(9.0, 4.0)
    axes = fig.subplots(1, 2)
    s = np.array([p["s"] for p in pts])
    for key, _ in QUANTITIES:
        v = np.array([p[key] for p in pts])
        axes[0].plot(s, v / v[0], "o-", label=key)
    axes[0].set_xlabel("s (h, H, dx scaled)")
    axes[0].set_ylabel("q(s) / q(1)")
    axes[0].set_xlim(0, 1.05)
    axes[0].legend(fontsize=7)
    axes[0].set_title(f"the {dim}D drop at {len(pts)} resolutions", fontsize=10)
    axes[1].errorbar(s, [p["sigma"] for p in pts], [p["sigma_err"] for p in pts], fmt="o-",
                     label="σ (slab)")
    axes[1].plot(s, [p["sigma"] / p["s"] for p in pts], "s--", label="σ / s")
    axes[1].set_xlim(0, 1.05)
    axes[1].set_xlabel("s")
    axes[1].legend(fontsize=7)
    axes[1].set_title("surface tension and the cohesion range H = 2 s", fontsize=10)
    p = pathlib.Path(out_dir) / ("drop_convergence.png" if dim == 2 else "drop_convergence3d.png")
    fig.savefig(p)
    return [str(p)]


def _text(mode, res, doc=__doc__):
    lines = [doc.split("\n\n")[1].replace("\n", " "), "",
             doc.split("\n\n")[2].replace("\n", " "), "",
             "| s | h | H | dx | N (drop) | N (slab) | R | ρ (long) | ρ field | T | σ (slab) "
             "| ω | ω_R | ω/ω_R | ω² - ω_R² | γ | run |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for p in res["points"]:
        lines.append(f"| {p['s']:g} | {p['s']:g} | {2 * p['s']:g} | {p.get('dx', p['s']):g} "
                     f"| {p['N']} "
                     f"| {p['N_slab']} | {p['R']:.3f} | {p['rho']:.4f} | {p['rho_field']:.4f} "
                     f"| {p['T']:.3f} | {pm(p['sigma'], p['sigma_err'])} "
                     f"| {pm(p['omega'], p['omega_err'])} | {p['omega_R']:.4f} "
                     f"| {p['ratio']:.3f} | {g(p['omega']**2 - p['omega_R']**2, 3)} "
                     f"| {g(p['gamma'], 3)} | {p['seconds']:.0f} s |")
    lines.append("")
    lines.append("ω² - ω_R² is what the drop's frequency holds beyond capillarity (the "
                 "arrangement's elasticity, validation shear_modulus): where σ falls with H "
                 "and that part does not, ω/ω_R grows with the resolution instead of "
                 "approaching 1.")
    lines.append("")
    return "\n".join(lines)


def validate(mode, out_dir, dim=2, doc=__doc__):
    t0 = time.perf_counter()
    out_dir = pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    res = measure(mode, out_dir, dim=dim)
    name = "drop_convergence" if dim == 2 else "drop_convergence3d"
    (out_dir / f"{name}_{mode}.json").write_text(json.dumps(res, indent=1, default=float))
    # the points' own times (a point read back from the cache keeps the time
    # it took), so the report's run time is that of a report without the cache
    here = time.perf_counter() - t0
    runs = sum(p["seconds"] for p in res["points"])
    text = _text(mode, res, doc) + (f"\nRun time: {runs / 60:.1f} min of runs ({here:.0f} s in this "
                               "report, the rest read back from the runs' cache).")
    return Result(rows=rows_for(res, dim), figures=_figure(out_dir, res, dim), text=text,
                  seconds=max(here, runs))
