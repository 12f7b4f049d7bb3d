"""Figures of the hydraulic part of the seed study (matplotlib, Agg): each draws computed
results into one PNG and computes no physics."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..plotting import save_figure as _save  # noqa: E402
from ..studies import goszczak2020 as seed  # noqa: E402

LINEAR = {"color": "0.35", "lw": 1.0}
DEFAULT = {"color": "tab:orange", "lw": 1.0, "label": "hydraulic, CFL 1000 (Amesim default)"}
LAMINAR = {"color": "tab:blue", "lw": 1.0, "ls": "--", "label": "hydraulic, CFL 1e6"}
SEMI = {"color": "tab:red", "lw": 1.0}
CFL_COLORS = ("tab:purple", "tab:orange", "tab:green", "tab:cyan", "tab:blue", "tab:brown")


def _linear(coefficient):
    """The linear damper's style and label, for ``coefficient`` [N s/m]."""
    return {**LINEAR, "label": f"linear damper ({coefficient:.1f} N s/m)"}


def cfl_label(value):
    """Critical flow number as written in the text: 1000, else 1e2, 1e4, ..."""
    return "1000" if value == 1000 else f"{value:.0e}".replace("e+0", "e")


# ---------------------------------------------------------------- figures (draw only)


def fig_force_velocity(curves, path):
    """Force-velocity curves for every critical flow number (consistent sizing) and the force
    ratio to the linear damper for both sizing rules."""
    v = curves["velocity"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    a.plot(v, curves["linear_force"], color="k", lw=2.2, alpha=0.35,
           label=f"linear {curves['linear_coefficient']:.1f} N s/m")
    numbers = list(curves["critical_flow_numbers"])
    for color, number in zip(CFL_COLORS, numbers):
        j = numbers.index(number)
        a.plot(v, curves["force"]["consistent"][j], color=color, lw=1.1,
               label=f"CFL {cfl_label(number)}")
        for sizing, ls in (("consistent", "-"), ("turbulent", "--")):
            b.plot(v, curves["force"][sizing][j] / curves["linear_force"], color=color, ls=ls,
                   lw=1.1)
    b.plot([], [], color="k", ls="-", label="consistent sizing")
    b.plot([], [], color="k", ls="--", label="turbulent sizing")
    point = curves["rows"][0]  # the characteristic point (Q_c / A, A dp_c) of every row
    a.plot([point["speed"]], [point["force"]], "ko", ms=5,
           label=f"seed's point ({point['speed']:.2f} m/s, {point['force']:.0f} N)")
    a.set_xlabel("suspension speed [m/s]")
    a.set_ylabel("damper force [N]")
    a.set_title("a) consistent sizing (1e2, 1000 and 1e4 overlap)")
    a.legend(fontsize="small")
    b.axhline(1.0, color="k", lw=0.8)
    b.set_yscale("log")
    b.set_xlabel("suspension speed [m/s]")
    b.set_ylabel("force / linear force [-]")
    b.set_title("b) force / linear force (colours as in a)")
    b.legend(fontsize="small")
    for ax in (a, b):
        ax.grid(alpha=0.3, which="both")
    return _save(fig, path)


def fig_passive_response(passive, path):
    """Seed Figs. 9-10: passive car with the linear and the hydraulic dampers, chirp and step."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex="col")
    for col, road in enumerate(("chirp", "step")):
        runs = passive["results"][road]
        for row, signal, unit in ((0, "body_displacement", "m"),
                                  (1, "body_acceleration", "m/s^2")):
            ax = axes[row, col]
            for name, style in (("linear", _linear(passive["linear_coefficient"])),
                                ("default", DEFAULT),
                                ("laminar", LAMINAR)):
                ax.plot(runs[name].time, runs[name][signal][0], **style)
            ax.set_ylabel(f"{signal.replace('_', ' ')} [{unit}]")
            ax.grid(alpha=0.3)
        axes[0, col].set_title(("a) variable sinusoid", "b) step")[col])
        axes[1, col].set_xlabel("time [s]")
    axes[0, 1].set_xlim(0.5, 4.0)
    axes[0, 0].legend(fontsize="small", loc="upper left")
    return _save(fig, path)


def fig_bypass(bypass, path):
    """Seed Fig. 12: bypass closed (k = 0) vs held open (k = 1)."""
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(13, 3.8))
    v = bypass["velocity"]
    a.plot(v, bypass["force_closed"], color="0.35", label="closed, k = 0")
    a.plot(v, bypass["force_open"], color="tab:green", label="open, k = 1")
    a.set_yscale("log")
    a.set_xlabel("suspension speed [m/s]")
    a.set_ylabel("damper force [N]")
    a.set_title("a) force-velocity, CFL 1e6")
    for ax, road, title in ((b, "chirp", "b) variable sinusoid"), (c, "step", "c) step")):
        runs = bypass["results"][road]
        ax.plot(runs["closed"].time, runs["closed"]["body_displacement"][0], color="0.35",
                label="closed, k = 0")
        ax.plot(runs["open"].time, runs["open"]["body_displacement"][0], color="tab:green",
                lw=0.9, label="open, k = 1")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("body displacement [m]")
        ax.set_title(title)
    for ax in (a, b, c):
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize="small")
    return _save(fig, path)


def fig_semi_active(valve, time_constant, linear_coefficient, path):
    """Seed Fig. 14 with the hydraulic damper: body displacement and acceleration, passive
    (linear, ``linear_coefficient`` [N s/m]) vs the bypass switched by the seed's law with a
    valve of ``time_constant`` [s]."""
    passive, semi = valve["passive_chirp"], valve["semi_chirp"]
    i = int(np.flatnonzero(valve["time_constants"] == time_constant)[0])
    fig, (a, b) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for ax, signal, label in ((a, "body_displacement", "a) body displacement [m]"),
                              (b, "body_acceleration", "b) body acceleration [m/s^2]")):
        ax.plot(passive.time, passive[signal][0], **_linear(linear_coefficient))
        ax.plot(semi.time, semi[signal][i], **SEMI,
                label=f"hydraulic semi-active, CFL 1e6, valve {1e3 * time_constant:g} ms")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    a.legend(fontsize="small", loc="upper left")
    b.set_xlabel("time [s]")
    return _save(fig, path)


def fig_control_system(valve, time_constant, window, path):
    """Seed Fig. 15 with the hydraulic damper: relative displacement and velocity, the
    commanded and the actual bypass opening."""
    semi = valve["semi_chirp"]
    i = int(np.flatnonzero(valve["time_constants"] == time_constant)[0])
    t = semi.time
    m = (t >= window[0]) & (t <= window[1])
    fig, ax = plt.subplots(figsize=(10, 3.8))
    ax.plot(t[m], semi["suspension_deflection"][i, m], color="k",
            label="relative displacement x - y [m]")
    ax.plot(t[m], semi["suspension_velocity"][i, m] / 10, color="k", ls=":",
            label="relative velocity x' - y' [m/s] / 10")
    ax.plot(t[m], 0.1 * (1.0 - semi["damping_demand"][i, m]), color="tab:red", ls="--",
            label="bypass commanded open (0.1) / closed (0)")
    ax.plot(t[m], 0.1 * semi["valve_opening"][i, m], color="tab:blue", lw=1.0,
            label=f"bypass opening k x 0.1 (valve {1e3 * time_constant:g} ms)")
    ax.set_xlabel("time [s]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", loc="upper right")
    ax.set_title("Bypass closed (damping) when relative displacement and velocity have "
                 "opposite signs")
    return _save(fig, path)


def fig_valve_time(valve, switching, path):
    """Peak body jerk and body acceleration against the valve time constant, and the damping
    coefficient after an open and a close command."""
    rows = [r for r in valve["rows"] if r["time_constant"] > 0.0]
    tau = np.array([1e3 * r["time_constant"] for r in rows])
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(14, 4.0))
    for road, marker in (("chirp", "o"), ("step", "s")):
        color = "tab:red" if road == "chirp" else "tab:purple"
        a.plot(tau, [r[f"{road}_jerk_peak"] for r in rows], marker=marker, color=color,
               label=f"semi-active, {road}")
        a.axhline(valve["passive"][road]["jerk_peak"], color=color, ls=":",
                  label=f"passive, {road}")
        for stat, ls in (("peak", "-"), ("rms", "--")):
            b.plot(tau, [r[f"{road}_acceleration_{stat}_change_percent"] for r in rows],
                   marker=marker, ls=ls, color=color, label=f"{stat.upper()} a, {road}"
                   if stat == "rms" else f"peak a, {road}")
    a.set_yscale("log")
    a.set_xlabel("valve time constant [ms]")
    a.set_ylabel("peak body jerk [m/s^3]")
    a.set_title("a) peak body jerk")
    b.axhline(0.0, color="k", lw=0.6)
    b.axhline(-100 * seed.CLAIMED_REDUCTION, color="k", ls="--", lw=0.8, label="seed's -20 %")
    b.set_xlabel("valve time constant [ms]")
    b.set_ylabel("semi-active vs passive [%]")
    b.set_title("b) body acceleration, whole record")
    s = switching  # c_eq(t / tau) is the same for every tau
    x = s["time"] / (s["time"][-1] / 6.0)
    c.plot(x, s["closing"], color="0.35", label="after a close command")
    c.plot(x, s["opening"], color="tab:green", label="after an open command")
    c.set_xlabel("time after the command / valve time constant [-]")
    c.set_ylabel("c_eq / c_eq closed [-]")
    c.set_title("c) damping follows the valve unevenly")
    for ax in (a, b, c):
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize="x-small")
    return _save(fig, path)


# ---------------------------------------------------------------- metrics and HTML
