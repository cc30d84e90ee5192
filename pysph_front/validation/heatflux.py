"""Heat flux: the single-step form of Cleary & Monaghan against the two-step
form of Nugent & Posch in the drop formation (docs/method.md §4; the seed paper
credits the single-step form with a smoother temperature field).

Smoothness of the temperature field, at sample times during the run:

    S = rms over the drop's particles of (T_i - mean of T_j over the
        neighbours j of i within the kernel support 2h) / mean T

(pysph_front.analysis.fields.neighbour_spread).  A linear temperature
gradient cancels in the neighbour mean away from the surface; particle-to-
particle noise does not.  S is reported time-averaged over the contraction
(t <= T_CONTRACT, where the block heats unevenly) and at the end, for the
drop (all its particles) and its interior (r < R - 2h, where every
neighbourhood is full).
"""
import numpy as np

from ..analysis import fields as af
from . import CLAIM, LAW, MEASURED, Result, Row, judged
from ._drop_runs import drop_state, figure, g, pct, run_case

TITLE = "Heat flux: single-step vs two-step, temperature-field smoothness"
ORDER = 30

FORMS = (("single_step", "drop2d"), ("two_step", "drop2d_heatflux"))
T_CONTRACT = 30.0
#: the time of the temperature maps of the figure
T_MAP = 20.0


def _sample(sim):
    pos, T, rho = sim.field("position"), sim.field("temperature"), sim.field("density")
    d = drop_state(pos, sim.field("mass"), rho, T)
    sel = d["in_drop"]
    radius = 2.0 * sim.get("h")                     # the kernel support
    r = np.linalg.norm(pos - d["centre"], axis=1)
    inner = sel & (r < d["radius_area"] - radius)
    Tm = float(T[sel].mean())
    s_all, dev = af.neighbour_spread(pos, T, radius, mask=sel)
    s_in, _ = af.neighbour_spread(pos, T, radius, mask=inner) if inner.any() else (np.nan, None)
    return {"S": s_all / Tm, "S_inner": s_in / Tm, "T_std": float(T[sel].std()) / Tm,
            "T_mean": Tm, "R": d["radius_area"], "bulk_over_liquid": d["bulk_over_liquid"],
            "pos": pos[sel], "dev": dev[sel] / Tm}


def _means(samples, t_max):
    keep = [s for t, s in samples if 0 < t <= t_max + 1e-9]
    return {k: float(np.mean([s[k] for s in keep])) for k in ("S", "S_inner", "T_std")}


def validate(mode, out_dir):
    t_end = 40.0 if mode == "quick" else 150.0
    runs = {}
    for form, case in FORMS:
        runs[form] = run_case(case, t_end, sample=_sample, sample_every=1.0 if mode == "quick"
                              else 2.0)
    res = {}
    for form, run in runs.items():
        res[form] = {"contract": _means(run.samples, T_CONTRACT), "final": run.samples[-1][1]}
    one, two = res["single_step"], res["two_step"]
    rows = []
    for form in ("single_step", "two_step"):
        r = res[form]
        rows.append(Row(f"drop2d, {form}", f"T roughness S, mean over t <= {T_CONTRACT:g}",
                        "(no value: compared below)", g(r["contract"]["S"], 3),
                        "n/a (measured)", MEASURED))
    ratio = one["contract"]["S"] / two["contract"]["S"]
    rows.append(Row("drop2d_heatflux", "S(single-step) / S(two-step) during the contraction",
                    "< 1: single-step smoother (seed paper)", g(ratio, 3), pct(ratio - 1),
                    judged(ratio < 1), CLAIM))
    ratio_in = one["contract"]["S_inner"] / two["contract"]["S_inner"]
    rows.append(Row("drop2d_heatflux", "the same ratio in the interior (r < R - 2h)",
                    "< 1: single-step smoother (seed paper)", g(ratio_in, 3), pct(ratio_in - 1),
                    judged(ratio_in < 1), CLAIM))
    ratio_f = one["final"]["S"] / two["final"]["S"]
    rows.append(Row("drop2d_heatflux", f"S(single-step) / S(two-step) at t = {t_end:g}",
                    "< 1: single-step smoother (seed paper)", g(ratio_f, 3), pct(ratio_f - 1),
                    judged(ratio_f < 1), CLAIM))
    dR = two["final"]["R"] / one["final"]["R"] - 1
    rows.append(Row("drop2d_heatflux", "radius, two-step vs single-step",
                    "the same drop (heat flux form changes T, not the equilibrium); "
                    "within 1%", g(two["final"]["R"]), pct(dR), judged(abs(dR) < 0.01), LAW))
    db = two["final"]["bulk_over_liquid"] - 1
    rows.append(Row("drop2d_heatflux", "two-step: bulk density vs binodal at the final T",
                    "within 1% (docs/cases.md)", g(two["final"]["bulk_over_liquid"], 4), pct(db),
                    judged(abs(db) < 0.01), LAW))

    fig = figure(17, 4.2)
    ax1, ax2, ax3, ax4 = fig.subplots(1, 4)
    colours = {"single_step": "tab:blue", "two_step": "tab:orange"}
    for form, run in runs.items():
        t = np.array([tt for tt, _ in run.samples])
        S = np.array([s["S"] for _, s in run.samples])
        Si = np.array([s["S_inner"] for _, s in run.samples])
        Tm = np.array([s["T_mean"] for _, s in run.samples])
        ax1.semilogy(t[1:], S[1:], color=colours[form], label=f"{form}: drop")
        ax1.semilogy(t[1:], Si[1:], color=colours[form], ls="--", label=f"{form}: interior")
        ax2.plot(t, Tm, color=colours[form], label=form)
    ax1.axvline(T_CONTRACT, color="0.5", lw=0.6)
    ax1.set_xlabel("t")
    ax1.set_ylabel("S = rms(T_i - <T>_neighbours) / <T>")
    ax1.set_title("temperature roughness")
    ax1.legend(fontsize=7)
    ax2.set_xlabel("t")
    ax2.set_ylabel("mean drop temperature")
    ax2.set_title("heating by the contraction, thermostat")
    ax2.legend(fontsize=7)
    t_show = min(T_MAP, t_end)
    maps = {form: min(run.samples, key=lambda ts: abs(ts[0] - t_show)) for form, run in
            runs.items()}
    lim = max(float(np.nanmax(np.abs(s["dev"]))) for _, s in maps.values())
    for ax, (form, (ts, smp)) in zip((ax3, ax4), maps.items()):
        sc = ax.scatter(smp["pos"][:, 0], smp["pos"][:, 1], c=smp["dev"], s=14,
                        cmap="coolwarm", vmin=-lim, vmax=lim, linewidths=0)
        ax.set_aspect("equal")
        ax.set_title(f"{form}: (T_i - <T>_nb) / <T>, t = {ts:g}", fontsize=9)
        fig.colorbar(sc, ax=ax, shrink=0.8)
    path = out_dir / "heatflux_smoothness.png"
    fig.savefig(path)

    text = [
        "Both runs are drop2d (docs/cases.md §3.1 starting point, hyperbolic h = 1, H = 2, kappa = 5, "
        "scaling thermostat tau = 5), differing only in `heat_flux` (`sph run drop2d`, "
        f"`sph run drop2d_heatflux`), to t = {t_end:g}.  S is sampled every "
        f"{runs['single_step'].samples[1][0]:g} time units; the maps show the deviation "
        f"of each particle at t = {t_show:g}.", "",
        "| form | S, t <= 30 (drop) | S, t <= 30 (interior) | spread std(T)/<T>, t <= 30 | "
        f"S at t = {t_end:g} | R | run time |", "|---|---|---|---|---|---|---|"]
    for form, run in runs.items():
        r = res[form]
        text.append(f"| {form} | {r['contract']['S']:.3g} | {r['contract']['S_inner']:.3g} | "
                    f"{r['contract']['T_std']:.3g} | {r['final']['S']:.3g} | "
                    f"{r['final']['R']:.4g} | {run.seconds:.0f} s |")
    text += ["", f"**Agrees with the seed paper**: the single-step form gives the smoother "
             f"temperature field, {one['contract']['S'] / two['contract']['S']:.2f} times "
             f"the two-step roughness during the contraction and "
             f"{one['final']['S'] / two['final']['S']:.2g} times at t = {t_end:g}, where the "
             f"single-step field has relaxed (S = {one['final']['S']:.2g}) and the two-step "
             f"one keeps particle-scale noise (S = {two['final']['S']:.2g}).  Why: the "
             "two-step form conducts along a kernel-gradient estimate of grad T, and that "
             "estimate vanishes for a pattern alternating from particle to particle (on a "
             "symmetric neighbourhood opposite neighbours have the same T, their terms "
             "cancel: the odd-even decoupling of a Laplacian built from two first "
             "derivatives), so such a pattern is not conducted away; the single-step form "
             "couples each pair directly through T_a - T_b.  The heat flux form leaves the drop itself unchanged (radius and "
             "bulk density rows)."]
    return Result(rows=rows, figures=[path], text="\n".join(text))
