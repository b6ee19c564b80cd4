#!/usr/bin/python3
"""The outcome of a coldgas Monte Carlo: how many corrections the as-built system supports, and
the gas it leaves.

Reads only the Monte Carlo file of `coldgas montecarlo -o MC.h5` (docs/results-format.md). Two
histograms over the runs: corrections supported (the required N_c and the nominal system's count
marked) and the residual gas at the end of correction N_c (the nominal residual marked); the
title gives the probability that the as-built system supports N_c corrections and its 95 %
(Wilson) interval.

Exit status: 0 plotted, 2 bad input (no such file, not a Monte Carlo file, an -o that is not a
regular file or is in a missing or read-only directory), 1 the image could not be written
(tools/plot_common.py: the image is written under a temporary name and renamed into place).

    tools/plot_montecarlo.py MC.h5 [-o FILE.png|.pdf|.svg] [--describe]
"""

import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_common import (InputError, check_output, figure_description, open_hdf5,  # noqa: E402
                         run, save_figure, text_attribute)

DPI = 100
FIGURE_SIZE_IN = (11.0, 5.5)  # 1100 x 550 px


def scalar(attributes, name):
    if name not in attributes:
        raise InputError(f"the Monte Carlo file's /summary has no attribute {name}")
    value = attributes[name]
    return value.item() if hasattr(value, "item") else value


def read(path):
    with open_hdf5(path, "Monte Carlo", ("runs", "summary")) as file:
        runs, summary = file["runs"], file["summary"].attrs
        for name in ("corrections_supported", "residual_gas_kg"):
            if name not in runs:
                raise InputError(f"{path} has no /runs/{name}")
        return {
            "supported": np.asarray(runs["corrections_supported"][...], dtype=float),
            "residual_kg": np.asarray(runs["residual_gas_kg"][...], dtype=float),
            "required": int(scalar(summary, "required_corrections")),
            "nominal_supported": int(scalar(summary, "nominal_corrections_supported")),
            "nominal_residual_kg": float(scalar(summary, "nominal_residual_gas_kg")),
            "p": float(scalar(summary, "probability_supported")),
            "p_low": float(scalar(summary, "probability_supported_low")),
            "p_high": float(scalar(summary, "probability_supported_high")),
            "title": text_attribute(file, "title"),
        }


def bins_of(values, integer):
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return 1
    low, high = finite.min(), finite.max()
    if integer:
        width = max(1.0, np.ceil((high - low + 1) / 60.0))
        return np.arange(low - 0.5, high + width + 0.5, width)
    return 50 if high > low else 1


def plot(data, output):
    figure = plt.figure(figsize=FIGURE_SIZE_IN, dpi=DPI, layout="constrained")
    left, right = figure.subplots(1, 2)
    left.hist(data["supported"], bins=bins_of(data["supported"], True), color="tab:blue", alpha=0.8)
    left.axvline(data["required"], color="tab:red", linestyle="--", label=f"N_c = {data['required']}")
    left.axvline(data["nominal_supported"], color="black", linestyle=":",
                 label=f"nominal: {data['nominal_supported']}")
    left.set_xlabel("corrections supported")
    left.set_ylabel("runs")
    left.legend(loc="upper left")

    residual_g = data["residual_kg"][np.isfinite(data["residual_kg"])] * 1e3
    right.hist(residual_g, bins=bins_of(residual_g, False), color="tab:green", alpha=0.8)
    right.axvline(data["nominal_residual_kg"] * 1e3, color="black", linestyle=":",
                  label=f"nominal: {data['nominal_residual_kg'] * 1e3:.4g} g")
    right.set_xlabel("residual gas at the end of correction N_c [g]")
    right.set_ylabel("runs")
    right.legend(loc="upper right")

    runs = data["supported"].size
    figure.suptitle(f"{data['title']}\nP(supports {data['required']} corrections) = {data['p']:.3f}, "
                    f"95 % interval [{data['p_low']:.3f}, {data['p_high']:.3f}] (Wilson), {runs} runs",
                    fontsize=10)
    save_figure(figure, output, DPI)
    return figure


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("file", help="the Monte Carlo file of coldgas montecarlo -o")
    parser.add_argument("-o", "--output", help="the plot (.png, .pdf, .svg); default: FILE with .png")
    parser.add_argument("--describe", action="store_true",
                        help="print what the figure shows (labels, legend, texts) before its path")
    args = parser.parse_args(argv)
    output = args.output or str(pathlib.Path(args.file).with_suffix(".png"))

    def draw():
        data = read(args.file)
        check_output(output)
        figure = plot(data, output)
        return (output, figure_description(figure)) if args.describe else output

    return run("plot_montecarlo", draw)


if __name__ == "__main__":
    sys.exit(main())
