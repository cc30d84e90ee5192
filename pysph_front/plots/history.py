"""history.png: the energies and the mean temperature against time, one
quantity per panel (their sizes differ by orders of magnitude: on one axis
the kinetic energy of a drop would be a flat line under its internal
energy), the total's relative drift on its own axis, and the thermostat's
target drawn over the mean temperature.

The potential (cohesive) energy is the vdW EOS's share of the internal
energy: e = k T - a rho, so E_pot = -a sum m rho = E_int - k sum m T, which
the history's mean temperature gives exactly when all masses are equal
(other EOS have no potential part: all their internal energy is thermal).
"""
import math

import numpy as np

from ._style import figure, label, level_span, plain


def potential_energy(history, sim):
    """E_int - k sum m T per history row for the vdW EOS with equal
    masses (the cohesive energy -a sum m rho), else None."""
    if sim.eos != "vdw" or sim.n == 0:
        return None
    m = sim.field("mass")
    if np.ptp(m) > 0:
        return None
    k = sim.get("k")
    internal = np.array(history.column("internal"))
    T = np.array(history.column("mean_temperature"))
    return internal - k * float(m.sum()) * T


def thermostat_target(sim):
    """(T_target, t_until) when a thermostat acts, else None."""
    if "thermostat" not in sim.option_keys() or sim.get("thermostat") == "none":
        return None
    T = sim.get("thermostat_T")
    return (T, sim.get("thermostat_until")) if math.isfinite(T) else None


def figure_history(history, sim, title=""):
    """The history figure (needs at least two rows)."""
    t = np.array(history.column("time"))
    dim = sim.dim
    # (key, values, panel title, y label, drawn with a minimum span)
    panels = [("kinetic", np.array(history.column("kinetic")), "kinetic energy",
               label("energy", dim, "E_k"), False)]
    pot = potential_energy(history, sim)
    if pot is not None:
        panels.append(("potential", pot, "potential (cohesive) energy -a Σ m ρ",
                       label("energy", dim, "E_pot"), True))
    panels.append(("internal", np.array(history.column("internal")),
                   "internal energy Σ m e" + (" = thermal + potential" if pot is not None
                                              else ""),
                   label("energy", dim, "E_int"), True))
    total = np.array(history.column("total"))
    panels.append(("total", total, "total energy E_k + E_int", label("energy", dim, "E"),
                   True))
    e0 = total[0]
    drift = (total - e0) / abs(e0) if e0 else np.full_like(total, np.nan)
    target = thermostat_target(sim)
    panels.append(("drift", drift, "drift of the total energy" + (
        " (thermostat: not conserved)" if target is not None else ""),
        "(E - E(0)) / |E(0)|", False))
    ncol = 3
    nrow = math.ceil((len(panels) + 1) / ncol)
    fig = figure(4.0 * ncol, 3.0 * nrow)
    axes = fig.subplots(nrow, ncol, squeeze=False).ravel()
    for ax, (key, y, name, ylabel, level) in zip(axes, panels):
        ax.plot(t, y, color="tab:red" if key == "drift" else "tab:blue", label=key)
        ax.set_title(name, fontsize=9)
        ax.set_ylabel(ylabel)
        if level:
            level_span(ax, y)
        if key == "drift":
            ax.axhline(0.0, color="grey", lw=0.6)
            ax.ticklabel_format(axis="y", style="sci", scilimits=(-2, 3))
    ax = axes[len(panels)]
    T = np.array(history.column("mean_temperature"))
    ax.plot(t, T, color="tab:red", label="mean T")
    if target is not None:
        T0, until = target
        end = min(until, t[-1]) if math.isfinite(until) else t[-1]
        ax.hlines(T0, t[0], end, colors="k", linestyles="--", lw=1.0,
                  label=f"thermostat target {T0:g}")
        ax.legend(fontsize=8)
        level_span(ax, np.append(T, T0))
    else:
        level_span(ax, T)
    ax.set_title("mean temperature", fontsize=9)
    ax.set_ylabel(label("temperature", dim, "T"))
    for ax in axes[len(panels) + 1:]:
        ax.set_visible(False)
    for ax in axes[: len(panels) + 1]:
        ax.set_xlabel(label("time", dim, "t"))
        plain(ax)
    if title:
        fig.suptitle(title)
    return fig


def history_png(path, history, sim, title=""):
    figure_history(history, sim, title).savefig(path)
