"""coldgas export gmat|basilisk: each exported polynomial evaluated exactly as the receiving tool
does (the formula from its documentation, written here), against coldgas's own thrust and Isp
over the fitted range. The worst relative error is printed and must not exceed the figure the
file states (times 1 + 1e-6, plus 1e-12 for fits exact to rounding: the stated figure is the
maximum over the fit's own points, the test evaluates elsewhere in the same range)."""
import json
import re

import numpy as np
import pytest

import coldgas
from conftest import DEFAULT, SOURCE_DIR, run_cli

CASE05 = str(SOURCE_DIR / "scenarios" / "inpe3638" / "case05.toml")


def within_stated(worst, stated):
    return worst <= stated * (1 + 1e-6) + 1e-12


def gmat_polynomial(c, p_kPa, t, t_ref):
    """GMAT ChemicalThruster (Reference Guide, "ChemicalThruster"), coefficients c[1]..c[16]:
    (c1 + c2 P + c3 P^2 + c4 P^c5 + c6 P^c7 + c8 P^c9 + c10 c11^(c12 P)) (T/T_ref)^(1 + c13 + c14 P),
    P the tank pressure in kPa, T and T_ref the tank's Temperature and RefTemperature in degrees C."""
    with np.errstate(divide="ignore", invalid="ignore"):
        base = (c[1] + c[2] * p_kPa + c[3] * p_kPa ** 2 + c[4] * p_kPa ** c[5] + c[6] * p_kPa ** c[7]
                + c[8] * p_kPa ** c[9] + c[10] * c[11] ** (c[12] * p_kPa))
    return base * (t / t_ref) ** (1 + c[13] + c[14] * p_kPa)


def read_gmat(text):
    values = dict(re.findall(r"^ColdGas\w+\.(\w+) = ([^;]+);", text, re.M))
    c = {i: float(values[f"C{i}"]) for i in range(1, 17)}
    k = {i: float(values[f"K{i}"]) for i in range(1, 17)}
    low, high = map(float, re.search(r"tank pressures P from (\S+) to (\S+) kPa", text).groups())
    stated_thrust, stated_isp = map(float, re.search(r"Worst relative residual: thrust (\S+), Isp (\S+)", text).groups())
    return values, c, k, (low, high), (stated_thrust, stated_isp)


@pytest.mark.parametrize("path", [DEFAULT, CASE05], ids=["default", "case05"])
@pytest.mark.parametrize("mass_flow", ["design", "stagnation"])
def test_gmat_polynomials_match_coldgas(tmp_path, path, mass_flow):
    out = tmp_path / "coldgas.script"
    run_cli("export", "gmat", path, "-o", str(out), "--set", f"simulation.mass_flow={mass_flow}")
    text = out.read_text()
    values, c, k, (low, high), (stated_thrust, stated_isp) = read_gmat(text)
    t, t_ref = float(values["Temperature"]), float(values["RefTemperature"])
    assert values["PressureModel"] == "PressureRegulated"
    # coldgas's own laws at 1001 tank pressures over the fitted range, at the tank's temperature T_i.
    p_kPa = np.linspace(low, high, 1001)
    t_K = np.full_like(p_kPa, t + 273.15)
    own = coldgas.jet_flow(path, p_kPa * 1e3 * (1 - 1e-15), t_K, set={"simulation.mass_flow": mass_flow})
    thrust = gmat_polynomial(c, p_kPa, t, t_ref)
    isp = gmat_polynomial(k, p_kPa, t, t_ref)
    worst_thrust = np.max(np.abs(thrust / own["thrust_N"] - 1))
    worst_isp = np.max(np.abs(isp / own["isp_s"] - 1))
    print(f"GMAT {path.rsplit('/', 1)[-1]} {mass_flow}: worst relative error thrust {worst_thrust:.3e} "
          f"(stated {stated_thrust:.3e}), Isp {worst_isp:.3e} (stated {stated_isp:.3e})")
    assert within_stated(worst_thrust, stated_thrust)
    assert within_stated(worst_isp, stated_isp)
    # At p_f (the regulated tank's Pressure) the thrust is the design thrust F_e.
    design = coldgas.size(path)
    f_at_pf = gmat_polynomial(c, np.array(float(values["Pressure"])), t, t_ref)
    assert abs(f_at_pf / design["design"]["thrust_N"] - 1) <= max(stated_thrust * (1 + 1e-6), 1e-12)


def test_gmat_thrust_matches_the_replay(tmp_path):
    # The replay's own thrust at its jet steps below p_f, independent of the export's code.
    out = tmp_path / "coldgas.script"
    run_cli("export", "gmat", DEFAULT, "-o", str(out))
    values, c, _, (low, high), (stated_thrust, _) = read_gmat(out.read_text())
    run = coldgas.simulate(DEFAULT, set={"simulation.corrections": 3 * exported_corrections(DEFAULT)}, output="full")
    ts = run["timeseries"]
    p_kPa = ts["tank_pressure_Pa"] / 1e3
    jet = (ts["phase"] == 1) | (ts["phase"] == 3)
    chosen = jet & (p_kPa >= low) & (p_kPa < high * (1 - 1e-12)) & (ts["thrust_N"] > 0)
    assert chosen.sum() > 20
    t, t_ref = float(values["Temperature"]), float(values["RefTemperature"])
    worst = np.max(np.abs(gmat_polynomial(c, p_kPa[chosen], t, t_ref) / ts["thrust_N"][chosen] - 1))
    print(f"GMAT thrust against {chosen.sum()} replay steps: worst relative error {worst:.3e} (stated {stated_thrust:.3e})")
    assert within_stated(worst, stated_thrust)


def basilisk_polynomial(coefficients, mass_kg):
    """Basilisk thrusterDynamicEffector: THRSimConfig.thrBlowDownCoeff / ispBlowDownCoeff in
    descending powers of the remaining propellant mass, evaluated as value = value * m + c."""
    value = np.zeros_like(mass_kg)
    for c in coefficients:
        value = value * mass_kg + c
    return value


def test_basilisk_polynomials_match_the_replay(tmp_path):
    out = tmp_path / "thruster.json"
    run_cli("export", "basilisk", DEFAULT, "-o", str(out))
    exported = json.loads(out.read_text())
    thruster, fit = exported["thruster"], exported["fit"]
    design = coldgas.size(DEFAULT)
    assert thruster["MaxThrust"] == design["design"]["thrust_N"]
    # coldgas's replay: every jet step below p_f with at least 10 % of F_e, as the export fitted.
    corrections = 3 * exported_corrections(DEFAULT)
    run = coldgas.simulate(DEFAULT, set={"simulation.corrections": corrections}, output="full")
    ts = run["timeseries"]
    jet = (ts["phase"] == 1) | (ts["phase"] == 3)
    chosen = (jet & (ts["tank_pressure_Pa"] < design["final_pressure_Pa"])
              & (ts["thrust_N"] >= 0.1 * thruster["MaxThrust"]))
    assert chosen.sum() == fit["samples"]
    m = ts["tank_gas_mass_kg"][chosen]
    own = coldgas.jet_flow(DEFAULT, ts["tank_pressure_Pa"][chosen], ts["tank_temperature_K"][chosen])
    np.testing.assert_allclose(own["thrust_N"], ts["thrust_N"][chosen], rtol=1e-12)  # the replay's law
    worst_thrust = np.max(np.abs(basilisk_polynomial(thruster["thrBlowDownCoeff"], m) / ts["thrust_N"][chosen] - 1))
    worst_isp = np.max(np.abs(basilisk_polynomial(thruster["ispBlowDownCoeff"], m) / own["isp_s"] - 1))
    print(f"Basilisk default: {chosen.sum()} replay steps, mass {m.min():.5g}..{m.max():.5g} kg; worst relative error "
          f"thrust {worst_thrust:.3e} (stated {fit['worst_relative_error_thrust']:.3e}), "
          f"Isp {worst_isp:.3e} (stated {fit['worst_relative_error_isp']:.3e})")
    assert within_stated(worst_thrust, fit["worst_relative_error_thrust"])
    assert within_stated(worst_isp, fit["worst_relative_error_isp"])
    assert fit["mass_min_kg"] == m.min() and fit["mass_max_kg"] == m.max()


def exported_corrections(path):
    text = open(path).read()
    return int(re.search(r"^corrections\s*=\s*(\d+)", text, re.M).group(1))


def test_basilisk_couples_turn_about_z(tmp_path):
    out = tmp_path / "thruster.json"
    run_cli("export", "basilisk", DEFAULT, "-o", str(out))
    exported = json.loads(out.read_text())
    thrusters = exported["thrusters"]
    assert len(thrusters) == exported["design"]["thruster_count"]
    for jet, sign in (("+", 1), ("-", -1)):
        torque = sum(np.cross(t["thrLoc_B"], t["thrDir_B"]) for t in thrusters if t["jet"] == jet)
        force = sum(np.array(t["thrDir_B"]) for t in thrusters if t["jet"] == jet)
        np.testing.assert_allclose(torque, [0, 0, sign * exported["design"]["arm_m"] * len(thrusters) / 2])
        np.testing.assert_allclose(force, [0, 0, 0])  # a couple: no net force


def test_export_to_standard_output_and_bad_target():
    out, _ = run_cli("export", "gmat", DEFAULT)
    assert "Create ChemicalThruster" in out
    run_cli("export", "stk", DEFAULT, expect=2)
