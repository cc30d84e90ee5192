"""Tensile instability: the same drop formation with the bell-shaped cubic
spline, the cubic spline with Monaghan's artificial stress, and the
hyperbolic kernel, at the same h and H (seed paper: the hyperbolic kernel
removes the pairing; docs/method.md §5; docs/cases.md: cubic_spline pairs a fifth to
a quarter of the particles at h = 1.0 and 1.2, none at h = 0.8).

Per run, on the final state:
- clustered fraction (docs/cases.md): nearest neighbour closer than half the
  median nearest-neighbour distance; min pair / median;
- paired fraction against the bulk spacing (m / rho_bulk)^(1/2)
  (analysis.fields.pairing): once most particles have paired, the median
  itself is a pair distance and the docs/cases.md fraction under-counts;
- drops of >= 10 particles linked at LINK = 2 bulk spacings, and the
  particles shed outside them (analysis.fields.drop_pieces);
plus the paired fraction over time (figure).
"""
import numpy as np

from .. import analysis
from ..analysis import fields as af
from ..core.errors import SphError
from ..core.tables import binodal
from . import CLAIM, Result, Row, judged
from ._drop_runs import figure, g, run_case

TITLE = "Tensile instability: cubic spline, cubic spline + artificial stress, hyperbolic"
ORDER = 20

#: (label, case, overrides, full only)
RUNS = (
    ("hyperbolic, h = 1", "drop2d", {}, False),
    ("cubic_spline, h = 1", "drop2d_kernels_cubic", {}, False),
    ("cubic_spline + art. stress, h = 1", "drop2d_kernels_stress", {}, False),
    ("cubic_spline, h = 0.8", "drop2d_kernels_cubic", {"h": 0.8}, False),
    ("cubic_spline, h = 1.2", "drop2d_kernels_cubic", {"h": 1.2}, False),
    ("cubic_spline, h = 0.8, H = 1.6", "drop2d_kernels_cubic", {"h": 0.8, "H": 1.6}, True),
    ("cubic_spline, h = 1.2, H = 2.4", "drop2d_kernels_cubic", {"h": 1.2, "H": 2.4}, True),
    ("hyperbolic, h = 1.2", "drop2d", {"h": 1.2}, True),
)
#: docs/cases.md §3.2: "roughly a fifth to a quarter" paired at h = 1.0 and 1.2
CLAIM_RANGE = (0.20, 0.25)
#: clustering means more than this fraction (docs/cases.md metric): the
#: hyperbolic-vs-cubic comparison row and the paired-fraction rows
CLUSTERS = 0.10
LIQUID_SPACING = (1 / 1.894) ** 0.5      # (m / rho_l)^(1/2) at T = 0.2
#: drops: particles linked at this many bulk spacings.  Not docs/cases.md's 1.5
#: median spacings: the clumps of a paired-up drop lie up to twice the
#: spacing apart (cubic_spline at h = 1.2 falls into 7 "drops" and 278
#: "shed" particles at 1.5 spacings, one drop of 400 at 2, 2.5 or 3)
LINK = 2.0


def _state(pos, rho, mass, T):
    """Every metric of one state: dict."""
    pieces = af.drop_pieces(pos, LIQUID_SPACING, LINK)
    sel = pieces["labels"] == 0                 # the largest piece, paired or not
    d = af.drop_of(pos[sel], mass[sel], rho[sel])
    T_drop = float(T[sel].mean())
    try:
        rho_l = binodal(T_drop)[0]
    except SphError:
        rho_l = float("nan")
    spacing = af.reference_spacing(d["bulk_density"], float(np.mean(mass)), pos.shape[1])
    pr = af.pairing(pos, spacing)
    cl = analysis.clustering(pos)
    pieces = af.drop_pieces(pos, spacing, LINK)
    return {**cl, **pr, "drop_count": pieces["drop_count"], "n_shed": pieces["n_shed"],
            "n_largest": pieces["n_largest"], "bulk_over_liquid": d["bulk_density"] / rho_l,
            "radius": d["radius_area"], "T": T_drop}


def _sample(sim):
    return _state(sim.field("position"), sim.field("density"), sim.field("mass"),
                  sim.field("temperature"))


def _stable(label):
    """Runs that must not pair: the hyperbolic kernel, and the cubic spline
    at h = 0.8 (docs/cases.md)."""
    return label.startswith("hyperbolic") or "h = 0.8" in label


def _claim(label):
    """(the claim on the clustered fraction, its test or None for the
    artificial-stress run, which is judged against the cubic spline)."""
    if label.startswith("hyperbolic"):
        return "0: the hyperbolic kernel does not pair (seed paper)", \
            lambda f: f == 0.0
    if "art. stress" in label:
        return "Monaghan's remedy: less pairing than the cubic spline alone", None
    if "h = 0.8" in label:
        return "0 at h = 0.8 (docs/cases.md)", lambda f: f == 0.0
    lo, hi = CLAIM_RANGE
    return (f"{lo:g}-{hi:g}: clusters at h = 1.0 and 1.2 (docs/cases.md)",
            lambda f: lo <= f <= hi)


def _error(label, f):
    if label.startswith("hyperbolic") or "h = 0.8" in label or "art. stress" in label:
        return f"{f * 400:.0f} particles" if f else "none"
    lo, hi = CLAIM_RANGE
    if lo <= f <= hi:
        return "in the range"
    return f"{100 * (f - (hi if f > hi else lo)):+.1f} points {'above' if f > hi else 'below'}"


def validate(mode, out_dir):
    t_end = 40.0 if mode == "quick" else 150.0
    runs = []
    for label, case, over, full_only in RUNS:
        if full_only and mode == "quick":
            continue
        run = run_case(case, t_end, sample=_sample, sample_every=t_end / 20, **over)
        f = run.fields
        M = _state(f["position"], f["density"], f["mass"], f["temperature"])
        runs.append((label, case, over, run, M))
    by = {label: M for label, _, _, _, M in runs}
    rows = []
    for label, case, over, run, M in runs:
        name = case + "".join(f" --set {k}={v:g}" for k, v in over.items())
        claim, ok = _claim(label)
        frac = M["clustered_fraction"]
        if ok is None:          # artificial stress: against the cubic spline alone
            ref = by["cubic_spline, h = 1"]["clustered_fraction"]
            good, err = frac < ref, f"{frac / ref:.2f} x cubic_spline" if ref else "n/a"
        else:
            good, err = ok(frac), _error(label, frac)
        tail = "" if run.finished else " (" + run.status.split(":")[0] + ")"
        rows.append(Row(name, f"{label}: clustered fraction (nn < 0.5 median nn){tail}",
                        claim, g(frac, 3), err, judged(bool(good)), CLAIM))
        paired = M["paired_fraction"]
        if _stable(label):
            p_law, p_ok = "0: no tensile instability", paired == 0.0
        elif "art. stress" in label:
            ref = by["cubic_spline, h = 1"]["paired_fraction"]
            p_law, p_ok = "less than the cubic spline alone (Monaghan's remedy)", paired < ref
        else:
            p_law, p_ok = (f"> {CLUSTERS:g}: the cubic spline pairs here (tensile "
                           "instability, seed paper)"), paired > CLUSTERS
        rows.append(Row(name, f"{label}: paired fraction (nn < 0.5 bulk spacing "
                        f"(m / rho_bulk)^(1/2))", p_law, g(paired, 3),
                        f"{paired * run.n:.0f} particles", judged(bool(p_ok)), CLAIM))
        one_drop = M["drop_count"] == 1 and M["n_shed"] == 0
        if _stable(label):
            d_law, d_ok = "1 / 0 (one round drop)", one_drop
        else:
            d_law = ("bell-shaped kernels cluster into clumps or blow away from the surface "
                     f"(seed paper): clustered fraction > {CLUSTERS:g} or particles shed")
            d_ok = frac > CLUSTERS or M["n_shed"] > 0
        rows.append(Row(name, f"{label}: drops (>= 10 particles, linked at {LINK:g} "
                        "spacings) / particles shed", d_law,
                        f"{M['drop_count']} / {M['n_shed']}",
                        f"largest {M['n_largest']} of {run.n}", judged(bool(d_ok)), CLAIM))
    hyp, cub = by["hyperbolic, h = 1"], by["cubic_spline, h = 1"]
    verdict = hyp["clustered_fraction"] == 0 and cub["clustered_fraction"] > CLUSTERS
    rows.append(Row("drop2d vs drop2d_kernels_cubic", "pairing: hyperbolic vs cubic_spline at "
                    "the same h = 1, H = 2", "hyperbolic none, cubic_spline clusters "
                    f"(clustered fraction > {CLUSTERS:g}; seed paper)", f"{hyp['clustered_fraction']:.3g} vs "
                    f"{cub['clustered_fraction']:.3g}", "as claimed" if verdict else
                    "not as claimed", judged(bool(verdict)), CLAIM))

    path = out_dir / "kernels_side_by_side.png"
    _figure(path, runs)
    text = [f"Every run is drop2d (docs/cases.md §3.1 starting point: 20 x 20 block, dx = 1, eta = 1, "
            f"zeta = 0.1, kappa = 5, scaling thermostat to T = 0.2, tau = 5, dt = 0.01) to "
            f"t = {t_end:g}, with the short-range kernel and h as labelled and H = 2 unless "
            "stated (`sph run drop2d`, `sph run drop2d_kernels_cubic [--set h=0.8]`, "
            "`sph run drop2d_kernels_stress`).", "",
            "| run | clustered (docs/cases.md) | min pair / median | paired (bulk spacing) | "
            "drops / shed | R | rho_bulk / rho_l(T) | status | time |",
            "|---|---|---|---|---|---|---|---|---|"]
    for label, case, over, run, M in runs:
        text.append(f"| {label} | {M['clustered_fraction']:.3f} | "
                    f"{M['min_pair_over_median']:.3g} | {M['paired_fraction']:.3f} | "
                    f"{M['drop_count']} / {M['n_shed']} | {M['radius']:.3g} | "
                    f"{M['bulk_over_liquid']:.4f} | {run.status.split(':')[0]} | "
                    f"{run.seconds:.0f} s |")
    text += ["", _findings(runs, by)]
    return Result(rows=rows, figures=[path], text="\n".join(text))


def _findings(runs, by):
    """The paragraph on what agrees and disagrees with docs/cases.md, from the
    measured values (and the exploration runs, marked as such)."""
    hyp, cub = by["hyperbolic, h = 1"], by["cubic_spline, h = 1"]
    out = [f"**Hyperbolic against cubic spline**: at the same h = 1, H = 2 the hyperbolic "
           f"drop has no particle closer than half the median spacing (min pair / median "
           f"{hyp['min_pair_over_median']:.2f}), the cubic-spline drop "
           f"{cub['clustered_fraction']:.3f} by docs/cases.md §4's metric ("
           + ("within its range of a fifth to a quarter)."
              if CLAIM_RANGE[0] <= cub["clustered_fraction"] <= CLAIM_RANGE[1]
              else "outside its range of a fifth to a quarter, so its row fails).")]
    if "cubic_spline, h = 1.2" in by:
        c12 = by["cubic_spline, h = 1.2"]
        lo, hi = CLAIM_RANGE
        where = "within" if lo <= c12["clustered_fraction"] <= hi else "outside"
        out.append(f"At h = 1.2 the fraction is {c12['clustered_fraction']:.3f}, {where} "
                   "docs/cases.md's range" + (" (above it)" if c12["clustered_fraction"] > hi
                                          else "") + ".")
        if not all(lo <= by[k]["clustered_fraction"] <= hi for k in by
                   if k.startswith("cubic_spline, h = 1")):
            out.append("The cubic spline clusters here, as the seed paper says, but more "
                       "than docs/cases.md §3.1's reference run: the rows that state docs/cases.md's range "
                       "fail rather than widen it after the run.  The cause is not "
                       "established: the reference implementation's pairing is one number "
                       "per h, without a spread over runs to compare with.")
    out.append("docs/cases.md §4's metric under-counts once most particles have paired: the median "
               "nearest-neighbour distance is then itself a pair distance (cubic_spline, "
               f"h = 1: median {cub['median_nn']:.3f} against the bulk spacing "
               f"{cub['spacing']:.3f}), so the table also counts pairs against the bulk "
               f"spacing: {cub['paired_fraction']:.2f} of the particles at h = 1.")
    if "cubic_spline, h = 0.8" in by:
        sp = cub["spacing"]
        out.append("Why h matters (Swegle's condition, docs/method.md §5): the cubic spline's "
                   "repulsive force |W'| peaks at r = 2h/3 and falls to 0 at r = 0, so a "
                   "neighbour nearer than 2h/3 is pushed less the closer it comes and the "
                   f"cohesion pulls it in; the liquid's spacing {sp:.3f} is "
                   f"{sp / 0.8:.2f} h at h = 0.8 (stable, no pairs), {sp:.2f} h at h = 1 "
                   f"(marginal) and {sp / 1.2:.2f} h at h = 1.2 (below 2/3: pairs).  The "
                   "hyperbolic kernel's |W'| grows all the way to r = 0.")
    st = [(label, run, M) for label, _, _, run, M in runs if "art. stress" in label]
    if st:
        label, run, M = st[0]
        p = run.fields["pressure"]
        out.append(f"**Artificial stress** (eps = {run.params['artificial_stress']:g}, n = "
                   f"{run.params['artificial_stress_n']:g}, dx = "
                   f"{run.params['artificial_stress_dx']:.3g}) lowers the clustered fraction "
                   f"to {M['clustered_fraction'] / cub['clustered_fraction']:.2f} of the "
                   "cubic spline's but does not remove the pairing: Monaghan's term acts only "
                   "where the total pressure is negative (R = eps |p| / rho^2 for p < 0), and "
                   f"at the end only {np.mean(p < 0):.2f} of the particles are there (the "
                   "bulk of a drop at rest is at the small positive Laplace pressure).  Tried "
                   "besides (exploration runs to t = 150, not repeated by the report): eps = "
                   "0.5 and 1.0 (dx = 0.727) fail at t = 22 and 12 (the vdW pressure fails: "
                   "the density passes 1/b); n = 2, eps = 0.2 gives 0.16; libsph's default "
                   "dx (the initial spacing, 1.0 here) fails at t = 5.9.  So the remedy the "
                   "seed paper replaces is weaker here than the hyperbolic kernel: the paper's "
                   "point.")
    shed = [label for label, _, _, run, M in runs if M["n_shed"] > 0]
    out.append("**Shedding**: " + (
        "particles leave the drop in " + ", ".join(shed) + "." if shed else
        f"no run sheds particles (all stay in one body linked at {LINK:g} spacings): the "
        "bell-shaped kernel pairs and clumps here but does not blow particles off the "
        "surface, the other failure the seed paper shows."))
    return "  ".join(out)


def _figure(path, runs):
    n = len(runs)
    cols = n if n <= 5 else (n + 1) // 2
    prow = -(-n // cols)
    fig = figure(3.3 * cols, 3.4 * prow + 4.0)
    panels = [f"p{i}" if i < n else "." for i in range(prow * cols)]
    mosaic = [panels[k * cols:(k + 1) * cols] for k in range(prow)]
    mosaic.append(["time"] * (cols - cols // 2) + ["bars"] * (cols // 2))
    ax = fig.subplot_mosaic(mosaic, height_ratios=[1.1] * prow + [1.2])
    for i, (label, case, over, run, M) in enumerate(runs):
        a = ax[f"p{i}"]
        pos = run.fields["position"]
        nn = analysis.nearest_neighbour_distances(pos, rc=2 * M["spacing"])
        sc = a.scatter(pos[:, 0], pos[:, 1], c=np.minimum(nn / M["spacing"], 1.2), s=7,
                       cmap="plasma", vmin=0, vmax=1.2, linewidths=0)
        a.set_aspect("equal")
        a.set_title(f"{label}\nclustered {M['clustered_fraction']:.2f}, paired "
                    f"{M['paired_fraction']:.2f}", fontsize=8)
        a.tick_params(labelsize=6)
    fig.colorbar(sc, ax=[ax[f"p{i}"] for i in range(n)], shrink=0.7,
                 label="nearest neighbour / bulk spacing")
    for label, case, over, run, M in runs:
        t = [s[0] for s in run.samples]
        ax["time"].plot(t, [s[1]["paired_fraction"] for s in run.samples], label=label)
    ax["time"].set_xlabel("t")
    ax["time"].set_ylabel("paired fraction (nn < 0.5 bulk spacing)")
    ax["time"].legend(fontsize=7)
    x = np.arange(n)
    ax["bars"].bar(x - 0.2, [M["clustered_fraction"] for *_, M in runs], 0.4,
                   label="clustered (docs/cases.md: nn < 0.5 median nn)")
    ax["bars"].bar(x + 0.2, [M["paired_fraction"] for *_, M in runs], 0.4,
                   label="paired (nn < 0.5 bulk spacing)")
    ax["bars"].axhspan(*CLAIM_RANGE, color="0.85", zorder=0, label="docs/cases.md §3.2: 0.20-0.25")
    ax["bars"].set_xticks(x, [r[0].replace(", ", "\n", 1) for r in runs], fontsize=6)
    ax["bars"].set_ylabel("fraction of particles")
    ax["bars"].legend(fontsize=7)
    fig.savefig(path)
