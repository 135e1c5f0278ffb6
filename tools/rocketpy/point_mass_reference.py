"""Reference trajectories of RocketPy's point-mass ("3 DOF") mode for hyflight's planar flight.

Writes tools/rocketpy/point_mass_reference.json (read by crates/flight/tests/planar_rocketpy.rs).

The case: 50 kg at lift-off, 20 kg of propellant burnt at a constant 1 kg/s for 20 s at a
constant thrust of 1 kg/s * 200 s * g0 (a constant-Isp engine), constant C_D = 0.45 on a 150 mm
diameter (and hyflight's default C_D(Mach) table as a natural cubic spline), 12 m rail, flat Earth, constant gravity g0, RocketPy's standard atmosphere, at 85 and
80 deg elevation, without wind and with a 5 m/s tail and head wind.

RocketPy's default weathercock coefficient 0 keeps the launch attitude for the whole flight; the
point-mass (zero angle of attack) limit is k -> infinity. The solver stiffens past about 1e5, so
each case is flown at two large k and extrapolated linearly in 1/k:
q_inf = (k2 q2 - k1 q1) / (k2 - k1).

Run: python tools/rocketpy/point_mass_reference.py   (rocketpy 1.x with simulation_mode "3 DOF")
"""

import json
import math
import sys
from importlib.metadata import version
from pathlib import Path

from rocketpy import Environment, Flight, PointMassMotor, PointMassRocket
from scipy.interpolate import CubicSpline

G0 = 9.80665
M0, PROP, MDOT, ISP = 50.0, 20.0, 1.0, 200.0
THRUST = MDOT * ISP * G0
BURN = PROP / MDOT
CD = 0.45
DIAMETER = 0.15
RAIL = 12.0
KS = (2.0e4, 5.0e4)
# hyflight's default C_D(Mach) table (docs/model.md §8), a natural cubic spline held constant
# outside [0, 5] as in crates/flight/src/drag.rs.
TABLE_MACH = [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.1, 1.2, 1.4, 1.6, 1.8, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0]
TABLE_CD = [0.28, 0.28, 0.28, 0.29, 0.35, 0.64, 0.67, 0.69, 0.66, 0.62, 0.58, 0.55, 0.48, 0.42,
            0.38, 0.355, 0.33]
_SPLINE = CubicSpline(TABLE_MACH, TABLE_CD, bc_type="natural")


def table_cd(mach):
    return float(_SPLINE(min(max(mach, TABLE_MACH[0]), TABLE_MACH[-1])))


DRAGS = {"constant": CD, "default_table": table_cd}
RTOL = 1e-10


def fly(elevation_deg, wind_m_s, k, drag=CD):
    env = Environment(gravity=G0, latitude=0.0, longitude=0.0, elevation=0.0)
    # Standard atmosphere pressure and temperature (None), a uniform wind blowing east (the
    # launch heading is 90 deg: east is downrange; + = a tail wind).
    env.set_atmospheric_model(type="custom_atmosphere", wind_u=wind_m_s, wind_v=0.0)
    motor = PointMassMotor(
        thrust_source=THRUST,
        dry_mass=0.0,
        propellant_initial_mass=PROP,
        burn_time=BURN,
    )
    rocket = PointMassRocket(
        radius=DIAMETER / 2,
        mass=M0 - PROP,
        center_of_mass_without_motor=0.0,
        power_off_drag=drag,
        power_on_drag=drag,
        weathercock_coeff=k,
    )
    rocket.add_motor(motor, position=0.0)
    f = Flight(
        rocket=rocket,
        environment=env,
        rail_length=RAIL,
        inclination=elevation_deg,
        heading=90.0,
        simulation_mode="3 DOF",
        terminate_on_apogee=True,
        rtol=RTOL,
        atol=1e-8,
        max_time=600,
    )
    return {
        "apogee_m": float(f.apogee - env.elevation),
        "apogee_time_s": float(f.apogee_time),
        "downrange_at_apogee_m": float(f.x(f.apogee_time)),
        "crossrange_at_apogee_m": float(f.y(f.apogee_time)),
        "rail_exit_time_s": float(f.out_of_rail_time),
        "rail_exit_speed_m_s": float(f.out_of_rail_velocity),
    }


def main():
    cases = []
    for (drag_name, elevation, wind) in (
        (d, e, w) for d in DRAGS for e in (85.0, 80.0) for w in (0.0, 5.0, -5.0)
    ):
        runs = {k: fly(elevation, wind, k, DRAGS[drag_name]) for k in KS}
        (k1, k2) = KS
        r1, r2 = runs[k1], runs[k2]
        extrap = {
            key: (k2 * r2[key] - k1 * r1[key]) / (k2 - k1)
            for key in ("apogee_m", "downrange_at_apogee_m")
        }
        cases.append(
            {
                "drag": drag_name,
                "elevation_deg": elevation,
                "wind_downrange_m_s": wind,
                "runs": {f"{k:g}": runs[k] for k in KS},
                "extrapolated": extrap,
                "rail_exit_time_s": r2["rail_exit_time_s"],
                "rail_exit_speed_m_s": r2["rail_exit_speed_m_s"],
            }
        )
        print(elevation, wind, runs, extrap, file=sys.stderr)
    out = {
        "generator": "tools/rocketpy/point_mass_reference.py",
        "rocketpy_version": version("rocketpy"),
        "python": sys.version.split()[0],
        "vehicle": {
            "liftoff_mass_kg": M0,
            "propellant_kg": PROP,
            "mdot_kg_s": MDOT,
            "isp_s": ISP,
            "thrust_n": THRUST,
            "cd": CD,
            "diameter_m": DIAMETER,
            "rail_length_m": RAIL,
            "gravity_m_s2": G0,
        },
        "weathercock_coefficients": list(KS),
        "rtol": RTOL,
        "cases": cases,
    }
    path = Path(__file__).with_name("point_mass_reference.json")
    path.write_text(json.dumps(out, indent=2) + "\n")
    print(f"wrote {path}", file=sys.stderr)


if __name__ == "__main__":
    main()
