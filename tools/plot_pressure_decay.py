#!/usr/bin/python3
"""Tank pressure over a coldgas mission replay, and one correction in time.

Reads only the HDF5 result file of `coldgas simulate` (docs/results-format.md):

  left   the tank pressure at the start and at the end of every correction, replay against the
         closed form of eq. 2.36/2.37, with the regulator limit p_f (eq. 4.11) and the regulator
         dropout, against the correction number or (--days) the days from the start of life;
         below it the replay's departure from the closed form: in per cent when the replay flies
         the report's physics, in bar when it differs on purpose (simulation.mass_flow =
         "stagnation", gas.model = "reference", feed_line.regulator = "isenthalpic"), with the
         corrections the replay supports against N_c (--difference percent|bar chooses).
  right  one correction (--correction N, default the last) in time, from /timeseries: tank
         pressure, tank temperature, attitude angle (with the target delta psi), attitude rate,
         each on its own axis, the phases shaded; a correction the regulator did not hold
         through both jets (/corrections/regulated = 0) is marked FAILED, with the angle reached.

A file written without a time series (simulation.output = "corrections") has no right-hand
panel: the script says so and fails, unless --no-timeseries asks for the left panel only.

Exit status: 0 plotted, 2 bad input (no such file, not a coldgas result file, no /timeseries,
no such correction, an -o that is not a regular file or is in a missing or read-only directory),
1 the image could not be written (tools/plot_common.py).

    tools/plot_pressure_decay.py RESULT.h5 [-o FILE.png|.pdf|.svg] [--correction N] [--log]
                                           [--no-timeseries] [--days]
                                           [--difference auto|percent|bar] [--describe]

--describe prints what the figure shows (titles, axis labels, legend entries, texts), one line
each, before the image path.
"""

import argparse
import json
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import h5py  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from plot_common import (InputError, check_output, figure_description, open_hdf5,  # noqa: E402
                         run, save_figure, scenario_of, text_attribute, text_of)

PA_PER_BAR = 1.0e5
S_PER_DAY = 86400.0
FAILED_COLOR = "tab:red"
# The replay's physics where it is the report's: the difference to the closed form is then a
# numerical one, in per cent; any other choice departs on purpose, and the difference is in bar.
REPORT_PHYSICS = {"mass_flow": "design", "gas_model": "ideal", "regulator": "isothermal"}
DPI = 100
FIGURE_SIZE_IN = (16.0, 9.0)       # both panels: 1600 x 900 px
FIGURE_SIZE_DECAY_IN = (11.0, 7.0)  # --no-timeseries: 1100 x 700 px
PHASES = {  # /timeseries/phase: name and shade
    0: ("rest", "#ffffff"),
    1: ("first jet", "#f4c7a1"),
    2: ("coast", "#d9d9d9"),
    3: ("second jet", "#a9c8e8"),
}


def open_result(path):
    return open_hdf5(path, "result", ("corrections", "closed_form"))


def scenario_title(result, path):
    """The scenario's `title`, from the TOML kept in the root attribute scenario_text."""
    return scenario_of(result).get("title") or str(path)


def read(group, name):
    if name not in group:
        raise InputError(f"{group.file.filename} has no {group.name}/{name}")
    return np.asarray(group[name][()], dtype=float)


def event_names(events):
    """One name per event row: the `name` dataset, or `kind` decoded by its `codes` attribute
    ("0 regulator_dropout, 1 tank_exhausted")."""
    if "name" in events:
        return [text_of(name).lower() for name in events["name"][()]]
    if "kind" in events:
        codes_text = text_attribute(events["kind"], "codes")
        pairs = [code.strip().split(" ", 1) for code in codes_text.split(",")]
        codes = dict(pair for pair in pairs if len(pair) == 2)
        return [codes.get(str(kind), "").lower() for kind in events["kind"][()]]
    return []


def dropout_correction(result, correction_numbers):
    """The first correction the regulator did not hold through, or None: from
    /corrections/regulated, else from a dropout event in /events if the file has one."""
    corrections = result["corrections"]
    if "regulated" in corrections:
        unregulated = np.flatnonzero(np.asarray(corrections["regulated"][()]) == 0)
        if unregulated.size:
            return int(correction_numbers[unregulated[0]])
    events = result.get("events")
    if isinstance(events, h5py.Group) and "time_s" in events:
        names = event_names(events)
        rows = [row for row, name in enumerate(names) if "dropout" in name]
        if rows and "correction" in events:
            return int(events["correction"][rows[0]])
        if rows:
            starts = read(corrections, "start_time_s")
            at = int(np.searchsorted(starts, events["time_s"][rows[0]], side="right")) - 1
            return int(correction_numbers[max(at, 0)])
    return None


def summary_of(result):
    """The `coldgas simulate --json` object kept in the root attribute simulation_summary."""
    try:
        return json.loads(text_attribute(result, "simulation_summary") or "{}")
    except json.JSONDecodeError:
        return {}


def physics_departures(summary):
    """The replay's choices that are not the report's (`mass_flow = "stagnation"`, ...)."""
    return [f'{key} = "{summary[key]}"' for key, report in REPORT_PHYSICS.items()
            if summary.get(key, report) != report]


def plot_decay(result, axis, difference_axis, log_scale, in_days=False, difference="auto"):
    corrections, closed_form = result["corrections"], result["closed_form"]
    start_bar = read(corrections, "start_pressure_Pa") / PA_PER_BAR
    end_bar = read(corrections, "end_pressure_Pa") / PA_PER_BAR
    number = (read(corrections, "index") if "index" in corrections
              else np.arange(1, start_bar.size + 1, dtype=float))
    closed_start_bar = read(closed_form, "start_pressure_Pa") / PA_PER_BAR
    closed_end_bar = read(closed_form, "end_pressure_Pa") / PA_PER_BAR
    marker = "o" if number.size <= 60 else None
    # The x axis: the correction number, or the days from the start of life to its start.
    x = read(corrections, "start_time_s") / S_PER_DAY if in_days else number
    x_label = ("days from the start of life (at the start of each correction)" if in_days
               else "correction number")

    axis.plot(x, start_bar, color="tab:blue", marker=marker, markersize=3, lw=1.4,
              label="replay, start of correction")
    axis.plot(x, end_bar, color="tab:red", marker=marker, markersize=3, lw=1.4,
              label="replay, end of correction")
    axis.plot(x, closed_start_bar, color="black", ls="--", lw=0.9,
              label="closed form, start (eq. 2.36)")
    axis.plot(x, closed_end_bar, color="black", ls=":", lw=1.2,
              label="closed form, end (eq. 2.37)")
    if "sizing" in result and "final_pressure_Pa" in result["sizing"]:
        final_bar = float(result["sizing"]["final_pressure_Pa"][()]) / PA_PER_BAR
        axis.axhline(final_bar, color="tab:green", lw=1.2,
                     label=f"regulator limit $p_f$ = {final_bar:.3g} bar (eq. 4.11)")
    dropout = dropout_correction(result, number)
    if dropout is not None:
        at = np.flatnonzero(number == dropout)
        dropout_x = x[at[0]] if at.size else dropout
        for each_axis in (axis, difference_axis):
            each_axis.axvline(dropout_x, color="tab:purple", ls="-.", lw=1.2)
        when = f", day {dropout_x:.4g}" if in_days else ""
        axis.annotate(f"regulator dropout\ncorrection {dropout}{when}", xy=(dropout_x, 0.5),
                      xycoords=("data", "axes fraction"), xytext=(-6, 0),
                      textcoords="offset points", ha="right", color="tab:purple")

    if log_scale:
        axis.set_yscale("log")
    axis.set_ylabel("tank pressure $p$ [bar]  (1 bar = $10^5$ Pa)")
    axis.set_title("tank pressure at the start and end of every correction")
    axis.grid(True, which="both", alpha=0.3)
    axis.legend(loc="best", fontsize=9)
    if not in_days:
        axis.xaxis.set_major_locator(MaxNLocator(integer=True, steps=[1, 2, 5, 10]))
    axis.tick_params(labelbottom=False)

    # How far the replay departs from the closed form: the curves above overlay too closely to
    # see. In per cent where the replay flies the report's physics (a numerical difference); in
    # bar where it departs on purpose, when a relative difference near the end of life, where
    # the closed form's pressure falls to p_f or below, reads thousands of per cent.
    summary = summary_of(result)
    departures = physics_departures(summary)
    in_bar = difference == "bar" or (difference == "auto" and bool(departures))
    with np.errstate(divide="ignore", invalid="ignore"):
        if in_bar:
            start_difference = start_bar - closed_start_bar
            end_difference = end_bar - closed_end_bar
        else:
            start_difference = 100.0 * (start_bar - closed_start_bar) / closed_start_bar
            end_difference = 100.0 * (end_bar - closed_end_bar) / closed_end_bar
    difference_axis.plot(x, start_difference, color="tab:blue", lw=1.0, label="start")
    difference_axis.plot(x, end_difference, color="tab:red", lw=1.0, label="end")
    difference_axis.axhline(0.0, color="black", lw=0.6)
    if "corrections_supported" in summary and "corrections_designed" in summary:
        why = f" ({', '.join(departures)})" if departures else ""
        difference_axis.set_title(
            f"corrections supported: {summary['corrections_supported']} of the "
            f"{summary.get('corrections_simulated', number.size)} replayed{why}; "
            f"the design's $N_c$ = {summary['corrections_designed']}", fontsize=9)
    # Scaled to the regulated corrections: after a dropout the closed form no longer applies.
    held = number < dropout if dropout is not None else np.full(number.size, True)
    shown = np.concatenate([start_difference[held], end_difference[held]])
    shown = shown[np.isfinite(shown)]
    if shown.size and np.ptp(shown) > 0:
        pad = 0.1 * np.ptp(shown)
        difference_axis.set_ylim(shown.min() - pad, shown.max() + pad)
    difference_axis.set_xlabel(x_label)
    difference_axis.set_ylabel("replay − closed form\n" +
                               ("[bar]" if in_bar else "[% of closed form]"))
    difference_axis.grid(True, alpha=0.3)
    difference_axis.legend(loc="best", fontsize=8, ncol=2)


def phase_spans(time, phase):
    """(start, end, phase) of each run of one phase; the step from sample i to i+1 is in the
    phase of sample i+1, the mode the integrator was in when it reached it."""
    spans = []
    for i in range(1, time.size):
        if spans and spans[-1][2] == phase[i]:
            spans[-1][1] = time[i]
        else:
            spans.append([time[i - 1], time[i], phase[i]])
    return spans


def plot_correction(result, axes, correction):
    corrections, series = result["corrections"], result["timeseries"]
    starts = read(corrections, "start_time_s")
    count = starts.size
    if not 1 <= correction <= count:
        raise InputError(f"--correction {correction}: the file has corrections 1 to {count}")
    row = correction - 1
    correction_start = starts[row]
    correction_end = starts[row + 1] if row + 1 < count else np.inf

    time = read(series, "time_s")
    phase = np.asarray(series["phase"][()], dtype=int) if "phase" in series else np.zeros(time.size)
    if "correction" in series:  # which correction each sample belongs to: exact at the shared instants
        inside = np.asarray(series["correction"][()], dtype=int) == correction
    else:
        inside = (time >= correction_start) & (time < correction_end)
    active = inside & (phase != 0)
    if not active.any():
        raise InputError(f"{result.filename}: /timeseries has no jet or coast samples in "
                         f"correction {correction}")
    # The correction's jets and coast, with a margin of rest on each side.
    first_active, last_active = time[active].min(), time[active].max()
    margin = 0.08 * (last_active - first_active)
    shown_from = first_active - margin - correction_start
    shown_to = last_active + margin - correction_start
    window = inside & (time >= first_active - margin) & (time <= last_active + margin)
    window |= np.convolve(window, [1, 1, 1], mode="same").astype(bool) & inside  # to the edges
    t = time[window] - correction_start
    pressure_bar = read(series, "tank_pressure_Pa")[window] / PA_PER_BAR
    temperature_K = read(series, "tank_temperature_K")[window]
    angle_deg = read(series, "attitude_angle_deg")[window]
    rate_deg_per_s = read(series, "attitude_rate_deg_per_s")[window]

    pressure_axis, temperature_axis, angle_axis, rate_axis = axes
    shown_phases = set()
    for span_start, span_end, span_phase in phase_spans(t, phase[window]):
        if span_phase == 0:
            continue
        shown_phases.add(span_phase)
        for axis in axes:
            axis.axvspan(span_start, span_end, color=PHASES[span_phase][1], alpha=0.6, lw=0)

    # Pressure and temperature each on an axis of its own (on twin axes the curves overlay).
    pressure_axis.plot(t, pressure_bar, color="tab:blue", lw=1.5, marker=".", markersize=3)
    pressure_axis.set_ylabel("tank pressure [bar]")
    pressure_axis.ticklabel_format(axis="y", useOffset=False)
    temperature_axis.plot(t, temperature_K, color="tab:red", lw=1.5, marker=".", markersize=3)
    temperature_axis.set_ylabel("tank temperature [K]")
    temperature_axis.ticklabel_format(axis="y", useOffset=False)

    angle_axis.plot(t, angle_deg, color="black", lw=1.5, marker=".", markersize=4)
    angle_axis.set_ylabel("attitude angle [deg]")
    target_deg = scenario_of(result).get("mission", {}).get("correction_angle_deg")
    if isinstance(target_deg, (int, float)):
        angle_axis.axhline(target_deg, color="tab:green", ls="--", lw=1.0)
        angle_axis.annotate(f"target Δψ = {target_deg:g}°", xy=(0.01, target_deg),
                            xycoords=("axes fraction", "data"), xytext=(0, -12),
                            textcoords="offset points", color="tab:green", fontsize=8.5)
    rate_axis.plot(t, rate_deg_per_s, color="black", lw=1.5, marker=".", markersize=4)
    rate_axis.set_ylabel("attitude rate [deg/s]")
    rate_axis.set_xlabel("time since the start of the correction [s]  (dots: integrator steps)")
    for axis in axes:
        axis.grid(True, alpha=0.3)
        axis.set_xlim(shown_from, shown_to)
    for axis in axes[:-1]:
        axis.tick_params(labelbottom=False)

    timing = ""
    if "firing_time_s" in corrections and "coast_time_s" in corrections:
        timing = (f":  $t_1$ = {corrections['firing_time_s'][row]:.3f} s, "
                  f"$t_d$ = {corrections['coast_time_s'][row]:.3f} s")
    failed = "regulated" in corrections and int(corrections["regulated"][row]) == 0
    if failed:  # the regulator did not hold p_0b through both jets: the correction fell short
        reached = (f", ψ reached {corrections['achieved_angle_deg'][row]:.4g}°"
                   if "achieved_angle_deg" in corrections else "")
        pressure_axis.set_title(f"correction {correction} of {count} in time{timing}\n"
                                f"FAILED: the regulator did not hold $p_{{0b}}$ through both "
                                f"jets{reached}", color=FAILED_COLOR, fontweight="bold")
        for axis in axes:
            for spine in axis.spines.values():
                spine.set_edgecolor(FAILED_COLOR)
                spine.set_linewidth(1.6)
    else:
        pressure_axis.set_title(f"correction {correction} of {count} in time{timing}")
    rate_axis.legend(handles=[Patch(color=PHASES[p][1], label=PHASES[p][0])
                              for p in sorted(shown_phases)],
                     loc="lower center", ncol=len(shown_phases), fontsize=9)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("result", help="HDF5 result file of `coldgas simulate`")
    parser.add_argument("-o", "--output", help="image file (.png, .pdf, .svg); "
                        "default: RESULT_pressure.png beside the result file")
    parser.add_argument("--correction", type=int, help="the correction shown in time "
                        "(1 = the first; default: the last)")
    parser.add_argument("--log", action="store_true", help="logarithmic pressure axis")
    parser.add_argument("--no-timeseries", action="store_true",
                        help="draw the pressure decay only (for a file without /timeseries)")
    parser.add_argument("--days", action="store_true",
                        help="the pressure decay against days from the start of life "
                             "(default: against the correction number)")
    parser.add_argument("--difference", choices=["auto", "percent", "bar"], default="auto",
                        help="the replay-minus-closed-form panel in per cent of the closed form "
                             "or in bar (auto: per cent for the report's physics, bar when "
                             "the replay's physics departs from it)")
    parser.add_argument("--describe", action="store_true",
                        help="print what the figure shows (labels, legend, texts) before its path")
    args = parser.parse_args(argv)
    if args.no_timeseries and args.correction is not None:
        parser.error("--correction draws one correction from /timeseries: drop --no-timeseries")
    output = args.output or str(pathlib.Path(args.result).with_suffix("")) + "_pressure.png"
    return run("plot_pressure_decay", lambda: plot(args, output))


def plot(args, output):
    with open_result(args.result) as result:
        with_series = not args.no_timeseries
        if with_series and "timeseries" not in result:
            raise InputError(f"no /timeseries in {args.result}: run the simulation with "
                             "--set simulation.output=full (or plot with --no-timeseries)")
        check_output(output)
        figure = plt.figure(figsize=FIGURE_SIZE_IN if with_series else FIGURE_SIZE_DECAY_IN,
                            dpi=DPI, layout="constrained")
        figure.suptitle(scenario_title(result, args.result), fontsize=13)
        left, right = (figure.subfigures(1, 2, width_ratios=[1.0, 1.0]) if with_series
                       else (figure, None))
        decay_axes = left.subplots(2, 1, sharex=True, height_ratios=[3.0, 1.0])
        plot_decay(result, *decay_axes, args.log, args.days, args.difference)
        if with_series:
            count = result["corrections"]["start_time_s"].shape[0]
            plot_correction(result, right.subplots(4, 1, sharex=True),
                            count if args.correction is None else args.correction)
        save_figure(figure, output, DPI)
    return (output, figure_description(figure)) if args.describe else output


if __name__ == "__main__":
    sys.exit(main())
