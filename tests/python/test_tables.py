"""Registries, kernel values, fields and the binodal through Python."""
import numpy as np
import pytest

import pysph_front as sph


def test_registries():
    ks = sph.kernels()
    assert ks[0] == "hyperbolic" and {"cubic_spline", "lucy"} <= set(ks)
    assert sph.eos_names()[0] == "vdw"
    for k in ks:
        info = sph.kernel_info(k)
        assert info["name"] == k and info["support"] > 0 and len(info["norm"]) == 3
        assert sph.kernel_support(k) == info["support"]
    vdw = sph.eos_info("vdw")
    assert {p: v["default"] for p, v in vdw["params"].items()} == {"a": 2.0, "b": 0.5, "k": 1.0}
    assert vdw["cohesive"]


@pytest.mark.parametrize("name", sph.kernels())
@pytest.mark.parametrize("dim", [1, 2, 3])
def test_kernel_w_vectorised_and_normalised(name, dim):
    h = 1.3
    kappa = sph.kernel_support(name)
    r = np.linspace(0, kappa * h, 4001)
    w = sph.kernel_w(name, dim, r, h)
    assert w.shape == r.shape
    assert sph.kernel_w(name, dim, float(r[7]), h) == w[7]        # scalar in, float out
    assert isinstance(sph.kernel_w(name, dim, 0.5, h), float)
    shell = {1: 2.0, 2: 2 * np.pi * r, 3: 4 * np.pi * r**2}[dim]
    f = w * shell
    assert np.sum((f[1:] + f[:-1]) / 2 * np.diff(r)) == pytest.approx(1.0, rel=2e-3)
    assert np.all(sph.kernel_w(name, dim, [kappa * h, 2 * kappa * h], h) == 0.0)
    # derivative against finite differences (away from the origin and the support)
    rr = np.linspace(0.1, 0.9 * kappa, 9) * h
    dw = sph.kernel_dw(name, dim, rr, h)
    e = 1e-6
    fd = (sph.kernel_w(name, dim, rr + e, h) - sph.kernel_w(name, dim, rr - e, h)) / (2 * e)
    np.testing.assert_allclose(dw, fd, rtol=1e-5, atol=1e-7)
    assert sph.kernel_d2w(name, dim, np.array([[0.5, 0.7]]), h).shape == (1, 2)


def test_hyperbolic_outer_derivative():
    """docs/method.md §5: f' = -3 (2 - R)^2 on the outer branch."""
    R = 1.5
    alpha = 1 / (3 * np.pi)
    assert sph.kernel_dw("hyperbolic", 2, R, 1.0) == pytest.approx(-3 * alpha * (2 - R) ** 2)


def test_fields_table():
    names = sph.field_names()
    expected = ["position", "velocity", "mass", "density", "density_long", "pressure",
                "temperature", "internal_energy", "smoothing_length", "acceleration", "id"]
    assert names[: len(expected)] == expected
    assert sph.field_info("position")["components"] == 0
    assert sph.field_info("density")["components"] == 1
    assert sph.field_info("density")["units"]


@pytest.mark.parametrize("T,rho_l,rho_v", [(0.2, 1.894, 7.8e-8), (0.4, 1.775, 8.2e-4),
                                           (0.5, 1.707, 4.8e-3), (0.7, 1.551, 3.7e-2),
                                           (0.9, 1.349, 0.125)])
def test_binodal_table(T, rho_l, rho_v):
    rl, rv = sph.binodal(T)
    assert rl == pytest.approx(rho_l, abs=1.5e-3)
    assert rv == pytest.approx(rho_v, rel=0.03)


def test_binodal_above_critical():
    with pytest.raises(sph.SphError, match="Tc"):
        sph.binodal(1.3)


def test_option_keys():
    assert {"density", "heat_flux", "integrator", "thermostat", "periodic"} <= set(sph.option_keys())
