"""hyflight inside RocketPy: a flown case's motor as a RocketPy ``GenericMotor``, and the
vehicle, environment and settings that make a RocketPy flight the same problem hyflight solves
(vertical, U.S. 1976 standard atmosphere, constant gravity g0, launch at sea level, no wind).

>>> import hyflight, hyflight.rocketpy as hrp                       # doctest: +SKIP
>>> s = hyflight.Scenario.load("cases/appendix_a.toml")             # doctest: +SKIP
>>> f = s.fly()                                                     # doctest: +SKIP
>>> m = hrp.motor(f)                                                # doctest: +SKIP
>>> flight = hrp.fly(s, f)                                          # doctest: +SKIP
>>> flight.apogee                                                   # doctest: +SKIP

The thrust curve is hyflight's, step by step: thrust is held over each time step (hyflight's
integrator holds it), so the curve is a staircase whose integral is hyflight's total impulse.
RocketPy's ``GenericMotor`` burns propellant in proportion to thrust (ṁ = F / v_e with one
effective exhaust velocity); for a constant-Isp engine that is hyflight's flow exactly, for the
hybrid the propellant mass over time differs slightly (its Isp varies) while the total is kept.

Needs ``pip install rocketpy``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Optional, Tuple

import numpy as np

if TYPE_CHECKING:  # pragma: no cover
    from . import Flight, Scenario

#: Standard gravity, m/s² (hyflight's constant gravity).
G0_M_S2 = 9.80665

__all__ = ["thrust_curve", "motor", "environment", "rocket", "fly", "G0_M_S2"]


def _rocketpy() -> Any:
    try:
        import rocketpy  # noqa: F401  (the top-level package, not this module)
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("hyflight.rocketpy needs RocketPy: pip install rocketpy") from e
    return rocketpy


def thrust_curve(flight: "Flight", *, edge_s: float = 1e-7) -> np.ndarray:
    """hyflight's thrust against time as an (n, 2) array [[t_s, F_N], ...] for RocketPy: a
    staircase holding each powered step's thrust until the next row (the burn-out row ends the
    last step), with ramps of ``edge_s`` seconds between steps, ending at 0 N at burn-out."""
    t = flight.trajectory
    time = t["time_s"]
    thrust = t["thrust_n"]
    mdot = t["mdot_kg_s"]
    kind = t["kind"]
    pts = []
    for i in range(len(time) - 1):
        if kind[i] != "step" or not (mdot[i] > 0.0 and thrust[i] > 0.0):
            continue
        t0, t1 = float(time[i]), float(time[i + 1])
        if t1 <= t0:
            continue
        e = min(edge_s, 0.25 * (t1 - t0))
        pts.append((t0 + (e if pts else 0.0), float(thrust[i])))
        pts.append((t1 - e, float(thrust[i])))
    if not pts:
        raise ValueError(f"flight {flight.name!r} has no powered step: no thrust curve")
    t_end = pts[-1][0] + min(edge_s, 1e-3)
    pts.append((t_end, 0.0))
    return np.asarray(pts, dtype=np.float64)


def _geometry(flight: "Flight", propellant_density_kg_m3: float) -> Tuple[float, float, float]:
    """(chamber radius, chamber height, nozzle radius) in m: the sized motor for the paper's
    hybrid (grain outer radius, grain + tank length, nozzle exit), otherwise the airframe's
    radius, the length that holds the propellant at ``propellant_density_kg_m3`` and half the
    radius at the nozzle."""
    s = flight.summary
    sizing = s.get("sizing")
    if sizing:
        r = float(sizing["outer_radius_m"])
        h = float(sizing["grain_length_m"]) + float(sizing["tank_length_m"])
        rn = math.sqrt(float(sizing["exit_area_m2"]) / math.pi)
        return r, h, rn
    r = math.sqrt(float(s["reference_area_m2"]) / math.pi)
    mp = float(s["summary"]["propellant_used_kg"])
    h = mp / (propellant_density_kg_m3 * math.pi * r * r)
    return r, h, 0.5 * r


def motor(
    flight: "Flight",
    *,
    dry_mass: float = 0.0,
    dry_inertia: Tuple[float, float, float] = (0.0, 0.0, 0.0),
    chamber_radius: Optional[float] = None,
    chamber_height: Optional[float] = None,
    nozzle_radius: Optional[float] = None,
    propellant_density: float = 1000.0,
    interpolation_method: str = "linear",
) -> Any:
    """The motor hyflight predicted in ``flight`` as a RocketPy ``GenericMotor``: hyflight's
    thrust curve (:func:`thrust_curve`), burn time, the propellant burnt
    (``summary.propellant_used_kg``; what is left in the tanks belongs to the dry mass) and a
    geometry (see below). Positions use RocketPy's ``nozzle_to_combustion_chamber`` system with
    the nozzle at 0 and the chamber's centre at half its height.

    Geometry: for the paper's hybrid the sized motor (grain outer radius, grain plus tank
    length, nozzle exit radius); otherwise the airframe radius, the length that holds the
    propellant at ``propellant_density`` kg/m³, and half the radius at the nozzle. Give
    ``chamber_radius``, ``chamber_height``, ``nozzle_radius`` (m), ``dry_mass`` (kg) and
    ``dry_inertia`` (kg m²) to set your own; in a vertical flight without wind they change
    nothing in the trajectory.
    """
    rp = _rocketpy()
    curve = thrust_curve(flight)
    r, h, rn = _geometry(flight, propellant_density)
    r = r if chamber_radius is None else float(chamber_radius)
    h = h if chamber_height is None else float(chamber_height)
    rn = rn if nozzle_radius is None else float(nozzle_radius)
    mp = float(flight.summary["summary"]["propellant_used_kg"])
    burn = float(curve[-1, 0])
    return rp.GenericMotor(
        thrust_source=curve,
        burn_time=burn,
        chamber_radius=r,
        chamber_height=h,
        chamber_position=0.5 * h,
        propellant_initial_mass=mp,
        nozzle_radius=rn,
        dry_mass=float(dry_mass),
        dry_inertia=tuple(float(x) for x in dry_inertia),
        center_of_dry_mass_position=0.5 * h,
        nozzle_position=0.0,
        interpolation_method=interpolation_method,
        coordinate_system_orientation="nozzle_to_combustion_chamber",
    )


def environment(max_expected_height: float = 100_000.0, atmosphere: str = "standard") -> Any:
    """A RocketPy ``Environment`` like hyflight's: constant gravity g0 = 9.80665 m/s²,
    elevation 0, no wind, and

    - ``atmosphere="standard"``: RocketPy's own standard atmosphere (ISA, equal to U.S. 1976
      below 80 km, where RocketPy's table ends);
    - ``atmosphere="hyflight"``: hyflight's U.S. 1976 atmosphere (:func:`hyflight.atmosphere`)
      as a RocketPy custom atmosphere up to ``max_expected_height`` (m), for flights above
      80 km. The molecular-scale temperature is given as the temperature, so that RocketPy's
      ideal-gas density p/(R T) is hyflight's density at every altitude.
    """
    rp = _rocketpy()
    env = rp.Environment(gravity=G0_M_S2, elevation=0.0, max_expected_height=max_expected_height)
    if atmosphere == "standard":
        env.set_atmospheric_model(type="standard_atmosphere")
    elif atmosphere == "hyflight":
        from . import atmosphere as _atm

        z = np.linspace(0.0, max_expected_height, 2001)
        a = _atm(z)
        # Where hyflight's pressure has underflowed to 0 (far above 100 km) the table stops:
        # RocketPy inverts p(z) and needs it strictly decreasing; it holds the last value above.
        keep = a["pressure_Pa"] > 0.0
        z, p, t = z[keep], a["pressure_Pa"][keep], a["molecular_temperature_K"][keep]
        env.set_atmospheric_model(
            type="custom_atmosphere",
            pressure=np.column_stack([z, p]),
            temperature=np.column_stack([z, t]),
            wind_u=0,
            wind_v=0,
        )
    else:
        raise ValueError(f"atmosphere: {atmosphere!r} is not 'standard' or 'hyflight'")
    return env


def rocket(
    scenario: "Scenario",
    flight: "Flight",
    motor_: Any = None,
    *,
    mach_max: float = 10.0,
    mach_step: float = 0.01,
    inertia: Tuple[float, float, float] = (1.0, 1.0, 0.01),
) -> Any:
    """A RocketPy ``Rocket`` for ``flight``: the airframe radius from the drag reference area,
    the burn-out mass less the motor's dry mass, the drag curve hyflight flies
    (:meth:`Scenario.drag_coefficient` sampled every ``mach_step`` up to ``mach_max``, power on
    and off alike, since hyflight has no base-drag change) and ``motor_`` (default
    :func:`motor` of the flight) at the tail."""
    rp = _rocketpy()
    m = motor(flight) if motor_ is None else motor_
    s = flight.summary
    r = math.sqrt(float(s["reference_area_m2"]) / math.pi)
    final_mass = float(s["summary"]["liftoff_mass_kg"]) - float(
        s["summary"]["propellant_used_kg"]
    )
    mach = np.arange(0.0, mach_max + 0.5 * mach_step, mach_step)
    cd = scenario.drag_coefficient(mach)
    curve = rp.Function(
        np.column_stack([mach, cd]),
        inputs="Mach Number",
        outputs="Drag Coefficient",
        interpolation="linear",
        extrapolation="constant",
    )
    body = rp.Rocket(
        radius=r,
        mass=final_mass - float(m.dry_mass),
        inertia=inertia,
        power_off_drag=curve,
        power_on_drag=curve,
        center_of_mass_without_motor=0.0,
        coordinate_system_orientation="tail_to_nose",
    )
    body.add_motor(m, position=0.0)
    return body


def fly(
    scenario: "Scenario",
    flight: "Flight",
    *,
    rail_length: float = 5.0,
    max_expected_height: Optional[float] = None,
    rtol: float = 1e-8,
    max_time_step: float = 0.05,
    simulation_mode: str = "3 DOF",
    atmosphere: str = "standard",
) -> Any:
    """Fly ``flight``'s vehicle and motor in RocketPy as hyflight flew it: vertical rail, no
    wind, the environment of :func:`environment` (``atmosphere``: ``"standard"`` or
    ``"hyflight"``), stopped at apogee. Returns RocketPy's
    ``Flight`` (``.apogee`` is above the launch site, m)."""
    rp = _rocketpy()
    apogee = float(flight.summary["summary"]["apogee_m"])
    env = environment(max_expected_height or max(1.2 * apogee, 10_000.0), atmosphere)
    body = rocket(scenario, flight)
    return rp.Flight(
        rocket=body,
        environment=env,
        rail_length=rail_length,
        inclination=90.0,
        heading=0.0,
        terminate_on_apogee=True,
        max_time=float(flight.summary["summary"]["apogee_time_s"]) * 2 + 60,
        rtol=rtol,
        max_time_step=max_time_step,
        simulation_mode=simulation_mode,
    )
