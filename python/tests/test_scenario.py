"""hyflight.Scenario and hyflight.Flight.

Truth: the paper's Appendix A law (b) apogee 339.7 km (k_CD of cases/appendix_a.toml was fitted
to it to 1 m: val_paper_*); the command line's own output for the same case (regress_cli_*, when
the release binary target/release/hyflight exists); identities of the flight record (apogee is
the highest altitude, burn-out mass = lift-off mass - propellant).
"""

import json
import math
import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

import hyflight

REPO = Path(__file__).resolve().parents[2]
APPENDIX_A = REPO / "cases" / "appendix_a.toml"
HYBRID = REPO / "cases" / "paper" / "m233_of1.9_controlled.toml"
CLI = REPO / "target" / "release" / "hyflight"


@pytest.fixture(scope="module")
def appendix_a():
    s = hyflight.Scenario.load(APPENDIX_A)
    return s, s.fly()


def test_val_paper_appendix_a_law_b_apogee(appendix_a):
    s, f = appendix_a
    assert s.name == "appendix_a_law_b" and s.engine == "constant_isp"
    assert f.summary["summary"]["apogee_m"] == pytest.approx(339.7e3, abs=1.0)


def test_trajectory_columns_are_the_csv_columns_and_consistent(appendix_a):
    _, f = appendix_a
    t = f.trajectory
    assert list(t)[:3] == ["time_s", "altitude_m", "velocity_m_s"]
    cols = list(t)
    # The text columns follow the flight's numbers; the planar columns come after them.
    assert cols[cols.index("control_branch") + 1] == "kind"
    assert cols[-3:] == ["downrange_m", "horizontal_velocity_m_s", "flight_path_angle_deg"]
    n = len(t["time_s"])
    assert all(len(v) == n for v in t.values())
    assert t["kind"][-1] == "apogee" and "burnout" in set(t["kind"])
    assert t["altitude_m"].max() == pytest.approx(f.summary["summary"]["apogee_m"], abs=1e-6)
    assert np.all(np.diff(t["time_s"]) >= 0)
    s = f.summary["summary"]
    assert t["mass_kg"][0] == pytest.approx(s["liftoff_mass_kg"])
    assert t["mass_kg"][-1] == pytest.approx(s["liftoff_mass_kg"] - s["propellant_used_kg"], rel=1e-9)
    # Constant Isp: impulse = Isp g0 m_p.
    assert s["total_impulse_n_s"] == pytest.approx(260.0 * 9.80665 * s["propellant_used_kg"], rel=1e-9)


def test_summary_is_summary_json(appendix_a):
    s, f = appendix_a
    j = f.summary
    for key in ["case", "engine", "law", "dt_s", "k_cd", "summary", "events", "metadata"]:
        assert key in j, key
    assert j["metadata"]["case_sha256"] == s.sha256
    assert j["metadata"]["case_file"].endswith("appendix_a.toml")
    json.dumps(j)  # plain JSON values


@pytest.mark.skipif(not CLI.exists(), reason="needs target/release/hyflight (cargo build --release -p hyflight)")
def test_regress_cli_same_flight_as_hyflight_simulate(appendix_a):
    _, f = appendix_a
    with tempfile.TemporaryDirectory() as d:
        subprocess.run([str(CLI), "simulate", str(APPENDIX_A), "--out", d], check=True,
                       capture_output=True)
        cli = json.loads(Path(d, "summary.json").read_text())
        import csv
        with open(Path(d, "trajectory.csv")) as fh:
            rows = list(csv.reader(fh))
    assert cli["summary"] == f.summary["summary"]
    assert cli["events"] == f.summary["events"]
    assert rows[0] == list(f.trajectory)
    t = f.trajectory
    assert len(rows) - 1 == len(t["time_s"])
    for k, name in enumerate(rows[0]):
        col = [r[k] for r in rows[1:]]
        if t[name].dtype.kind == "f":
            got = np.array([float(x) if x else math.nan for x in col])
            np.testing.assert_array_equal(got, t[name], err_msg=name)
        else:
            assert col == list(t[name]), name


def test_hybrid_flight_has_motor_channels_and_sizing():
    s = hyflight.Scenario.load(HYBRID)
    f = s.fly()
    t = f.trajectory
    for c in ["swirl_number", "of", "pc_pa", "eta_cstar", "r_throat_m"]:
        assert c in t
    powered = t["kind"] == "step"
    powered &= t["mdot_kg_s"] > 0
    assert np.isfinite(t["pc_pa"][powered]).all() and (t["pc_pa"][powered] > 1e5).all()
    assert np.isnan(t["pc_pa"][t["control_branch"] == "coast"]).all()
    j = f.summary
    assert j["engine"] == "hybrid"
    assert j["sizing"]["diameter_m"] > 0 and j["metrics"]["apogee_m"] == pytest.approx(
        j["summary"]["apogee_m"])
    pd = pytest.importorskip("pandas")
    df = f.to_pandas()
    assert isinstance(df, pd.DataFrame) and list(df.columns) == list(t)
    pl = pytest.importorskip("polars")
    p = f.to_polars()
    assert p.height == len(t["time_s"]) and p["pc_pa"].null_count() == int(np.isnan(t["pc_pa"]).sum())


def test_with_values_changes_the_flight_and_names_bad_paths(appendix_a):
    s, f = appendix_a
    more_drag = s.with_values({"drag.k_cd": 1.2})
    assert "k_cd = 1.2" in more_drag.toml
    assert more_drag.fly().summary["summary"]["apogee_m"] < f.summary["summary"]["apogee_m"] - 1e3
    with pytest.raises(hyflight.InputError, match=r"engine\.nope"):
        s.with_values({"engine.nope": 1.0})
    with pytest.raises(hyflight.InputError, match=r"engine\.isp in .*appendix_a\.toml: -1 s is out of range: must be > 0"):
        s.with_values({"engine.isp": -1.0})
    with pytest.raises(hyflight.InputError, match=r"drag\.k_cd: 'x' is not a number"):
        s.with_values({"drag.k_cd": "x"})
    with pytest.raises(hyflight.InputError, match=r"not finite"):
        s.with_values({"drag.k_cd": math.nan})
    with pytest.raises(hyflight.InputError):
        s.with_values([("drag.k_cd", 1.0)])


def test_hybrid_with_values_of():
    s = hyflight.Scenario.load(HYBRID)
    a = s.fly().summary["metrics"]
    b = s.with_values({"engine.of": 1.6}).fly().summary["metrics"]
    assert b["of_min"] != a["of_min"]


def test_from_toml_and_from_dict_fly_like_the_file(appendix_a):
    s, f = appendix_a
    apogee = f.summary["summary"]["apogee_m"]
    t = hyflight.Scenario.from_toml(APPENDIX_A.read_text())
    assert t.path is None and t.fly().summary["summary"]["apogee_m"] == apogee
    try:
        import tomllib
    except ImportError:  # Python < 3.11
        tomllib = pytest.importorskip("tomli")
    d = tomllib.loads(APPENDIX_A.read_text())
    assert hyflight.Scenario.from_dict(d).fly().summary["summary"]["apogee_m"] == apogee
    # an .eng case from its text needs base_dir for its relative path
    eng = REPO / "cases" / "appendix_a_eng.toml"
    e = hyflight.Scenario.from_toml(eng.read_text(), base_dir=eng.parent)
    assert e.engine == "eng_file" and e.fly().summary["summary"]["apogee_m"] > 1e5
    with pytest.raises(hyflight.InputError, match=r"No such file"):
        hyflight.Scenario.from_toml(eng.read_text(), base_dir="/nonexistent")


def test_case_errors_are_input_errors_with_the_cli_message(tmp_path):
    with pytest.raises(hyflight.InputError, match=r"nope\.toml: No such file or directory"):
        hyflight.Scenario.load(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\n[engine]\ntype = "constant_isp"\nisp = "260 s"\nmax_flow = 10\n'
                   '[vehicle]\ngross_mass = 100\nfinal_mass = 200\ndiameter = 0.3\n')
    with pytest.raises(hyflight.InputError, match=r"vehicle\.final_mass in .*bad\.toml: 200 kg is out of range: must be < vehicle\.gross_mass = 100 kg"):
        hyflight.Scenario.load(bad)
    with pytest.raises(hyflight.InputError, match=r"TOML parse error"):
        hyflight.Scenario.from_toml("name = ")
    with pytest.raises(hyflight.InputError):
        hyflight.Scenario.from_toml(b"name = 'x'")
    with pytest.raises(hyflight.InputError, match="None has no TOML value"):
        hyflight.Scenario.from_dict({"name": "x", "vehicle": None})
    with pytest.raises(hyflight.InputError, match="no TOML value"):
        hyflight.Scenario.from_dict({"name": object()})
    with pytest.raises(TypeError):
        hyflight.Scenario("cases/appendix_a.toml")


def test_no_lift_off_is_an_input_error():
    text = (REPO / "python" / "tests" / "data" / "full_flow_constant_isp.toml").read_text()
    s = hyflight.Scenario.from_toml(text)
    with pytest.raises(hyflight.InputError, match="lift"):
        s.with_values({"engine.liftoff_acceleration": -5.0})


def test_drag_coefficient_is_the_case_table_scaled(appendix_a):
    s, _ = appendix_a
    k = s.with_values({"drag.k_cd": 1.0})
    # Table knots of docs/model.md §8 (a spline goes through its knots).
    np.testing.assert_allclose(k.drag_coefficient([0.0, 1.0, 2.0, 5.0, 8.0]), [0.28, 0.64, 0.55, 0.33, 0.33])
    np.testing.assert_allclose(s.drag_coefficient([1.0]), [0.64 * 0.766761919749])
    with pytest.raises(hyflight.InputError):
        s.drag_coefficient([-1.0])


def test_val_us1976_atmosphere_table_values():
    # U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I: sea level and 11 km geometric.
    a = hyflight.atmosphere([0.0, 11_000.0])
    assert a["pressure_Pa"][0] == pytest.approx(101_325.0)
    assert a["density_kg_m3"][0] == pytest.approx(1.2250, rel=1e-4)
    assert a["temperature_K"][1] == pytest.approx(216.774, abs=1e-2)
    assert a["pressure_Pa"][1] == pytest.approx(22_699.9, rel=1e-4)
    with pytest.raises(hyflight.InputError, match="outside the standard atmosphere"):
        hyflight.atmosphere(-10_000.0)
