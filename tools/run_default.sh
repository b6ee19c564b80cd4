#!/usr/bin/env bash
# The main job (README command 1, after tools/setup.sh): builds coldgas (Release, in build/) and
# runs it on scenarios/default.toml, the report's selected design (INPE-3638 Table 5.1 case 8):
#   out/default_size.txt       the sizing report (given data, global values, timings, stations, criteria)
#   out/default_size.json      the same as JSON (docs/results-format.md)
#   out/default.h5             the mission replay: 1000 corrections, with the time series
#   out/default_simulate.txt   the replay against the closed form of the report
#   out/default_pressure.png   tank pressure over the mission and one correction in time
#   out/default_report.html    the design report a reviewer reads: one self-contained HTML file
# Run it from anywhere; the files go to out/ in the checkout.
set -euo pipefail
cd "$(dirname "$0")/.."

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j2 --target coldgas
mkdir -p out

coldgas=build/tools/coldgas
scenario=scenarios/default.toml
"$coldgas" size "$scenario" | tee out/default_size.txt
"$coldgas" size "$scenario" --json >out/default_size.json
# The time series of every correction, so the plot can show one correction in time as well.
"$coldgas" simulate "$scenario" -o out/default.h5 --set simulation.output=full | tee out/default_simulate.txt
# Debian's python3, which has python3-matplotlib and python3-h5py: a python3 met earlier on PATH
# (pyenv, a virtual environment) may lack them.
python=/usr/bin/python3
[[ -x "$python" ]] || python=python3
"$python" tools/plot_pressure_decay.py out/default.h5 -o out/default_pressure.png
"$coldgas" report "$scenario" -o out/default_report.html

cat <<EOF

Done. The files of the default scenario are in $(pwd)/out:
  default_size.txt        sizing report           default_size.json   the same as JSON
  default.h5              mission replay (HDF5)   default_simulate.txt  replay vs closed form
  default_pressure.png    tank pressure over the mission, and the last correction in time
  default_report.html     the design report (open it in a browser; no network needed)
EOF
