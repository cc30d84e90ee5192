"""pysph_front.analysis.surface on synthetic data whose answer is known:
drop axes and the n = 2 amplitude of deformed discs and balls, the pressure
jump, the straight-line (Laplace) fit, the damped-cosine fit and its
uncertainties, the autocorrelation time, and the Rayleigh / Lamb laws."""
import numpy as np
import pytest

from pysph_front.analysis import surface as asf


def uniform_ball(rng, dim, n, radius=1.0):
    """n points uniform in a disc/ball."""
    x = rng.normal(size=(n, dim))
    x /= np.linalg.norm(x, axis=1)[:, None]
    return x * radius * rng.random(n)[:, None] ** (1.0 / dim)


# ---- geometry -----------------------------------------------------------------


@pytest.mark.parametrize("dim", [2, 3])
def test_axes_of_uniform_ellipse_and_ellipsoid(rng, dim):
    semi = np.array([12.0, 9.0, 7.0][:dim])
    pts = uniform_ball(rng, dim, 200_000) * semi
    rot = np.linalg.qr(rng.normal(size=(dim, dim)))[0]
    pts = pts @ rot.T + 5.0
    axes, vec = asf.drop_axes(pts)
    assert axes == pytest.approx(semi, rel=5e-3)
    # the longest axis along the rotated first coordinate axis
    assert abs(vec[:, 0] @ rot[:, 0]) == pytest.approx(1.0, abs=1e-3)
    assert asf.deformation(axes) == pytest.approx((semi[0] - semi[-1]) / (semi[0] + semi[-1]),
                                                  rel=1e-2)
    assert asf.drop_centre(pts) == pytest.approx(np.full(dim, 5.0), abs=0.05)


def test_axes_mass_weighted_and_centre():
    # two equal masses at +-1 and a heavy one at the centre: <x^2> = 2/4
    pos = np.array([[-1.0, 0.0], [1.0, 0.0], [0.0, 0.0]])
    m = np.array([1.0, 1.0, 2.0])
    M = asf.inertia_tensor(pos, m)
    assert M == pytest.approx(np.array([[0.5, 0.0], [0.0, 0.0]]))
    assert asf.drop_centre(pos + 3.0, m) == pytest.approx([3.0, 3.0])


def test_mode2_amplitude_2d_disc_on_a_hex_lattice():
    # a hex-lattice disc: six-fold symmetric, so no n = 2 moment
    from pysph_front import shapes
    disc = shapes.disc(15.0, dx=0.5, lattice="hex")
    assert asf.mode2_amplitude(disc, axis=0) == pytest.approx(0.0, abs=1e-9)
    assert asf.deformation(asf.drop_axes(disc)[0]) < 1e-9
    # r = R (1 + eps cos 2 theta): the surface moves by eps R on the x axis
    R, eps = 15.0, 0.03
    th = np.arctan2(disc[:, 1], disc[:, 0])
    stretch = 1 + eps * np.cos(2 * th)
    deformed = disc * stretch[:, None]
    # the radial stretch thins the points by stretch^-2: mass stretch^2
    # keeps the deformed body uniform
    a = asf.mode2_amplitude(deformed, stretch**2, axis=0)
    assert a == pytest.approx(eps * R, rel=0.03)          # first order in eps
    assert asf.mode2_amplitude(deformed, stretch**2, axis=1) == pytest.approx(-a)


def test_mode2_amplitude_3d_ball(rng):
    R, eps = 10.0, 0.03
    pts = uniform_ball(rng, 3, 400_000, R)
    r = np.linalg.norm(pts, axis=1)
    mu = pts[:, 2] / r
    p2 = 0.5 * (3 * mu**2 - 1)
    stretch = 1 + eps * p2
    deformed = pts * stretch[:, None]
    # mass stretch^3 keeps the stretched ball uniform; the first-order
    # result against a random sample of 4e5 points (sqrt-n noise about
    # 0.003 R in the axes' difference): compare to 10%
    assert asf.mode2_amplitude(deformed, stretch**3, axis=2) == pytest.approx(eps * R, rel=0.1)
    assert abs(asf.mode2_amplitude(pts, axis=2)) < 0.01 * R


def test_equivalent_radius():
    assert asf.equivalent_radius(400, 1.0, 400 / (np.pi * 64), 2) == pytest.approx(8.0)
    assert asf.equivalent_radius(1000, 2.0, 2000 / (4 / 3 * np.pi * 125), 3) == pytest.approx(5.0)


# ---- pressure jump ----------------------------------------------------------


def test_pressure_jump_of_a_synthetic_drop(rng):
    from pysph_front import shapes
    R = 12.0
    pos = shapes.disc(R, dx=0.75, lattice="hex") + [3.0, -2.0]
    r = np.linalg.norm(pos - [3.0, -2.0], axis=1)
    p_in = 0.25
    # bulk at p_in with noise, an interface where p falls and turns negative
    p = np.where(r < R - 4, p_in + rng.normal(0, 0.05, r.size), -0.5 * (r - (R - 4)))
    rho = np.where(r < R - 3, 1.9, 1.0)
    out = asf.pressure_jump(pos, p, 1.0, rho)
    assert out["dp"] == pytest.approx(p_in, abs=4 * out["dp_sem"])
    assert out["dp_sem"] == pytest.approx(0.05 / np.sqrt(out["n_bulk"]), rel=0.2)
    assert out["centre"] == pytest.approx([3.0, -2.0], abs=1e-9)
    # given radius and a vapour pressure outside
    out2 = asf.pressure_jump(pos, p, radius=10.0, inner_fraction=0.5, p_outside=0.05)
    assert out2["radius"] == 10.0
    assert out2["n_bulk"] == np.count_nonzero(r <= 5.0)
    assert out2["dp"] == pytest.approx(p[r <= 5.0].mean() - 0.05)


# ---- statistics -------------------------------------------------------------


def ar1(rng, n, phi, s=1.0):
    e = rng.normal(0, s, n)
    x = np.empty(n)
    x[0] = e[0] / np.sqrt(1 - phi**2)
    for i in range(1, n):
        x[i] = phi * x[i - 1] + e[i]
    return x


def test_autocorrelation_time(rng):
    assert asf.autocorrelation_time(rng.normal(size=20000)) == pytest.approx(1.0, abs=0.1)
    phi = 0.8
    x = ar1(rng, 50_000, phi)
    assert asf.autocorrelation_time(x) == pytest.approx((1 + phi) / (1 - phi), rel=0.1)
    m, e = asf.mean_with_error(x)
    # the standard error of the AR(1) mean: s_x sqrt(tau / n)
    assert e == pytest.approx(np.std(x) * np.sqrt(9 / x.size), rel=0.1)


# ---- straight line and Laplace ----------------------------------------------


def test_fit_line_exact_and_against_polyfit(rng):
    x = np.linspace(0.05, 0.2, 6)
    f = asf.fit_line(x, 0.1 + 2.0 * x)
    assert f["slope"] == pytest.approx(2.0) and f["intercept"] == pytest.approx(0.1)
    assert f["r2"] == pytest.approx(1.0)
    y = 0.1 + 2.0 * x + rng.normal(0, 0.01, x.size)
    f = asf.fit_line(x, y)
    slope, icpt = np.polyfit(x, y, 1)
    assert f["slope"] == pytest.approx(slope) and f["intercept"] == pytest.approx(icpt)
    _, cov = np.polyfit(x, y, 1, cov=True)
    assert f["slope_err"] == pytest.approx(np.sqrt(cov[0, 0]), rel=1e-6)


def test_fit_line_weighted_errors_cover_the_truth(rng):
    """With known error bars, the slope error is (A^T W A)^-1 exactly, and
    over many realisations the slope scatters by that much."""
    x = 1 / np.array([8.0, 10, 12, 14, 16])
    yerr = np.array([0.004, 0.003, 0.003, 0.002, 0.002])
    slopes, errs = [], []
    for _ in range(2000):
        y = 0.01 + 1.96 * x + rng.normal(0, yerr)
        f = asf.fit_line(x, y, yerr, scale_errors=False)
        slopes.append(f["slope"])
        errs.append(f["slope_err"])
    assert np.std(slopes) == pytest.approx(errs[0], rel=0.05)
    assert np.mean(slopes) == pytest.approx(1.96, abs=3 * errs[0] / np.sqrt(2000))
    # chi^2 per degree of freedom about 1
    f = asf.fit_line(x, 0.01 + 1.96 * x + rng.normal(0, yerr), yerr)
    assert f["dof"] == 3


def test_fit_line_scales_errors_with_excess_scatter():
    x = np.array([1.0, 2.0, 3.0, 4.0])
    y = np.array([1.0, 3.2, 4.8, 7.1])
    a = asf.fit_line(x, y, 0.01, scale_errors=False)
    b = asf.fit_line(x, y, 0.01)            # "auto": chi2_red >> 1
    assert b["slope_err"] == pytest.approx(a["slope_err"] * np.sqrt(a["chi2_red"]))
    with pytest.raises(ValueError):
        asf.fit_line(x, y, 0.0)
    with pytest.raises(ValueError):
        asf.fit_line([1.0], [2.0])


@pytest.mark.parametrize("dim", [2, 3])
def test_laplace_fit_recovers_sigma(dim):
    R = np.array([8.0, 10, 12, 16])
    sigma, p0 = 1.96, -0.02
    dp = p0 + (dim - 1) * sigma / R
    f = asf.laplace_fit(R, dp, 0.001, dim)
    assert f["sigma"] == pytest.approx(sigma) and f["p0"] == pytest.approx(p0, abs=1e-12)
    # the error of sigma is the slope error / (d - 1)
    assert f["sigma_err"] == pytest.approx(f["slope_err"] / (dim - 1))


def test_extrapolate_inverse_radius():
    R = np.array([8.2, 12.3, 20.0, 30.0])
    f = asf.extrapolate_inverse_radius(R, 1.0 + 2.5 / R, 0.01)
    assert f["y_inf"] == pytest.approx(1.0) and f["slope"] == pytest.approx(2.5)


# ---- laws -------------------------------------------------------------------


def test_rayleigh_and_lamb():
    # 2D n = 2: omega^2 = 6 sigma / (rho R^3); 3D: 8 sigma / (rho R^3)
    assert asf.rayleigh_omega(2, 2.0, 1.9, 10.0, 2) == pytest.approx(np.sqrt(12 / 1900))
    assert asf.rayleigh_omega(2, 2.0, 1.9, 10.0, 3) == pytest.approx(np.sqrt(16 / 1900))
    assert asf.rayleigh_omega(3, 1.0, 1.0, 1.0, 2) == pytest.approx(np.sqrt(24))
    assert asf.rayleigh_omega(3, 1.0, 1.0, 1.0, 3) == pytest.approx(np.sqrt(30))
    assert asf.lamb_damping(2, 0.5, 10.0, 2) == pytest.approx(4 * 0.5 / 100)
    assert asf.lamb_damping(2, 0.5, 10.0, 3) == pytest.approx(5 * 0.5 / 100)
    with pytest.raises(ValueError):
        asf.rayleigh_omega(2, 1, 1, 1, 1)


# ---- damped cosine ----------------------------------------------------------

TRUE = dict(amplitude=0.8, gamma=0.02, omega=0.15, phase=-1.2, offset=0.05)


def test_damped_cosine_exact():
    t = np.linspace(10, 160, 600)
    y = asf.damped_cosine(t, **TRUE)
    f = asf.fit_damped_cosine(t, y)
    assert f["converged"]
    for k in TRUE:
        assert f[k] == pytest.approx(TRUE[k], rel=1e-6, abs=1e-9)
    assert f["period"] == pytest.approx(2 * np.pi / 0.15)
    assert f["omega0"] == pytest.approx(np.hypot(0.15, 0.02))


def test_damped_cosine_errors_match_the_scatter(rng):
    """White noise: the reported uncertainties equal the spread of the
    estimates over realisations (to sampling accuracy)."""
    t = np.linspace(0, 150, 300)
    clean = asf.damped_cosine(t, **TRUE)
    est, err = [], []
    for _ in range(100):
        f = asf.fit_damped_cosine(t, clean + rng.normal(0, 0.05, t.size),
                                  omega_guess=0.14, gamma_guess=0.01)
        est.append([f["omega"], f["gamma"]])
        err.append([f["omega_err"], f["gamma_err"]])
    est, err = np.array(est), np.array(err)
    assert est.mean(axis=0) == pytest.approx([0.15, 0.02], rel=0.02)
    assert est.std(axis=0) == pytest.approx(err.mean(axis=0), rel=0.25)


def test_damped_cosine_correlated_noise_inflates_errors(rng):
    """AR(1) noise: the naive (white) errors are too small by about
    sqrt(tau); the default (correlated) ones cover the truth."""
    t = np.linspace(0, 150, 1000)
    clean = asf.damped_cosine(t, **TRUE)
    est, err, naive = [], [], []
    for _ in range(80):
        y = clean + ar1(rng, t.size, 0.9, 0.02)
        f = asf.fit_damped_cosine(t, y, omega_guess=0.14, gamma_guess=0.01)
        g = asf.fit_damped_cosine(t, y, omega_guess=0.14, gamma_guess=0.01, correlated=False)
        est.append(f["omega"])
        err.append(f["omega_err"])
        naive.append(g["omega_err"])
    spread = np.std(est)
    assert np.mean(err) == pytest.approx(spread, rel=0.35)
    assert np.mean(naive) < 0.6 * spread


def test_damped_cosine_initial_guess_from_a_few_periods(rng):
    # no guess: the periodogram and grid find omega in a short, strongly
    # damped record (1.5 periods, amplitude down by e^-3)
    t = np.linspace(0, 60, 240)
    y = asf.damped_cosine(t, 1.0, 0.05, 0.16, 0.3) + rng.normal(0, 0.01, t.size)
    f = asf.fit_damped_cosine(t, y)
    assert f["omega"] == pytest.approx(0.16, abs=4 * f["omega_err"])
    assert f["gamma"] == pytest.approx(0.05, abs=4 * f["gamma_err"])
    assert f["omega_err"] < 0.01
    # a time origin away from zero: amplitude and phase refer to t = 0
    f2 = asf.fit_damped_cosine(t + 100, asf.damped_cosine(t + 100, 1.0, 0.05, 0.16, 0.3))
    assert f2["amplitude"] == pytest.approx(1.0, rel=1e-6)
    assert f2["phase"] == pytest.approx(0.3, abs=1e-6)


# ---- mechanical pressure ----------------------------------------------------


def square_lattice_forces(n=21, a=0.8, f=0.3):
    """An n x n square lattice of spacing a whose nearest neighbours push
    each other apart with force f: the pressure is f / a (per particle the
    virial 1/2 * 4 bonds * a f over d = 2 times the area a^2; across a line,
    one bond of force f per length a)."""
    from pysph_front import analysis
    ij = np.stack(np.meshgrid(np.arange(n), np.arange(n), indexing="ij"), -1).reshape(-1, 2)
    pos = ij * a
    i, j, d = analysis.pairs_within(pos, 1.01 * a)
    F = (f * (pos[i] - pos[j]) / d[:, None])
    return pos, (i, j, F), f / a


def test_virial_pressure_of_a_lattice_with_known_stress():
    pos, forces, p_true = square_lattice_forces()
    c = pos.mean(axis=0)
    w = asf.particle_virials(pos, forces)
    interior = np.all((pos > 0.5) & (pos < pos.max() - 0.5), axis=1)
    assert w[interior] == pytest.approx(np.full(interior.sum(), 2 * 0.8 * 0.3))
    # total pair virial = sum over bonds of a f
    assert w.sum() == pytest.approx(len(forces[0]) * 0.8 * 0.3)
    b = asf.bulk_virial_pressure(pos, forces, 0.8**2, 5.0, c)
    assert b["pressure"] == pytest.approx(p_true) and b["sem"] == pytest.approx(0.0, abs=1e-12)
    # the ball average (Irving-Kirkwood): f / a up to where the circle cuts bonds
    v = asf.virial_pressure(pos, forces, 5.0, c)
    assert v["pressure"] == pytest.approx(p_true, rel=0.02)
    assert v["tensor"][0, 1] == pytest.approx(0.0, abs=1e-12)
    # a kinetic term: m v v / V
    vel = np.zeros_like(pos)
    vel[:, 0] = 0.1
    vk = asf.virial_pressure(pos, forces, 5.0, c, mass=2.0, vel=vel)
    inside = np.count_nonzero(np.linalg.norm(pos - c, axis=1) <= 5.0)
    assert vk["kinetic"] == pytest.approx(inside * 2.0 * 0.01 / (2 * np.pi * 25.0))


def test_segment_fraction_in_ball():
    a = np.array([[-2.0, 0.0], [0.0, 0.0], [2.0, 2.0], [0.5, 0.0]])
    b = np.array([[2.0, 0.0], [0.5, 0.0], [3.0, 2.0], [1.5, 0.0]])
    frac = asf._segment_fraction_in_ball(a, b, 1.0)
    assert frac == pytest.approx([0.5, 1.0, 0.0, 0.5])


def test_pair_forces_reproduce_libsph_accelerations(drop):
    """The pair forces summed per particle are m times libsph's
    acceleration (at rest: no viscous stress), and the total virial of a
    drop in vacuum vanishes only in equilibrium (here it does not: the
    block contracts), so only the force sum is checked."""
    pos = drop.field("position")
    m = drop.field("mass")
    forces = asf.pair_forces(pos, m, drop.field("density"), drop.field("pressure_short"),
                             drop.field("density_long"), drop.field("pressure_cohesive"),
                             drop.kernel, drop.get("h"), drop.get("H"))
    i, j, F = forces
    acc = np.zeros_like(pos)
    np.add.at(acc, i, F)
    np.add.at(acc, j, -F)
    a = drop.field("acceleration")
    assert acc / m[:, None] == pytest.approx(a, abs=1e-10 * np.abs(a).max())


def _osc_result(ratios, sigma=2.32):
    """An oscillation result of 2D drops at R = 8.4, 12.6, 16.8 with these
    ratios (error 0.02 each)."""
    drops = [{"R": R, "N": 100, "ratio": q, "ratio_err": 0.02, "ratio_err_fit": 0.02,
              "omega_R": 0.1, "gamma_visc": 0.01,
              "fit": {"period": 50.0, "period_err": 1.0, "gamma": 0.01, "gamma_err": 0.001}}
             for R, q in zip((8.4, 12.6, 16.8), ratios)]
    return {"sigma": sigma, "drops": drops, "extrapolation": None}


def test_oscillation_rows_and_text_follow_the_comparison():
    """The docs/cases.md rows and the section's sentence about them agree:
    a ratio off the reference fails its row and the text says not matched."""
    from pysph_front.validation import oscillation as O
    k = (2.32 / 1.96) ** 0.5
    good = _osc_result([1.31 / k, 1.245 / k, 1.3])
    bad = _osc_result([1.31 / k, 1.54 / k, 1.3])
    rows = {q: r for q, r in ((r.quantity, r) for r in O.rows_for(2, bad))}
    ref_rows = [r for q, r in rows.items() if "σ = 1.96" in q]
    assert [r.verdict for r in ref_rows] == ["pass", "fail"]
    assert all(r.basis == "claim" for r in ref_rows)
    assert O._agreement_text(good).startswith("matched at R = 8.4") and "not" not in \
        O._agreement_text(good)
    assert "not matched at R = 12.6" in O._agreement_text(bad)
    # the period rows judge |omega / omega_R - 1| against PERIOD_TOL
    period = [r for q, r in rows.items() if q.startswith("period")]
    assert [r.verdict for r in period] == ["fail"] * 3
    ok = O.rows_for(2, _osc_result([1.05, 0.95, 1.3]))
    assert [r.verdict for r in ok if r.quantity.startswith("period")] == ["pass", "pass", "fail"]
