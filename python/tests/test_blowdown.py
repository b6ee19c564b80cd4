"""coldgas.blowdown: the dict is `coldgas blowdown --json` of the same scenario, plus 'timeseries',
numpy arrays equal to the /timeseries/ datasets of the blowdown file (docs/results-format.md,
"The blowdown file"); calibrate= fits the discharge coefficient as --calibrate does; a mission
scenario raises coldgas.ScenarioError with the command line's message."""
import h5py
import numpy as np
import pytest

import coldgas
from conftest import DEFAULT, SOURCE_DIR, cli_error_message, cli_json

HAQUE = str(SOURCE_DIR / "scenarios" / "validation" / "haque1992_I1.toml")
MEASURED = str(SOURCE_DIR / "tests" / "data" / "haque1992_I1_pressure.csv")
EXIT_BAD_INPUT = 2


def without(summary, *keys):
    return {k: v for k, v in summary.items() if k not in keys}


def test_blowdown_equals_the_command_line_and_its_file(tmp_path):
    path = tmp_path / "haque.h5"
    got = coldgas.blowdown(HAQUE, path=path)
    # Exact equality: the same functions run and describe both (app/blowdown_run.hpp).
    expected = cli_json("blowdown", HAQUE)
    assert without(got, "timeseries", "output") == without(expected, "output")
    assert got["output"] == str(path)
    series = got["timeseries"]
    assert len(series["time_s"]) == got["samples"]
    with h5py.File(path) as result:
        for name, values in series.items():
            assert np.array_equal(result["timeseries"][name][:], values), name
    # The vessel starts where the experiment did (150 bar, 288 K: scenarios/validation/).
    assert series["pressure_Pa"][0] == pytest.approx(150e5, rel=1e-12)
    assert series["gas_temperature_K"][0] == pytest.approx(288.0, rel=1e-12)


def test_calibrate_fits_the_discharge_coefficient_as_the_command_line_does():
    got = coldgas.blowdown(HAQUE, calibrate=MEASURED)
    expected = cli_json("blowdown", HAQUE, "--calibrate", MEASURED)
    assert without(got, "timeseries") == expected
    # The calibrated C_d of the README's validation table (0.717027, to its 6 digits).
    assert got["calibration"]["discharge_coefficient"] == pytest.approx(0.717027, abs=5e-7)


def test_set_changes_the_run_and_a_mission_file_is_refused():
    got = coldgas.blowdown(HAQUE, set={"blowdown.discharge_coefficient": 0.8})
    assert got["discharge_coefficient"] == 0.8
    message = cli_error_message("blowdown", DEFAULT, expect=EXIT_BAD_INPUT)
    with pytest.raises(coldgas.ScenarioError) as raised:
        coldgas.blowdown(DEFAULT)
    assert str(raised.value) == message
