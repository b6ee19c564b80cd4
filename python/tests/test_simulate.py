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
from conftest import DEFAULT, SCENARIOS, cli_json, run_cli

TABLES = ("corrections", "closed_form", "event_table", "timeseries")


def summary(result):
    """The simulate JSON part of a result: without the arrays and the wall time, which differs run to run."""
    return {k: v for k, v in result.items() if k not in TABLES and k != "wall_time_s"}


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: pathlib.Path(p).name)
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
