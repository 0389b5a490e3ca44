#!/usr/bin/python3
"""Plots Meyers' Figures 8-10 from the CSV files of bench/tiling_figures.

usage: /usr/bin/python3 bench/plot_tiling_figures.py DIR   (reads DIR/*.csv, writes DIR/fig*.png)
"""
import csv
import statistics
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def medians(path, key, value, group="method"):
    data = defaultdict(lambda: defaultdict(list))
    with open(path) as f:
        for row in csv.DictReader(f):
            data[row[group]][int(row[key])].append(float(row[value]))
    return {g: sorted((k, statistics.median(v)) for k, v in d.items()) for g, d in data.items()}


def plot(series, xlabel, ylabel, title, out, logy=False):
    fig, ax = plt.subplots(figsize=(6, 4.2), dpi=110)
    labels = {"fku": "Fuchs-Kedem-Uselton (optimal)", "filterbank": "filter bank", "wavelet": "single wavelet"}
    for name, points in series.items():
        ax.plot([p[0] for p in points], [p[1] for p in points], marker="o", label=labels.get(name, name))
    ax.set_xscale("log", base=2)
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out)
    print("wrote", out)


def main():
    d = sys.argv[1]
    plot(medians(f"{d}/fig8_time.csv", "n", "seconds"), "vertices per contour (n)", "seconds (median over pairs)",
         "Figure 8: execution time, base case 64", f"{d}/fig8_time.png", logy=True)
    plot(medians(f"{d}/fig9_base.csv", "base", "cost_ratio"), "base-case size", "cost ratio optimal / multires",
         "Figure 9: cost ratio against base size, n = 1024", f"{d}/fig9_base.png")
    plot(medians(f"{d}/fig10_edges.csv", "n", "edges_per_vertex"), "vertices per contour (n)",
         "edges examined per added vertex", "Figure 10: local optimization, base case 8", f"{d}/fig10_edges.png")


if __name__ == "__main__":
    main()
