#!/usr/bin/python3
"""The tank gas's path through the corrections of a coldgas replay (the report's fig. 2.5).

Reads only the HDF5 result file of `coldgas simulate -o RESULT.h5 --set simulation.output=full`
(docs/results-format.md): /timeseries (every integrator step) and /corrections.

  left   T-s: the tank temperature against the specific entropy, relative to the initial state
  right  p-v: the tank pressure against the specific volume (logarithmic axes, where an
         isentrope p v^k = const is a straight line, when the pressure spans a factor 3 or
         more; else linear)

Every correction's path in grey; the first and the last correction in colour, phase by phase: the
two jets (an isentropic expansion of the gas left in the tank: s constant, eq. 2.17), the coast
between them (the valves closed, the state frozen: a point), and the re-warming to the next
correction (isochoric: v constant, T back towards the satellite's temperature). The states 1-4 of
fig. 2.5 are numbered: 1 start of the first jet, 2 its end, 3 the end of the coast, 4 the end of
the second jet; 1' the start of the next correction.

The gas is the perfect gas of k and R (gas.heat_capacity_ratio, gas.gas_constant_J_per_kgK of the
scenario kept in the file's scenario_text), as in the report:

  s - s_i = c_p ln(T / T_i) - R ln(p / p_i),  c_p = k R / (k - 1),    v = R T / p

with (p_i, T_i) the tank at t = 0 (the root attributes initial_pressure_Pa, initial_temperature_K;
else the first sample). With gas.model = "reference" the replay's (p, T) are the real gas's and the
figure says that s and v are the perfect gas's at them.

--describe prints what the figure shows (titles, labels, legend, texts) and, per highlighted
correction, the entropy change of its jets, its coast and its re-warming (with the isochore's
closed form c_v ln(T_1' / T_4)), one line each, before the image path.

Exit status: 0 plotted, 2 bad input (no such file, not a coldgas result file, no /timeseries, no k
or R in the scenario, an -o that is not a regular file or is in a missing or read-only directory),
1 the image could not be written (tools/plot_common.py).

    tools/plot_tank_state.py RESULT.h5 [-o FILE.png|.pdf|.svg] [--describe]
"""

import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from plot_common import (InputError, check_output, figure_description, open_hdf5,  # noqa: E402
                         run, save_figure, scenario_of, text_attribute)

PA_PER_BAR = 1.0e5
DPI = 100
FIGURE_SIZE_IN = (14.0, 7.0)  # 1400 x 700 px
PHASE_JETS = (1, 3)
PHASE_COAST = 2
PHASE_REST = 0
HIGHLIGHT = {"first": ("tab:blue", "-"), "last": ("tab:red", "-")}
JET_WIDTH = 2.6
REWARMING_SAMPLES = 64  # points along a drawn isochore
LOG_SPAN_MIN = 3.0  # p-v on logarithmic axes when the pressure spans this factor or more


class TankPath:
    """The tank state at every sample of /timeseries, with s and v of the perfect gas."""

    def __init__(self, path):
        with open_hdf5(path, "result", ("corrections",)) as result:
            if "timeseries" not in result:
                raise InputError(f"no /timeseries in {path}: run the simulation with "
                                 "--set simulation.output=full")
            series = result["timeseries"]
            for name in ("time_s", "tank_pressure_Pa", "tank_temperature_K", "phase",
                         "correction"):
                if name not in series:
                    raise InputError(f"{path} has no /timeseries/{name}")
            self.pressure_Pa = np.asarray(series["tank_pressure_Pa"][()], dtype=float)
            self.temperature_K = np.asarray(series["tank_temperature_K"][()], dtype=float)
            self.phase = np.asarray(series["phase"][()], dtype=int)
            self.correction = np.asarray(series["correction"][()], dtype=int)
            if self.pressure_Pa.size < 2:
                raise InputError(f"{path}: /timeseries has fewer than two samples")
            scenario = scenario_of(result)
            gas = scenario.get("gas", {})
            self.k = gas.get("heat_capacity_ratio")
            self.R = gas.get("gas_constant_J_per_kgK")
            if not all(isinstance(value, (int, float)) for value in (self.k, self.R)):
                raise InputError(f"{path}: its scenario_text gives no gas.heat_capacity_ratio "
                                 "and gas.gas_constant_J_per_kgK")
            self.p_i = float(result.attrs.get("initial_pressure_Pa", self.pressure_Pa[0]))
            self.T_i = float(result.attrs.get("initial_temperature_K", self.temperature_K[0]))
            self.gas_model = text_attribute(result, "gas_model", "ideal")
            self.gas_name = gas.get("name", "nitrogen")
            self.title = scenario.get("title") or str(path)
            self.count = int(result["corrections"]["index"].shape[0])
        self.c_p = self.k * self.R / (self.k - 1.0)
        self.c_v = self.R / (self.k - 1.0)
        self.entropy = self.entropy_of(self.pressure_Pa, self.temperature_K)
        self.volume = self.R * self.temperature_K / self.pressure_Pa  # v = R T / p [m^3/kg]

    def entropy_of(self, pressure_Pa, temperature_K):
        """s - s_i of the perfect gas [J/(kg K)]."""
        return (self.c_p * np.log(temperature_K / self.T_i)
                - self.R * np.log(pressure_Pa / self.p_i))

    def rows(self, correction):
        return np.flatnonzero(self.correction == correction)


def phase_runs(rows, phase):
    """(phase, rows) of each run of one phase among `rows`: a run starts at the last sample of the
    one before (the step into a phase belongs to it), so that the runs join."""
    runs = []
    for i, row in enumerate(rows):
        if runs and runs[-1][0] == phase[row]:
            runs[-1][1].append(row)
        else:
            runs.append((phase[row], ([rows[i - 1]] if i else []) + [row]))
    return runs


def same_volume(path, row, other_row):
    """Whether two samples have the same specific volume (to 1e-9: the tank's mass is constant
    at rest, and v = R T / p from the replay's p and T)."""
    return abs(path.volume[other_row] / path.volume[row] - 1.0) < 1e-9


def isochore(path, start_row, end_row):
    """(s, T, v, p) along the isochore from sample `start_row`'s state to the temperature of
    `end_row` (v of the start: s = s_4 + c_v ln(T / T_4), p = R T / v)."""
    v = path.volume[start_row]
    T = np.linspace(path.temperature_K[start_row], path.temperature_K[end_row], REWARMING_SAMPLES)
    s = path.entropy[start_row] + path.c_v * np.log(T / path.temperature_K[start_row])
    return s, T, np.full(T.size, v), path.R * T / v


def draw_correction(path, axes, correction, color, label, summary):
    """One correction phase by phase on both diagrams, its states 1-4 numbered, and the
    re-warming to the next correction. Appends the entropy changes to `summary`."""
    ts_axis, pv_axis = axes
    rows = path.rows(correction)
    runs = phase_runs(rows, path.phase)
    jet_ds, coast_ds = 0.0, 0.0
    for phase, run_rows in runs:
        run_rows = np.asarray(run_rows)
        s, T = path.entropy[run_rows], path.temperature_K[run_rows]
        v, p = path.volume[run_rows], path.pressure_Pa[run_rows] / PA_PER_BAR
        if phase in PHASE_JETS:
            jet_ds += s[-1] - s[0]
            style = dict(color=color, lw=JET_WIDTH, solid_capstyle="round")
        elif phase == PHASE_COAST:
            coast_ds += s[-1] - s[0]
            style = dict(color=color, lw=1.0, marker="s", markersize=7, mfc="white")
        else:  # rest: the re-warming as the replay integrated it (simulation.rewarming)
            style = dict(color=color, lw=1.2, ls="--")
            if same_volume(path, run_rows[0], run_rows[-1]):  # between its samples, the isochore
                s, T, v, p = isochore(path, run_rows[0], run_rows[-1])
                p = p / PA_PER_BAR
        ts_axis.plot(s, T, **style)
        pv_axis.plot(v, p, **style)

    active = [row for row in rows if path.phase[row] != PHASE_REST]
    points = {}
    for phase, run_rows in runs:  # 1: start of the first jet; 2, 3, 4: the ends of the phases
        if phase == 1:
            points.setdefault("1", run_rows[0])
            points["2"] = run_rows[-1]
        elif phase == PHASE_COAST:
            points["3"] = run_rows[-1]
        elif phase == 3:
            points["4"] = run_rows[-1]
    for name, row in points.items():
        offset = {"1": (-14, 4), "2": (6, -12), "3": (8, 4), "4": (6, -12)}[name]
        for axis, xy in ((ts_axis, (path.entropy[row], path.temperature_K[row])),
                         (pv_axis, (path.volume[row], path.pressure_Pa[row] / PA_PER_BAR))):
            axis.plot(*xy, "o", color=color, markersize=5)
            axis.annotate(name, xy=xy, xytext=offset, textcoords="offset points", color=color,
                          fontsize=10, fontweight="bold")

    # The re-warming: from the end of this correction's samples to the start of the next one.
    following = path.rows(correction + 1)
    rewarming_ds = float("nan")
    if active and following.size:
        last, first_next = rows[-1], following[0]
        rewarming_ds = path.entropy[first_next] - path.entropy[points.get("4", active[-1])]
        closed_ds = path.c_v * np.log(path.temperature_K[first_next]
                                      / path.temperature_K[points.get("4", active[-1])])
        jumps = abs(path.temperature_K[first_next] / path.temperature_K[last] - 1.0) > 1e-12
        if jumps and same_volume(path, last, first_next):
            s, T, v, p = isochore(path, last, first_next)
            ts_axis.plot(s, T, color=color, lw=1.2, ls="--")
            pv_axis.plot(v, p / PA_PER_BAR, color=color, lw=1.2, ls="--")
        xy_ts = (path.entropy[first_next], path.temperature_K[first_next])
        xy_pv = (path.volume[first_next], path.pressure_Pa[first_next] / PA_PER_BAR)
        for axis, xy in ((ts_axis, xy_ts), (pv_axis, xy_pv)):
            axis.plot(*xy, "o", color=color, markersize=5, mfc="white")
            axis.annotate("1'", xy=xy, xytext=(6, 4), textcoords="offset points", color=color,
                          fontsize=10, fontweight="bold")
        summary.append(f"{label} correction {correction}: re-warming delta s = "
                       f"{rewarming_ds:.12g} J/(kg K), isochore c_v ln(T_1'/T_4) = "
                       f"{closed_ds:.12g} J/(kg K)")
    summary.append(f"{label} correction {correction}: jets delta s = {jet_ds:.3e} J/(kg K), "
                   f"coast delta s = {coast_ds:.3e} J/(kg K)")


def plot(args, output):
    path = TankPath(args.result)
    check_output(output)
    figure = plt.figure(figsize=FIGURE_SIZE_IN, dpi=DPI, layout="constrained")
    ideal = "" if path.gas_model == "ideal" else (
        f"\nthe replay's gas is the reference equation of state of {path.gas_name}: s and v "
        "here are the perfect gas's at its (p, T)")
    figure.suptitle(f"{path.title}\ntank gas state through {path.count} corrections "
                    f"(perfect gas, k = {path.k:g}, R = {path.R:g} J/(kg K)){ideal}\n"
                    "states: 1 start of the first jet, 2 its end, 3 end of the coast, 4 end of "
                    "the second jet (report, fig. 2.5); 1' start of the next correction",
                    fontsize=11)
    ts_axis, pv_axis = figure.subplots(1, 2)

    # Every correction's path, in time order, thin and grey.
    for axis, x, y in ((ts_axis, path.entropy, path.temperature_K),
                       (pv_axis, path.volume, path.pressure_Pa / PA_PER_BAR)):
        axis.plot(x, y, color="0.7", lw=0.8, zorder=0)
        axis.plot(x[0], y[0], "P", color="black", markersize=10, zorder=4)
        axis.plot(x[-1], y[-1], "X", color="black", markersize=10, zorder=4)
    ts_axis.axhline(path.T_i, color="tab:green", ls=":", lw=1.0)

    summary = []
    chosen = [("first", 1)] + ([("last", path.count)] if path.count > 1 else [])
    for label, correction in chosen:
        color, _ = HIGHLIGHT[label]
        draw_correction(path, (ts_axis, pv_axis), correction, color, label, summary)

    ts_axis.set_xlabel("specific entropy $s - s_i$ [J/(kg K)]  (perfect gas)")
    ts_axis.set_ylabel("tank temperature $T$ [K]")
    ts_axis.set_title("T-s: jets isentropic (vertical), re-warming along an isochore")
    # Logarithmic where the pressure spans a factor of LOG_SPAN_MIN or more (a whole life, where
    # an isentrope is a straight line); else linear, where log ticks say little.
    logarithmic = np.ptp(np.log(path.pressure_Pa)) >= np.log(LOG_SPAN_MIN)
    if logarithmic:
        pv_axis.set_xscale("log")
        pv_axis.set_yscale("log")
    else:
        pv_axis.ticklabel_format(useOffset=False)
    pv_axis.set_xlabel("specific volume $v = R T / p$ [m$^3$/kg]")
    pv_axis.set_ylabel("tank pressure $p$ [bar]")
    pv_axis.set_title(f"p-v{' (logarithmic)' if logarithmic else ''}: jets along $p v^k$ = const, "
                      "re-warming at constant v")
    handles = [
        Line2D([], [], color="0.7", lw=0.8, label="every correction"),
        Line2D([], [], color=HIGHLIGHT["first"][0], lw=JET_WIDTH, label="first correction: jets"),
        Line2D([], [], color=HIGHLIGHT["last"][0], lw=JET_WIDTH, label="last correction: jets"),
        Line2D([], [], color="0.3", marker="s", mfc="white", ls="none",
               label="coast (frozen: valves closed)"),
        Line2D([], [], color="0.3", ls="--", label="re-warming (isochoric)"),
        Line2D([], [], marker="P", color="black", ls="none", label="start of life"),
        Line2D([], [], marker="X", color="black", ls="none", label="end of the replay"),
        Line2D([], [], color="tab:green", ls=":",
               label=f"initial temperature $T_i$ = {path.T_i:.5g} K"),
    ]
    ts_axis.legend(handles=handles, loc="best", fontsize=8.5)
    for axis in (ts_axis, pv_axis):
        axis.grid(True, which="both", alpha=0.3)
    save_figure(figure, output, DPI)
    return (output, figure_description(figure) + summary) if args.describe else output


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("result", help="HDF5 result file of `coldgas simulate` with "
                        "--set simulation.output=full")
    parser.add_argument("-o", "--output", help="image file (.png, .pdf, .svg); "
                        "default: RESULT_tank_state.png beside the result file")
    parser.add_argument("--describe", action="store_true",
                        help="print what the figure shows and the entropy changes of the first "
                             "and last correction before the image path")
    args = parser.parse_args(argv)
    output = args.output or str(pathlib.Path(args.result).with_suffix("")) + "_tank_state.png"
    return run("plot_tank_state", lambda: plot(args, output))


if __name__ == "__main__":
    sys.exit(main())
