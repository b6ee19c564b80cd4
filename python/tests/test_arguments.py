"""Every argument of every function is checked as the command line checks it (issue 20 items 17-20):
paths of any kind the command line accepts (str, bytes, os.PathLike, non-UTF-8 names), set= values
the loader refuses with its own message, scalar or array tank states with the command line's
refusal of non-physical ones, the integer arguments' ranges from the one table both use
(app/arguments.hpp), and ^C between Monte Carlo runs."""
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import coldgas
from conftest import BINARY, DEFAULT, SOURCE_DIR, cli_error_message, cli_json

EXIT_BAD_INPUT = 2
MONTE_CARLO = str(SOURCE_DIR / "scenarios" / "montecarlo.toml")
HAQUE = str(SOURCE_DIR / "scenarios" / "validation" / "haque1992_I1.toml")
MEASURED = str(SOURCE_DIR / "tests" / "data" / "haque1992_I1_pressure.csv")
SHORT = {"simulation.corrections": 2}


# ------------------------------------------------------------------------------------------------
# Item 18: paths and set= values.

def non_utf8_copy(tmp_path, source, suffix):
    """A copy of `source` under a file name with the byte 0xFF (not UTF-8): its bytes path."""
    target = os.fsencode(tmp_path) + b"/\xff" + suffix
    shutil.copyfile(source, target)
    return target


def without_path(summary):
    summary = dict(summary)
    summary.pop("scenario")
    return summary


def test_a_scenario_path_may_be_bytes_or_path_like_and_any_file_name(tmp_path):
    expected = coldgas.size(DEFAULT)
    assert coldgas.size(os.fsencode(DEFAULT)) == expected
    assert coldgas.size(pathlib.Path(DEFAULT)) == expected
    raw = non_utf8_copy(tmp_path, DEFAULT, b".toml")
    as_str = os.fsdecode(raw)  # '\udcff' for the byte 0xFF (surrogateescape)
    for path in (raw, as_str, pathlib.Path(as_str)):
        got = coldgas.size(path)
        assert got["scenario"] == as_str
        assert without_path(got) == without_path(expected)
    # The command line reads the same file.
    out = subprocess.run([os.fsencode(BINARY), b"size", raw, b"-q"], capture_output=True, check=True).stdout
    assert b"case 8" in out


def test_the_command_lines_json_names_any_file(tmp_path):
    # JSON is UTF-8: a name's byte 0xFF is written as U+FFFD (it failed the command, exit 1, after
    # its work: nlohmann::json's type_error 316).
    raw = non_utf8_copy(tmp_path, DEFAULT, b".toml")
    for command in ([b"size", raw, b"--json"], [b"simulate", raw, b"--json", b"--set", b"simulation.corrections=2",
                                                 b"-o", raw + b".h5"]):
        done = subprocess.run([os.fsencode(BINARY), *command, b"-q"], capture_output=True)
        assert done.returncode == 0, done.stderr
        assert json.loads(done.stdout)["scenario"] == os.fsdecode(os.fsencode(tmp_path)) + "/\ufffd.toml"


def test_output_and_measured_paths_may_be_any_file_name(tmp_path):
    target = os.fsencode(tmp_path) + b"/\xfe.h5"
    coldgas.simulate(DEFAULT, set=SHORT, path=target)
    assert os.path.isfile(target)
    measured = non_utf8_copy(tmp_path, MEASURED, b".csv")
    calibrated = coldgas.blowdown(HAQUE, calibrate=measured, path=pathlib.Path(os.fsdecode(target) + "b"))
    assert calibrated["calibration"]["measured_file"] == os.fsdecode(measured)
    assert os.path.isfile(os.fsdecode(target) + "b")


def test_a_set_value_that_is_not_utf8_is_the_loaders_error():
    expected = cli_error_message("size", DEFAULT, "--set", "title=\udcff", expect=EXIT_BAD_INPUT)
    with pytest.raises(coldgas.ScenarioError) as raised:
        coldgas.size(DEFAULT, set={"title": "\udcff"})
    assert str(raised.value) == expected
    assert "not UTF-8" in expected


def test_a_set_key_that_is_not_utf8_is_the_loaders_error():
    expected = cli_error_message("size", DEFAULT, "--set", "\udcff=1", expect=EXIT_BAD_INPUT)
    with pytest.raises(coldgas.ScenarioError) as raised:
        coldgas.size(DEFAULT, set={"\udcff": 1})
    assert str(raised.value) == expected


@pytest.mark.parametrize("scenario", [42, None, 1.5, ["a.toml"]])
def test_a_scenario_that_is_no_path_is_a_scenario_error(scenario):
    with pytest.raises(coldgas.ScenarioError) as raised:
        coldgas.size(scenario)
    assert "scenario=" in str(raised.value)


def test_a_path_this_system_cannot_encode_is_a_scenario_error():
    with pytest.raises(coldgas.ScenarioError):
        coldgas.size("/tmp/\ud800.toml")  # a lone surrogate surrogateescape does not make


# ------------------------------------------------------------------------------------------------
# Item 19: jet_flow's tank states.

def test_jet_flow_takes_scalars_as_arrays_of_one():
    scalar = coldgas.jet_flow(DEFAULT, 150e5, 273.0)
    array = coldgas.jet_flow(DEFAULT, np.array([150e5]), np.array([273.0]))
    for name in ("thrust_N", "mass_flow_kg_per_s", "isp_s"):
        assert isinstance(scalar[name], float), name
        assert scalar[name] == array[name][0]
    assert scalar["thrust_N"] > 0
    broadcast = coldgas.jet_flow(DEFAULT, [150e5, 100e5], 273.0)  # a scalar with a sequence
    assert broadcast["thrust_N"][0] == scalar["thrust_N"]
    assert broadcast["thrust_N"].shape == (2,)


@pytest.mark.parametrize("pressure,temperature,named", [
    (math.nan, 273.0, "tank_pressure_Pa=nan"),
    (0.0, 273.0, "tank_pressure_Pa=0"),
    (-1e5, 273.0, "tank_pressure_Pa=-100000"),
    (150e5, math.inf, "tank_temperature_K=inf"),
    (150e5, -3.0, "tank_temperature_K=-3"),
    ([150e5, math.nan], [273.0, 273.0], "tank_pressure_Pa[1]=nan"),
])
def test_jet_flow_refuses_a_state_that_is_not_physical(pressure, temperature, named):
    # The command line's refusal of such a state (coldgas properties): "expected a number > 0".
    cli = cli_error_message("properties", "nitrogen", "--pressure-Pa", "0", "--temperature-K", "273",
                            expect=EXIT_BAD_INPUT)
    assert cli.endswith(": expected a number > 0"), cli
    with pytest.raises(coldgas.ScenarioError) as raised:
        coldgas.jet_flow(DEFAULT, pressure, temperature)
    assert str(raised.value) == f"jet_flow: {named}: expected a number > 0"


def test_jet_flow_states_of_different_lengths_are_a_scenario_error():
    with pytest.raises(coldgas.ScenarioError):
        coldgas.jet_flow(DEFAULT, [1e6, 2e6], [273.0, 273.0, 273.0])


# ------------------------------------------------------------------------------------------------
# Item 20: the integer arguments, the same ranges as the command line.

BAD_INTEGERS = [
    # (function call, keyword and value as the message shows it, the command line refusing the same)
    (lambda: coldgas.montecarlo(MONTE_CARLO, 2, threads=-5, set=SHORT), "threads=-5",
     ("montecarlo", MONTE_CARLO, "--runs", "2", "--threads", "-5")),
    (lambda: coldgas.montecarlo(MONTE_CARLO, 2, threads=4097, set=SHORT), "threads=4097",
     ("montecarlo", MONTE_CARLO, "--runs", "2", "--threads", "4097")),
    (lambda: coldgas.montecarlo(MONTE_CARLO, 2, seed=-1, set=SHORT), "seed=-1",
     ("montecarlo", MONTE_CARLO, "--runs", "2", "--seed", "-1")),
    (lambda: coldgas.montecarlo(MONTE_CARLO, 2, seed=2**64, set=SHORT), f"seed={2**64}", None),
    (lambda: coldgas.montecarlo(MONTE_CARLO, 0, set=SHORT), "runs=0", ("montecarlo", MONTE_CARLO, "--runs", "0")),
    (lambda: coldgas.montecarlo(MONTE_CARLO, 10**8 + 1, set=SHORT), f"runs={10**8 + 1}",
     ("montecarlo", MONTE_CARLO, "--runs", str(10**8 + 1))),
    (lambda: coldgas.montecarlo(MONTE_CARLO, 2.5, set=SHORT), "runs=2.5", ("montecarlo", MONTE_CARLO, "--runs", "2.5")),
    (lambda: coldgas.montecarlo(MONTE_CARLO, True, set=SHORT), "runs=True", None),
    (lambda: coldgas.montecarlo(MONTE_CARLO, "3", set=SHORT), "runs='3'", None),
    (lambda: coldgas.sweep(DEFAULT, "design.thrust_N=0.5:1:2", threads=-1), "threads=-1",
     ("sweep", DEFAULT, "--vary", "design.thrust_N=0.5:1:2", "--threads", "-1")),
]


@pytest.mark.parametrize("call,named,cli", BAD_INTEGERS)
def test_an_integer_argument_out_of_its_range_is_a_scenario_error(call, named, cli):
    with pytest.raises(coldgas.ScenarioError) as raised:
        call()
    assert str(raised.value).startswith(named + ": expected an integer in ["), str(raised.value)
    if cli is not None:
        assert subprocess.run([BINARY, *cli, "-q", "--no-progress"], capture_output=True).returncode == EXIT_BAD_INPUT


def test_the_ranges_are_the_command_lines():
    # The edges: accepted by both (threads 0 and 4096, seed 0 and 2^64 - 1).
    for threads in (0, 4096):
        coldgas.montecarlo(MONTE_CARLO, 1, threads=threads, set=SHORT)
    for seed in (0, 2**64 - 1):
        got = coldgas.montecarlo(MONTE_CARLO, 1, seed=seed, set=SHORT)
        assert got["seed"] == seed
        cli = cli_json("montecarlo", MONTE_CARLO, "--runs", "1", "--seed", str(seed), "--no-progress",
                       "--set", "simulation.corrections=2")
        assert cli["seed"] == seed
    assert coldgas.montecarlo(MONTE_CARLO, np.int64(1), set=SHORT)["runs"] == 1  # numpy integers are integers


@pytest.mark.parametrize("vary", [[1], [b"design.thrust_N=0.5:1:2"], 3.0])
def test_sweep_vary_takes_text_only(vary):
    with pytest.raises(coldgas.ScenarioError) as raised:
        coldgas.sweep(DEFAULT, vary)
    assert "vary=" in str(raised.value)


@pytest.mark.parametrize("gas", ["\udcff", 3, b"nitrogen"])
def test_properties_gas_is_text_or_a_scenario_error(gas):
    with pytest.raises(coldgas.ScenarioError) as raised:
        coldgas.properties(gas, 1e5, 300.0)
    assert "gas" in str(raised.value)


# ------------------------------------------------------------------------------------------------
# Item 17: ^C during a Monte Carlo.

INTERRUPTED = textwrap.dedent("""
    import os, signal, sys, threading, time
    import coldgas
    for attempt in range(2):  # the second ^C works as the first
        start = time.monotonic()
        threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        try:
            coldgas.montecarlo(sys.argv[1], 100000, set={"simulation.corrections": 20}, threads=2)
            print("finished", time.monotonic() - start, flush=True)
        except KeyboardInterrupt:
            print("interrupted", time.monotonic() - start, flush=True)
""")


def test_keyboard_interrupt_stops_a_montecarlo_between_runs():
    # 10^5 runs of 20 corrections take ~15 s on two threads; ^C at 0.5 s must end the call within
    # 3 s (a run takes ~0.3 ms, the signals are checked every 50 ms), raising KeyboardInterrupt,
    # and a second call is interrupted the same way.
    done = subprocess.run([sys.executable, "-c", INTERRUPTED, MONTE_CARLO], capture_output=True, text=True,
                          timeout=120, env=dict(os.environ))
    lines = done.stdout.split()
    assert lines[0::2] == ["interrupted", "interrupted"], done.stdout + done.stderr
    for elapsed in lines[1::2]:
        assert float(elapsed) < 3.5, done.stdout
