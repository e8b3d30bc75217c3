#!/usr/bin/python3
"""Fan (Campbell) diagram from rotor-modes' frequencies.csv, with per-rev lines and measured points.

usage: plot_fan.py frequencies.csv [--comparison comparison.csv]
Writes fan.png (and comparison.png with per-point errors) next to frequencies.csv.
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"flap": "tab:blue", "lag": "tab:red", "torsion": "tab:green", "axial": "tab:gray"}


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def fan(rows, comparison, out):
    fig, ax = plt.subplots(figsize=(7, 5.5))
    curves = {}
    for r in rows:
        curves.setdefault((r["kind"], int(r["index"])), []).append((float(r["rpm"]), float(r["frequency_hz"])))
    top_rpm = max(float(r["rpm"]) for r in rows)
    top_hz = 0.0
    for (kind, index), pts in sorted(curves.items()):
        pts.sort()
        if len(pts) < 2:
            continue
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=COLOURS.get(kind, "k"), lw=1.6,
                label=kind if index == 1 else None)
        ax.annotate(f"{kind[0].upper()}{index}", pts[-1], fontsize=7, xytext=(3, 0), textcoords="offset points")
        top_hz = max(top_hz, pts[-1][1])
    for n in range(1, 13):
        ax.plot([0, top_rpm], [0, n * top_rpm / 60], color="0.75", lw=0.7, ls="--", zorder=0)
        ax.annotate(f"{n}/rev", (top_rpm, n * top_rpm / 60), fontsize=7, color="0.5")
    if comparison:
        for kind in COLOURS:
            pts = [(float(c["rpm"]), float(c["measured_hz"])) for c in comparison if c["mode"].startswith(kind)]
            if pts:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", mfc="none", color=COLOURS[kind], ms=6)
        ax.plot([], [], "o", mfc="none", color="k", label="measured")
    ax.set_xlim(0, top_rpm * 1.08)
    ax.set_ylim(0, min(top_hz * 1.1, 14 * top_rpm / 60 + 1) if top_rpm > 0 else top_hz * 1.1)
    ax.set_xlabel("rotor speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.set_title("Rotating blade frequencies (fan diagram)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=130)


def errors(comparison, out):
    fig, ax = plt.subplots(figsize=(7, 4))
    modes = sorted({c["mode"] for c in comparison})
    for m in modes:
        pts = sorted((float(c["rpm"]), float(c["error_percent"])) for c in comparison if c["mode"] == m)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label=m)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("rotor speed [rpm]")
    ax.set_ylabel("model - measured [%]")
    ax.set_title("Frequency error against measurement")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=130)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("frequencies")
    p.add_argument("--comparison")
    a = p.parse_args()
    rows = read(a.frequencies)
    comparison = read(a.comparison) if a.comparison else []
    d = os.path.dirname(os.path.abspath(a.frequencies))
    fan(rows, comparison, os.path.join(d, "fan.png"))
    if comparison:
        errors(comparison, os.path.join(d, "comparison.png"))


if __name__ == "__main__":
    main()
