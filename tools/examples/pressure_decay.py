#!/usr/bin/python3
"""Size the default scenario, replay its mission and plot the tank pressure decay, with the
coldgas Python module (README "Python"). Run from the checkout after a build:

    PYTHONPATH=build/python /usr/bin/python3 tools/examples/pressure_decay.py [-o pressure.png]
"""
import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt

import coldgas

SCENARIO = pathlib.Path(__file__).resolve().parents[2] / "scenarios" / "default.toml"

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("-o", "--output", default="pressure_decay.png", help="the plot (PNG)")
args = parser.parse_args()

design = coldgas.size(SCENARIO)
print(f"p_i = {design['initial_pressure_Pa'] / 1e5:.2f} bar, m_i = {design['initial_gas_mass_kg']:.4f} kg, "
      f"total cost {design['total_cost']:.2f}")

run = coldgas.simulate(SCENARIO)  # no file written: the tables come back as numpy arrays
corrections, closed_form = run["corrections"], run["closed_form"]
print(f"{run['corrections_simulated']} corrections replayed, {run['corrections_supported']} supported, "
      f"end-of-life pressure {run['end_of_life']['simulated']['pressure_Pa'] / 1e5:.3f} bar")

fig, ax = plt.subplots(figsize=(7, 4))
ax.plot(corrections["index"], corrections["end_pressure_Pa"] / 1e5, label="replay (end of each correction)")
ax.plot(closed_form["index"], closed_form["end_pressure_Pa"] / 1e5, "--", label="closed form, eq. 2.36-2.39")
ax.axhline(design["final_pressure_Pa"] / 1e5, color="grey", lw=0.8, label="p_f, regulator dropout")
ax.set_xlabel("correction n")
ax.set_ylabel("tank pressure [bar]")
ax.set_title("coldgas: tank pressure decay, scenarios/default.toml")
ax.legend()
fig.tight_layout()
fig.savefig(args.output, dpi=120)
print(f"wrote {args.output}")
