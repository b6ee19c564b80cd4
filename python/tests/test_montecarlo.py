"""coldgas.montecarlo against `coldgas montecarlo --json` and its /runs/ file."""
import h5py
import numpy as np

import coldgas
from conftest import SOURCE_DIR, cli_json

MONTE_CARLO = str(SOURCE_DIR / "scenarios" / "montecarlo.toml")
# 20 runs of 20 corrections each: the property (the same numbers as the command line, for any
# thread count) does not depend on the mission's length, and the sanitizer-free test stays fast.
SET = {"simulation.corrections": 20}


def test_montecarlo_equals_the_command_line_and_its_file(tmp_path):
    result = coldgas.montecarlo(MONTE_CARLO, runs=20, seed=7, set=SET, threads=2)
    path = tmp_path / "mc.h5"
    expected = cli_json("montecarlo", MONTE_CARLO, "--runs", "20", "--seed", "7", "--threads", "2", "--no-progress",
                        "--set", "simulation.corrections=20", "-o", str(path))
    runs = result.pop("run_table")
    for summary in (result, expected):
        for key in ("wall_time_s", "output_file"):
            summary.pop(key, None)
    assert result == expected
    with h5py.File(path, "r") as file:
        for name, values in runs.items():
            np.testing.assert_array_equal(values, file["runs"][name][()].astype(float), err_msg=name)


def test_montecarlo_of_a_timeline_equals_the_command_line_and_its_file(tmp_path):
    # tests/data/timeline_one_axis.toml (four days in one axis): the same app/ SizeForReplay and
    # studies::RunRange as `coldgas montecarlo`, so the same numbers, the timeline's columns included.
    timeline = str(SOURCE_DIR / "tests" / "data" / "timeline_one_axis.toml")
    result = coldgas.montecarlo(timeline, runs=4, seed=5, threads=2)
    path = tmp_path / "mc.h5"
    expected = cli_json("montecarlo", timeline, "--runs", "4", "--seed", "5", "--threads", "2", "--no-progress",
                        "-o", str(path))
    runs = result.pop("run_table")
    for summary in (result, expected):
        for key in ("wall_time_s", "output_file"):
            summary.pop(key, None)
    assert result == expected
    assert result["timeline"]["failed_first"][2] == {"entry": 2, "kind": "hold", "runs": 0}
    with h5py.File(path, "r") as file:
        assert sorted(runs) == sorted(file["runs"])
        for name, values in runs.items():
            np.testing.assert_array_equal(values, file["runs"][name][()].astype(float), err_msg=name)


def test_montecarlo_runs_do_not_depend_on_threads():
    one = coldgas.montecarlo(MONTE_CARLO, runs=8, seed=3, set=SET, threads=1)["run_table"]
    two = coldgas.montecarlo(MONTE_CARLO, runs=8, seed=3, set=SET, threads=2)["run_table"]
    for name in one:
        np.testing.assert_array_equal(one[name], two[name], err_msg=name)


def test_montecarlo_bad_runs_is_a_scenario_error():
    try:
        coldgas.montecarlo(MONTE_CARLO, runs=0)
    except coldgas.ScenarioError as error:
        assert "runs=0: expected an integer in [1," in str(error)
    else:
        raise AssertionError("runs=0 was accepted")
