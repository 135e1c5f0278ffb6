"""hyflight's motor inside RocketPy.

Truth: RocketPy (an independent 6-DOF/3-DOF flight code) flying hyflight's predicted motor.
- The motor: RocketPy's own integral of the thrust curve and its propellant mass over the burn
  against hyflight's total impulse and propellant burnt (0.1 %), for a throttled constant-Isp
  flight (cases/appendix_a.toml) and a coupled hybrid flight (the paper's 233 kg rocket).
- The flight: a full-flow constant-Isp rocket (tests/data/full_flow_constant_isp.toml, apogee
  about 32 km, inside RocketPy's standard atmosphere), vertical rail, no wind, gravity g0,
  hyflight's C_D(Mach) curve: RocketPy's apogee against hyflight's (1 %), with RocketPy's own
  standard atmosphere and with hyflight's U.S. 1976 table given to RocketPy; and the throttled
  Appendix A flight (339.7 km, above RocketPy's 80-km standard atmosphere) with hyflight's table.
"""

from pathlib import Path

import numpy as np
import pytest

import hyflight

rocketpy = pytest.importorskip("rocketpy")
import hyflight.rocketpy as hrp  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data"


def check_motor(flight):
    s = flight.summary["summary"]
    m = flight.to_rocketpy_motor()
    assert isinstance(m, rocketpy.GenericMotor)
    assert m.total_impulse == pytest.approx(s["total_impulse_n_s"], rel=1e-3)
    burnt = m.propellant_mass(0.0) - m.propellant_mass(m.burn_out_time)
    assert burnt == pytest.approx(s["propellant_used_kg"], rel=1e-3)
    assert m.burn_out_time == pytest.approx(s["burn_time_s"], abs=2e-3)
    # thrust at mid-burn is hyflight's thrust of that step
    t = flight.trajectory
    k = int(np.searchsorted(t["time_s"], 0.5 * s["burn_time_s"]))
    assert m.thrust(t["time_s"][k] + 1e-4) == pytest.approx(t["thrust_n"][k], rel=1e-6)
    return m


def test_rocketpy_motor_of_a_throttled_constant_isp_flight():
    f = hyflight.Scenario.load(REPO / "cases" / "appendix_a.toml").fly()
    m = check_motor(f)
    # the throttle law: thrust falls to the singular arc after lift-off
    assert m.thrust(30.0) < 0.8 * m.thrust(1.0)


def test_rocketpy_motor_of_a_hybrid_flight_with_its_sized_geometry():
    f = hyflight.Scenario.load(REPO / "cases" / "paper" / "m233_of1.9_controlled.toml").fly()
    m = check_motor(f)
    sizing = f.summary["sizing"]
    assert m.chamber_radius == pytest.approx(sizing["outer_radius_m"])
    assert m.nozzle_radius == pytest.approx((sizing["exit_area_m2"] / np.pi) ** 0.5)


@pytest.mark.parametrize("mode", ["3 DOF", "6 DOF"])
def test_rocketpy_apogee_of_a_full_flow_constant_isp_rocket(mode):
    s = hyflight.Scenario.load(DATA / "full_flow_constant_isp.toml")
    f = s.fly()
    ours = f.summary["summary"]["apogee_m"]
    assert 2e4 < ours < 8e4  # inside RocketPy's standard atmosphere (to 80 km)
    rf = hrp.fly(s, f, simulation_mode=mode)
    assert rf.apogee == pytest.approx(ours, rel=1e-2), (rf.apogee, ours)
    assert rf.apogee_time == pytest.approx(f.summary["summary"]["apogee_time_s"], rel=1e-2)


def test_rocketpy_apogee_with_hyflights_atmosphere_full_flow_and_throttled():
    s = hyflight.Scenario.load(DATA / "full_flow_constant_isp.toml")
    f = s.fly()
    rf = hrp.fly(s, f, atmosphere="hyflight")
    assert rf.apogee == pytest.approx(f.summary["summary"]["apogee_m"], rel=1e-3)
    s = hyflight.Scenario.load(REPO / "cases" / "appendix_a.toml")
    f = s.fly()
    rf = hrp.fly(s, f, atmosphere="hyflight")
    assert rf.apogee == pytest.approx(f.summary["summary"]["apogee_m"], rel=1e-2)


def test_environment_is_hyflights():
    env = hrp.environment(100_000.0, atmosphere="hyflight")
    a = hyflight.atmosphere([0.0, 11_000.0, 50_000.0])
    for k, z in enumerate([0.0, 11_000.0, 50_000.0]):
        assert env.density(z) == pytest.approx(a["density_kg_m3"][k], rel=1e-3)
        assert env.pressure(z) == pytest.approx(a["pressure_Pa"][k], rel=1e-6)
    assert env.gravity(10_000.0) == pytest.approx(9.80665)
    std = hrp.environment(80_000.0)
    assert std.density(11_000.0) == pytest.approx(a["density_kg_m3"][1], rel=2e-3)
