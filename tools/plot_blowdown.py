#!/usr/bin/python3
"""A coldgas blowdown against a measured one.

Reads the HDF5 file of `coldgas blowdown -o` (docs/results-format.md, "The blowdown file") and,
with --measured, an experiment file in the layout of tests/data/haque1992_I1.json (its
"measured" block: pressure_bar, T_gas_high_K, T_gas_low_K, T_wall_inner_K, T_wall_outer_K, each
with its own time_s):

  top     vessel pressure, model against measurement (bar), and below it the model's error in per
          cent of the reading at the measured times
  middle  gas temperature: the model, both gas thermocouples and their mean (the lower one
          interpolated at the upper one's time stamps)
  bottom  wall temperature: the model's lumped wall and both wall thermocouples

Several model files may be given (e.g. adiabatic and wall runs): each is drawn, labelled by its
gas model, heat transfer and C_d.

Exit status: 0 plotted, 2 bad input (no such file, not a blowdown file, an experiment file without
the series, an -o that is not a regular file or is in a missing or read-only directory), 1 the
image could not be written (tools/plot_common.py).

    tools/plot_blowdown.py FILE.h5 [FILE.h5 ...] [--measured EXPERIMENT.json] [-o FILE.png|.pdf|.svg]
"""

import argparse
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from plot_common import InputError, check_output, open_hdf5, run, save_figure, text_attribute  # noqa: E402

PA_PER_BAR = 1.0e5
DPI = 100
FIGURE_SIZE_IN = (11.0, 12.0)  # 1100 x 1200 px
SERIES = ("pressure_bar", "T_gas_high_K", "T_gas_low_K")


def read_model(path):
    with open_hdf5(path, "blowdown", ["timeseries"]) as file:
        series = file["timeseries"]
        for name in ("time_s", "pressure_Pa", "gas_temperature_K", "wall_temperature_K"):
            if name not in series:
                raise InputError(f"{path} is not a coldgas blowdown file: /timeseries has no {name}")
        cd = float(file.attrs.get("discharge_coefficient", float("nan")))
        label = (f"{text_attribute(file, 'heat_transfer')}-{text_attribute(file, 'gas_model')}, "
                 f"C_d = {cd:.4f}")
        return {
            "label": label,
            "title": text_attribute(file, "title"),
            "time_s": series["time_s"][()],
            "pressure_Pa": series["pressure_Pa"][()],
            "gas_temperature_K": series["gas_temperature_K"][()],
            "wall_temperature_K": series["wall_temperature_K"][()],
            "heat_transfer": text_attribute(file, "heat_transfer"),
        }


def read_measured(path):
    if not pathlib.Path(path).is_file():
        raise InputError(f"no such file: {path}")
    try:
        with open(path, encoding="utf-8") as stream:
            measured = json.load(stream)["measured"]
        series = {name: (np.asarray(measured[name]["time_s"], float), np.asarray(measured[name]["value"], float))
                  for name in measured}
    except (ValueError, KeyError, TypeError) as error:
        raise InputError(f"{path}: not an experiment file with a 'measured' block of series ({error})") from None
    for name in SERIES:
        if name not in series:
            raise InputError(f"{path}: the 'measured' block has no {name}")
    return series


def thermocouple_mean(series):
    """The gas thermocouples' mean at the upper one's time stamps (the lower one interpolated)."""
    t_high, high = series["T_gas_high_K"]
    t_low, low = series["T_gas_low_K"]
    inside = (t_high >= t_low[0]) & (t_high <= t_low[-1])
    return t_high[inside], 0.5 * (high[inside] + np.interp(t_high[inside], t_low, low))


def plot(args, output):
    models = [read_model(path) for path in args.results]
    measured = read_measured(args.measured) if args.measured else None
    check_output(output)
    figure = plt.figure(figsize=FIGURE_SIZE_IN, dpi=DPI, layout="constrained")
    figure.suptitle(models[0]["title"] or "coldgas blowdown", fontsize=13)
    pressure, error, gas, wall = figure.subplots(4, 1, sharex=True, height_ratios=[3.0, 1.2, 3.0, 2.0])
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, model in enumerate(models):
        colour = colours[i % len(colours)]
        pressure.plot(model["time_s"], model["pressure_Pa"] / PA_PER_BAR, color=colour, label=model["label"])
        gas.plot(model["time_s"], model["gas_temperature_K"], color=colour, label=model["label"])
        if model["heat_transfer"] == "wall":
            wall.plot(model["time_s"], model["wall_temperature_K"], color=colour, label=model["label"])
        if measured is not None:
            t, p_bar = measured["pressure_bar"]
            reached = t <= model["time_s"][-1]
            model_bar = np.interp(t[reached], model["time_s"], model["pressure_Pa"]) / PA_PER_BAR
            error.plot(t[reached], 100.0 * (model_bar - p_bar[reached]) / p_bar[reached], "o-", color=colour,
                       markersize=3, label=model["label"])
    if measured is not None:
        t, p_bar = measured["pressure_bar"]
        pressure.plot(t, p_bar, "ks", markersize=4, label="measured")
        gas.plot(*measured["T_gas_high_K"], "^", color="0.35", markersize=4, label="measured, upper thermocouple")
        gas.plot(*measured["T_gas_low_K"], "v", color="0.35", markersize=4, label="measured, lower thermocouple")
        gas.plot(*thermocouple_mean(measured), "ks-", markersize=4, linewidth=0.8, label="measured, mean of the two")
        for name, marker, label in (("T_wall_inner_K", "^", "measured, wall (labelled inner)"),
                                    ("T_wall_outer_K", "v", "measured, wall (labelled outer)")):
            if name in measured:
                wall.plot(*measured[name], marker, color="0.35", markersize=4, label=label)
    pressure.set_ylabel("vessel pressure [bar]")
    pressure.legend(fontsize=8)
    error.axhline(0.0, color="0.6", linewidth=0.8)
    error.set_ylabel("model − measured\n[% of reading]")
    gas.set_ylabel("gas temperature [K]")
    gas.legend(fontsize=8, ncol=2)
    wall.set_ylabel("wall temperature [K]")
    wall.set_xlabel("time [s]")
    if wall.has_data():
        wall.legend(fontsize=8)
    for axes in (pressure, error, gas, wall):
        axes.grid(True, alpha=0.3)
    save_figure(figure, output, DPI)
    return output


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("results", nargs="+", help="HDF5 files of `coldgas blowdown -o`")
    parser.add_argument("--measured", help="experiment file (tests/data/haque1992_I1.json layout)")
    parser.add_argument("-o", "--output", help="image file (.png, .pdf, .svg); "
                        "default: FILE_blowdown.png beside the first file")
    args = parser.parse_args(argv)
    output = args.output or str(pathlib.Path(args.results[0]).with_suffix("")) + "_blowdown.png"
    return run("plot_blowdown", lambda: plot(args, output))


if __name__ == "__main__":
    sys.exit(main())
