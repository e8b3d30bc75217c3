#!/usr/bin/python3
"""Plots of a coupled run: tip response and loads against azimuth, the coupling residuals and, for a
trimmed run (operating.trim), the commanded controls.

usage: plot_history.py RUN_DIR      (reads history.csv and convergence.csv, writes history.png)
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) if r[k] not in ("", "nan") else math.nan for r in rows] for k in rows[0]} if rows else {}


def plot_controls(ax, t, h):
    """The trim's commanded controls, the trimmed steps shaded."""
    for key, label in (("theta0_deg", r"$\theta_0$"), ("theta1c_deg", r"$\theta_{1c}$"),
                       ("theta1s_deg", r"$\theta_{1s}$")):
        ax.plot(t, h[key], label=label)
    trimmed = [x == 1.0 for x in h["trimmed"]]
    ax.fill_between(t, 0, 1, where=trimmed, transform=ax.get_xaxis_transform(), color="tab:green",
                    alpha=0.12, label="trimmed")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("commanded pitch [deg]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=4)


def main():
    run = sys.argv[1]
    h = read(os.path.join(run, "history.csv"))
    c = read(os.path.join(run, "convergence.csv"))
    if not h:
        return
    t = h["time_s"]
    trimmed_run = "theta0_deg" in h
    fig, ax = plt.subplots(5 if trimmed_run else 4, 1, figsize=(8, 11 if trimmed_run else 9), sharex=False)
    ax[0].plot(t, [w * 1000 for w in h["tip_w_m"]], label="flap w")
    ax[0].plot(t, [v * 1000 for v in h["tip_v_m"]], label="lag v")
    ax[0].set_ylabel("tip displacement [mm]")
    ax[1].plot(t, h["tip_twist_deg"], color="tab:green")
    ax[1].set_ylabel("tip elastic twist [deg]")
    ax[2].plot(t, h["fz_total_n"], label="thrust (fz)")
    ax[2].plot(t, h["fy_total_n"], label="in-plane (fy)")
    ax[2].set_ylabel("blade force [N]")
    for a in ax[:3]:
        a.set_xlabel("time [s]")
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=8)
    ax[2].legend(fontsize=8)
    if c:
        res = [max(r, 1e-17) for r in c["residual_rel"]]
        ax[3].semilogy(range(len(res)), res, ".", ms=2)
        ax[3].set_xlabel("coupling iteration (all steps)")
        ax[3].set_ylabel("relative residual")
        ax[3].grid(alpha=0.3)
    if trimmed_run:
        plot_controls(ax[4], t, h)
    fig.suptitle(f"{os.path.basename(os.path.normpath(run))}: {len(t)} steps")
    fig.tight_layout()
    fig.savefig(os.path.join(run, "history.png"), dpi=110)


if __name__ == "__main__":
    main()
