"""hyflight.rocket and hyflight.rocket_batch.

Truth: NASA CEA 3.3.4's own results in data/reference/*.csv (made by tools/cea/make_reference.py,
provenance in data/reference/cea_reference.md), the same rows and 0.1 % tolerance the thermo
crate's val_cea_* tests use: here they go through the Python package.
"""

import csv
import math
from pathlib import Path

import numpy as np
import pytest

import hyflight

REPO = Path(__file__).resolve().parents[2]
REFERENCE = sorted((REPO / "data" / "reference").glob("cea_*.csv"))
CHECKED = [  # (hyflight column, CEA column, factor to hyflight's unit)
    ("chamber_temperature_K", "Tc", 1.0),
    ("chamber_molar_mass_kg_kmol", "MWc", 1.0),
    ("throat_temperature_K", "Tt", 1.0),
    ("exit_temperature_K", "Te", 1.0),
    ("cstar_m_s", "cstar", 1.0),
    ("isp_vacuum_m_s", "ivac", 1.0),
]


def cea_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def as_batch(rows):
    t = {
        "fuel": [r["fuel"] for r in rows],
        "fuel_temperature_K": [float(r["t_fuel"]) for r in rows],
        "oxidizer": [r["oxidizer"] for r in rows],
        "oxidizer_temperature_K": [float(r["t_ox"]) for r in rows],
        "products": [r["products"] for r in rows],
        "of": [float(r["of"]) for r in rows],
        "chamber_pressure_Pa": [float(r["pc_bar"]) * 1e5 for r in rows],
        "area_ratio": [float(r["area_ratio"]) for r in rows],
        "frozen": [r["frozen"] == "1" for r in rows],
    }
    if "fuel_formula" in rows[0]:  # user reactants: formula and assigned enthalpy
        for side in ("fuel", "oxidizer"):
            t[f"{side}_formula"] = [r[f"{side}_formula"] for r in rows]
            t[f"{side}_enthalpy"] = [f"{r[f'{side}_h_kJ_mol']} kJ/mol" if r[f"{side}_h_kJ_mol"] else ""
                                     for r in rows]
    return t


@pytest.mark.parametrize("path", REFERENCE, ids=[p.stem for p in REFERENCE])
def test_val_cea_batch_every_reference_row(path):
    rows = cea_rows(path)
    assert len(rows) > 40
    out = hyflight.rocket_batch(as_batch(rows))
    assert list(out["error"]) == [""] * len(rows), [e for e in out["error"] if e][:3]
    for col, ref, k in CHECKED:
        want = np.array([float(r[ref]) for r in rows]) * k
        rel = np.abs(out[col] / want - 1.0)
        assert rel.max() < 1e-3, f"{path.name} {col}: worst {rel.max():.2e} at row {rel.argmax()}"


def test_val_cea_single_case_matches_reference_row():
    rows = cea_rows(REPO / "data" / "reference" / "cea_paraffin_gox.csv")
    r = next(x for x in rows if x["frozen"] == "1" and float(x["of"]) == 2.0 and float(x["pc_bar"]) == 30.0)
    got = hyflight.rocket(fuel=r["fuel"], oxidizer=r["oxidizer"], of=2.0, pc="30 bar",
                          area_ratio=float(r["area_ratio"]), frozen=True, products="paper")
    assert set(got) == set(hyflight.ROCKET_OUTPUT_COLUMNS)
    for col, ref, k in CHECKED:
        assert got[col] == pytest.approx(float(r[ref]) * k, rel=1e-3), col
    assert got["throat_viscosity_Pa_s"] == pytest.approx(float(r["mu_throat_Pa_s"]), rel=5e-3)


def test_rocket_pressure_units_and_product_lists_agree():
    a = hyflight.rocket(fuel="H2", oxidizer="O2", of=6.0, pc=3e6, area_ratio=10)
    b = hyflight.rocket(fuel="H2", oxidizer="O2", of=6.0, pc="30 bar", area_ratio=10)
    assert a == b
    c = hyflight.rocket(fuel="H2", oxidizer="O2", of=6.0, pc=3e6, area_ratio=10,
                        products=["H2", "O2", "H2O", "OH", "H", "O"])
    assert c["chamber_temperature_K"] == pytest.approx(a["chamber_temperature_K"], rel=2e-2)
    shifting = hyflight.rocket(fuel="H2", oxidizer="O2", of=6.0, pc=3e6, area_ratio=10)
    frozen = hyflight.rocket(fuel="H2", oxidizer="O2", of=6.0, pc=3e6, area_ratio=10, frozen=True)
    assert frozen["isp_vacuum_m_s"] < shifting["isp_vacuum_m_s"]


def test_rocket_errors_name_the_field_like_the_command_line():
    with pytest.raises(hyflight.InputError, match=r"unknown species 'C8H16,1-octen'; did you mean: C8H16,1-octene"):
        hyflight.rocket(fuel="C8H16,1-octen", oxidizer="O2", of=2, pc=3e6, area_ratio=5)
    with pytest.raises(hyflight.InputError, match=r"of = NaN is out of range"):
        hyflight.rocket(fuel="H2", oxidizer="O2", of=math.nan, pc=3e6, area_ratio=5)
    with pytest.raises(hyflight.InputError, match=r"area_ratio = 0.5 is out of range"):
        hyflight.rocket(fuel="H2", oxidizer="O2", of=6, pc=3e6, area_ratio=0.5)
    with pytest.raises(hyflight.InputError, match=r"pc: unit 'K' is not a unit of Pressure"):
        hyflight.rocket(fuel="H2", oxidizer="O2", of=6, pc="30 K", area_ratio=5)
    with pytest.raises(ValueError):  # InputError is a ValueError
        hyflight.rocket(fuel="H2", oxidizer="O2", of="six", pc=3e6, area_ratio=5)
    with pytest.raises(TypeError):
        hyflight.rocket(fuel=3, oxidizer="O2", of=6, pc=3e6, area_ratio=5)
    with pytest.raises(hyflight.InputError, match="bool"):
        hyflight.rocket(fuel="H2", oxidizer="O2", of=True, pc=3e6, area_ratio=5)


def batch_table(n=6):
    of = np.linspace(1.5, 2.5, n)
    return {
        "fuel": ["C8H16,1-octene"] * n,
        "fuel_temperature_K": [298.15] * n,
        "oxidizer": ["O2"] * n,
        "oxidizer_temperature_K": np.full(n, 298.15),
        "products": ["paper"] * n,
        "of": of,
        "chamber_pressure_Pa": np.full(n, 3e6),
        "area_ratio": np.full(n, 5.0),
        "frozen": [1] * n,
        "tag": [f"row{i}" for i in range(n)],
    }


def test_batch_rows_in_input_order_equal_single_cases():
    t = batch_table()
    out = hyflight.rocket_batch(t)
    assert list(out["tag"]) == t["tag"]  # other columns are kept, in order
    for i, of in enumerate(t["of"]):
        one = hyflight.rocket(fuel="C8H16,1-octene", oxidizer="O2", of=float(of), pc=3e6,
                              area_ratio=5, frozen=True)
        for k, v in one.items():
            assert out[k][i] == pytest.approx(v, rel=1e-9), (i, k)


def test_batch_bad_rows_keep_their_message_and_the_good_rows_are_solved():
    t = batch_table(7)
    t["of"] = list(t["of"])
    t["of"][1] = math.nan
    t["fuel"] = list(t["fuel"])
    t["fuel"][2] = "C8H16,1-octen"
    t["chamber_pressure_Pa"] = list(t["chamber_pressure_Pa"])
    t["chamber_pressure_Pa"][3] = "abc"
    t["frozen"] = list(t["frozen"])
    t["frozen"][4] = "maybe"
    t["oxidizer"] = list(t["oxidizer"])
    t["oxidizer"][5] = None
    out = hyflight.rocket_batch(t)
    err = list(out["error"])
    assert err[1] == "of: 'NaN' is not a finite number"
    assert "unknown species 'C8H16,1-octen'" in err[2]
    assert err[3] == "chamber_pressure_Pa: 'abc' is not a number"
    assert err[4] == "frozen: 'maybe' is not 0 or 1"
    assert err[5].startswith("oxidizer: empty")
    assert err[0] == "" and err[6] == ""
    for k in hyflight.ROCKET_OUTPUT_COLUMNS:
        assert np.isfinite(out[k][[0, 6]]).all()
        assert np.isnan(out[k][1:6]).all()


def test_batch_whole_table_errors():
    t = batch_table()
    del t["frozen"]
    with pytest.raises(hyflight.InputError, match=r"missing column 'frozen'"):
        hyflight.rocket_batch(t)
    t = batch_table()
    t["of"] = t["of"][:3]
    with pytest.raises(hyflight.InputError, match=r"of: has 3 rows"):
        hyflight.rocket_batch(t)
    with pytest.raises(hyflight.InputError, match="dict of columns"):
        hyflight.rocket_batch([1, 2, 3])
    with pytest.raises(hyflight.InputError, match="sequence"):
        hyflight.rocket_batch({k: 1.0 for k in hyflight.ROCKET_INPUT_COLUMNS})


def test_batch_data_frames_in_and_out():
    pd = pytest.importorskip("pandas")
    t = batch_table()
    df = pd.DataFrame(t)
    df.loc[2, "of"] = np.nan
    out = hyflight.rocket_batch(df)
    assert isinstance(out, pd.DataFrame)
    assert list(out.columns) == list(df.columns) + list(hyflight.ROCKET_OUTPUT_COLUMNS) + ["error"]
    assert out["error"][2] == "of: 'NaN' is not a finite number" and np.isnan(out["cstar_m_s"][2])
    ref = hyflight.rocket_batch(batch_table())
    assert out["cstar_m_s"][0] == ref["cstar_m_s"][0]
    pl = pytest.importorskip("polars")
    pout = hyflight.rocket_batch(pl.DataFrame(batch_table()))
    assert isinstance(pout, pl.DataFrame)
    np.testing.assert_array_equal(pout["isp_vacuum_m_s"].to_numpy(), ref["isp_vacuum_m_s"])
    # a polars null is a missing value, not a crash
    pnull = pl.DataFrame(batch_table()).with_columns(
        pl.when(pl.int_range(pl.len()) == 1).then(None).otherwise(pl.col("of")).alias("of"))
    assert hyflight.rocket_batch(pnull)["error"][1] == "of: '' is not a number"


CLI = REPO / "target" / "release" / "hyflight"


@pytest.mark.skipif(not CLI.exists(), reason="needs target/release/hyflight (cargo build --release -p hyflight)")
def test_regress_cli_batch_same_numbers_as_hyflight_rocket_batch(tmp_path):
    import subprocess
    n = 300  # several warm-start blocks, one bad row
    t = batch_table(n)
    t["frozen"] = [i % 3 == 0 for i in range(n)]
    t["of"] = list(t["of"])
    t["of"][7] = -1.0
    inp, outp = tmp_path / "in.csv", tmp_path / "out.csv"
    cols = list(t)
    with open(inp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for i in range(n):
            w.writerow([(int(t[c][i]) if c == "frozen" else
                         repr(float(t[c][i])) if isinstance(t[c][i], (float, np.floating)) else t[c][i])
                        for c in cols])
    subprocess.run([str(CLI), "rocket", "--batch", str(inp), "--out", str(outp)], capture_output=True)
    with open(outp, newline="") as f:
        rows = list(csv.DictReader(f))
    out = hyflight.rocket_batch(t)
    assert len(rows) == n
    for i, r in enumerate(rows):
        assert out["error"][i] == r["error"], i
        for k in hyflight.ROCKET_OUTPUT_COLUMNS:
            want = float(r[k]) if r[k] else math.nan
            assert (out[k][i] == want) or (math.isnan(want) and math.isnan(out[k][i])), (i, k)
