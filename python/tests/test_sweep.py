"""coldgas.sweep: the dict is `coldgas sweep --json` (but wall time and thread count) plus the grid
as arrays, which agree with coldgas.size at every point."""
import numpy as np

import coldgas
from conftest import DEFAULT, cli_json


def test_sweep_equals_the_command_line():
    vary = ["design.thrust_N=0.4:2.0:9", "design.stagnation_pressure_Pa=2e5:8e5:5"]
    result = coldgas.sweep(DEFAULT, vary, threads=2)
    expected = cli_json("sweep", DEFAULT, "--vary", vary[0], "--vary", vary[1], "--threads", "2", "--no-progress")
    grid = result.pop("grid")
    for summary in (result, expected):
        del summary["wall_time_s"]
    assert result == expected
    assert len(grid["thrust_N"]) == 45
    # Row-major, the last axis fastest; each point as coldgas.size gives it (NaN where unsolved).
    i = 7 * 5 + 3
    point = coldgas.size(DEFAULT, set={"design.thrust_N": float(grid["thrust_N"][i]),
                                       "design.stagnation_pressure_Pa": float(grid["stagnation_pressure_Pa"][i])})
    assert grid["total_cost"][i] == point["total_cost"]
    assert grid["solved"].sum() == result["solved"]
    assert np.isnan(grid["total_cost"][~grid["solved"]]).all()


def test_sweep_set_and_threads_do_not_change_the_points():
    one = coldgas.sweep(DEFAULT, "design.thrust_N=0.6:1.2:7", set={"design.residual_fraction": 0.04}, threads=1)
    two = coldgas.sweep(DEFAULT, "design.thrust_N=0.6:1.2:7", set={"design.residual_fraction": 0.04}, threads=2)
    np.testing.assert_array_equal(one["grid"]["total_cost"], two["grid"]["total_cost"])
