"""coldgas.simulate: the dict holds `coldgas simulate --json` (but the wall time) for every
scenario of the repository; its arrays equal the HDF5 datasets of `simulate -o`; no file unless
path= is given; the GIL is released during the replay."""
import os
import pathlib
import threading
import time

import h5py
import numpy as np
import pytest

import coldgas
from conftest import DEFAULT, REPLAYABLE, cli_json, run_cli

TABLES = ("corrections", "closed_form", "event_table", "timeseries")


def summary(result):
    """The simulate JSON part of a result: without the arrays and the wall time, which differs run to run."""
    return {k: v for k, v in result.items() if k not in TABLES and k != "wall_time_s"}


@pytest.mark.parametrize("path", REPLAYABLE, ids=lambda p: pathlib.Path(p).name)
def test_simulate_equals_the_command_line(path):
    result = coldgas.simulate(path)
    expected = cli_json("simulate", path)
    assert result["wall_time_s"] > 0
    del expected["wall_time_s"]
    assert summary(result) == expected  # exact: same replay, same doubles
    assert len(result["corrections"]["index"]) == result["corrections_simulated"]


def test_set_equals_dash_dash_set():
    overrides = {"simulation.mass_flow": "stagnation", "simulation.corrections": 50,
                 "simulation.continue_until_depleted": False}
    expected = cli_json("simulate", DEFAULT, "--set", "simulation.mass_flow=stagnation",
                        "--set", "simulation.corrections=50", "--set", "simulation.continue_until_depleted=false")
    del expected["wall_time_s"]
    assert summary(coldgas.simulate(DEFAULT, set=overrides)) == expected
    assert expected["mass_flow"] == "stagnation"


def assert_tables_equal_file(result, path, groups):
    with h5py.File(path, "r") as f:
        for group in groups:
            table = result["event_table" if group == "events" else group]
            assert sorted(table) == sorted(f[group].keys()), group
            for name, array in table.items():
                stored = f[group][name][()]
                assert array.dtype == stored.dtype, (group, name)
                # Exact: both are the same doubles from the same field table (NaN where undefined).
                np.testing.assert_array_equal(array, stored, err_msg=f"{group}/{name}")


def test_arrays_equal_the_hdf5_datasets_of_the_command_line(tmp_path):
    overrides = ["--set", "simulation.corrections=30", "--set", "simulation.output=full"]
    cli_file = tmp_path / "cli.h5"
    run_cli("simulate", DEFAULT, "-o", str(cli_file), *overrides)
    result = coldgas.simulate(DEFAULT, set={"simulation.corrections": 30}, output="full")
    assert_tables_equal_file(result, cli_file, ("corrections", "closed_form", "timeseries", "events"))
    assert len(result["timeseries"]["time_s"]) > 30


def test_the_whole_mission_past_dropout_equals_the_file(tmp_path):
    # Past the end of life: the regulator dropout and exhaustion events appear in the tables too.
    overrides = {"simulation.continue_until_depleted": True}
    cli_file = tmp_path / "cli.h5"
    run_cli("simulate", DEFAULT, "-o", str(cli_file), "--set", "simulation.continue_until_depleted=true")
    result = coldgas.simulate(DEFAULT, set=overrides)
    assert result["regulator_dropout_time_s"] is not None
    assert len(result["event_table"]["time_s"]) >= 1
    assert "timeseries" not in result
    assert_tables_equal_file(result, cli_file, ("corrections", "closed_form", "events"))


def test_no_file_is_written_unless_path_is_given(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    coldgas.simulate(DEFAULT, set={"simulation.corrections": 5}, output="full")
    assert os.listdir(tmp_path) == []
    path = tmp_path / "run.h5"
    result = coldgas.simulate(DEFAULT, set={"simulation.corrections": 5}, path=path)
    assert os.listdir(tmp_path) == ["run.h5"]
    assert result["output"] == str(path)
    with h5py.File(path, "r") as f:
        assert len(f["corrections"]["index"]) == 5


def test_the_gil_is_released_during_the_replay():
    # A replay of 100 N_c corrections takes a few hundred ms. While it runs on a worker thread, the
    # main thread keeps running Python: the longest pause between two of its iterations stays far
    # below the replay's duration. Were the GIL held, one pause would last the whole replay.
    # Bound: half the replay (switch interval 5 ms; a loaded 2-core machine may pause us for tens of ms).
    overrides = {"simulation.corrections": 100000}
    start = time.perf_counter()
    coldgas.simulate(DEFAULT, set=overrides)
    alone_s = time.perf_counter() - start
    worker = threading.Thread(target=coldgas.simulate, args=(DEFAULT,), kwargs={"set": overrides})
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())
    worker.join()
    longest_pause_s = max(np.diff(ticks)) if len(ticks) > 1 else alone_s
    print(f"replay alone {alone_s * 1e3:.1f} ms, longest pause of the main thread {longest_pause_s * 1e3:.1f} ms")
    assert alone_s > 0.05, "the replay is too short to tell"
    assert longest_pause_s < 0.5 * alone_s


def test_three_axis_arrays_equal_the_hdf5_datasets(tmp_path):
    # simulation.attitude = "three_axis": /timeseries/quaternion (N x 4), body_rate_rad_per_s and
    # net_force_N (N x 3) beside the 1-D series, and the new /corrections/ columns.
    tensor = "[[9.7, 0, 0.3], [0, 8, 0], [0.3, 0, 11]]"
    cli_file = tmp_path / "cli.h5"
    run_cli("simulate", DEFAULT, "-o", str(cli_file), "--set", "simulation.corrections=10", "--set",
            "simulation.output=full", "--set", "simulation.attitude=three_axis", "--set",
            f"satellite.inertia_tensor_kgm2={tensor}")
    result = coldgas.simulate(DEFAULT, set={"simulation.corrections": 10, "simulation.attitude": "three_axis",
                                            "satellite.inertia_tensor_kgm2": tensor}, output="full")
    assert_tables_equal_file(result, cli_file, ("corrections", "timeseries"))
    rows = len(result["timeseries"]["time_s"])
    assert result["timeseries"]["quaternion"].shape == (rows, 4)
    assert result["timeseries"]["body_rate_rad_per_s"].shape == (rows, 3)
    assert np.all(result["corrections"]["cross_axis_error_deg"] > 0)  # I_xz tips the axis


# Issue 26 item 1: Python flies the as-built system ([as_built] in set= and in the file) as the
# command line does, through the one pipeline (app/simulate_run.hpp). Before, Python replayed
# the design itself: 1000 corrections supported with 90 % of the gas loaded, where the command line
# supports 897. Each variant: the JSON equal (bar the wall time) and every /corrections/ dataset
# of `simulate -o` equal, bit for bit (the same replay, the same doubles).
AS_BUILT = [
    {"as_built.initial_gas_mass_scale": 0.9},
    {"as_built.regulated_pressure_scale": 1.05, "mission.correction_angle_deg": 15.0},
    {"as_built.throat_diameter_scale": 1.02},
    {"as_built.firing_time_error_s": 0.005},
    {"as_built.initial_temperature_K": 283.0, "as_built.initial_gas_mass_scale": 0.97},
]


@pytest.mark.parametrize("overrides", AS_BUILT, ids=lambda o: ",".join(k.split(".")[1] for k in o))
def test_as_built_set_equals_the_command_line(overrides, tmp_path):
    sets = [arg for key, value in overrides.items() for arg in ("--set", f"{key}={value}")]
    cli_file = tmp_path / "cli.h5"
    expected = cli_json("simulate", DEFAULT, "-o", str(cli_file), *sets)
    result = coldgas.simulate(DEFAULT, set=overrides)
    del expected["wall_time_s"]
    expected["output"] = None
    assert summary(result) == expected
    assert_tables_equal_file(result, cli_file, ("corrections",))
    if overrides.get("as_built.initial_gas_mass_scale") == 0.9:
        assert result["corrections_supported"] == 897  # the number


def test_a_file_with_as_built_equals_the_command_line(tmp_path):
    text = pathlib.Path(DEFAULT).read_text() + "\n[as_built]\ninitial_gas_mass_scale = 0.95\nfiring_time_error_s = 0.002\n"
    path = tmp_path / "as_built.toml"
    path.write_text(text)
    cli_file = tmp_path / "cli.h5"
    expected = cli_json("simulate", str(path), "-o", str(cli_file))
    del expected["wall_time_s"]
    expected["output"] = None
    result = coldgas.simulate(path)
    assert summary(result) == expected
    assert_tables_equal_file(result, cli_file, ("corrections",))
    assert result["corrections_supported"] < 1000
    # The same scenario given as TOML text: the same replay (only the scenario's name differs).
    from_text = coldgas.simulate(text)
    assert from_text["corrections_supported"] == result["corrections_supported"]
    np.testing.assert_array_equal(from_text["corrections"]["end_pressure_Pa"], result["corrections"]["end_pressure_Pa"])


def test_valve_ramps_and_a_leak_equal_the_command_line_and_the_file(tmp_path):
    """Issue 22: with ramps and a leak the dict is `simulate --json` (leaked_gas_kg included), and
    its corrections' leaked_gas_kg is the file's /corrections/leaked_gas_kg (io/result_file.cpp
    writes it; read here by h5py), summing to the end of life's leaked_gas_kg."""
    sets = {"thrusters.valve_opening_time_s": 0.003, "thrusters.valve_closing_time_s": 0.005,
            "tank.leak_rate_scc_per_s": 1e-3, "simulation.corrections": 40}
    args = [x for k, v in sets.items() for x in ("--set", f"{k}={v}")]
    expected = cli_json("simulate", DEFAULT, *args)
    del expected["wall_time_s"]
    result = coldgas.simulate(DEFAULT, set=sets)
    assert summary(result) == expected
    assert result["leaked_gas_kg"] > 0
    target = tmp_path / "run.h5"
    run_cli("simulate", DEFAULT, *args, "-o", str(target))
    with h5py.File(target, "r") as f:
        leaked = f["corrections/leaked_gas_kg"][:]
    assert np.array_equal(leaked, result["corrections"]["leaked_gas_kg"])
    # The rows' leak adds up to the end of life's (the replay's ledger; 1e-12 of it: the sum's rounding).
    assert abs(leaked.sum() - result["leaked_gas_kg"]) <= 1e-12 * result["leaked_gas_kg"]


def test_the_conducting_wall_equals_the_command_line_and_the_file(tmp_path):
    """Issue 23: with tank.wall_model = "conduction" the dict is `simulate --json`, and its
    corrections' and timeseries' wall surfaces are the file's /corrections/ and /timeseries/
    datasets (io/result_file.cpp writes them; read here by h5py); the mean lies between them."""
    sets = {"tank.heat_transfer": "wall", "tank.wall_model": "conduction", "simulation.corrections": 3}
    args = [x for k, v in sets.items() for x in ("--set", f"{k}={v}")] + ["--set", "simulation.output=full"]
    expected = cli_json("simulate", DEFAULT, *args)
    del expected["wall_time_s"]
    result = coldgas.simulate(DEFAULT, set=sets, output="full")
    assert summary(result) == expected
    target = tmp_path / "run.h5"
    run_cli("simulate", DEFAULT, *args, "-o", str(target))
    with h5py.File(target, "r") as f:
        for name in ("start_wall_inner_temperature_K", "end_wall_inner_temperature_K",
                     "start_wall_outer_temperature_K", "end_wall_outer_temperature_K"):
            assert np.array_equal(f["corrections/" + name][:], result["corrections"][name]), name
        for name in ("wall_inner_temperature_K", "wall_outer_temperature_K"):
            assert np.array_equal(f["timeseries/" + name][:], result["timeseries"][name]), name
    c = result["corrections"]
    assert np.all(c["end_wall_inner_temperature_K"] <= c["end_wall_temperature_K"])
    assert np.all(c["end_wall_temperature_K"] <= c["end_wall_outer_temperature_K"])


def test_a_timeline_of_slews_flies_as_the_command_line():
    # scenarios/examples/timeline_slews.toml goes through the same app/simulate_run pipeline:
    # the dict is `coldgas simulate --json` (its `budget` included), one corrections row per slew.
    example = str(pathlib.Path(DEFAULT).parent / "examples" / "timeline_slews.toml")
    result = coldgas.simulate(example)
    expected = cli_json("simulate", example)
    del expected["wall_time_s"]
    assert summary(result) == expected
    assert [line["kind"] for line in result["budget"]] == ["slew", "slew"]
    slews = sum(line["count"] for line in result["budget"])
    assert len(result["corrections"]["index"]) == slews == result["corrections_simulated"]
    for line in result["budget"]:
        assert line["pulses"] == 2 * line["count"]
        # simulation.mass_flow = "design": eq. 4.50's gas to the rounding of the rows' tank masses
        assert line["replay_gas_kg"] == pytest.approx(line["closed_form_gas_kg"], rel=1e-12)
    assert "hold" not in result and "detumble" not in result
