#!/usr/bin/env python3
"""Make the 86-1000 km reference table used by crates/flight/tests/atmosphere_upper.rs.

Reference: the `ussa1976` package (Y. Nollet, PyPI, https://github.com/nollety/ussa1976), an
implementation of the full U.S. Standard Atmosphere 1976 to 1000 km, species number densities
included. Input altitudes are geometric (m).

Rows: 80-86 km (lower atmosphere, for the continuity at 86 km), every 1 km from 87 to 150 km,
every 5 km to 300 km, every 25 km to 1000 km, and the model's breakpoints (91, 95, 97, 100, 110,
115, 120, 150, 500 km). ussa1976 gives no speed of sound above 86 km (non-continuum): the column
is empty there.

Usage:  pip install ussa1976==0.3.4 && python3 tools/atmosphere/make_upper_reference.py
Writes: crates/flight/tests/data/ussa1976_upper_reference.csv (committed; tests never call Python).
"""
import math
import pathlib
from importlib.metadata import version

import numpy as np
import ussa1976

SPECIES = ["N2", "O", "O2", "Ar", "He", "H"]


def altitudes():
    z = {80e3, 82e3, 84e3, 85e3, 86e3}
    z |= {k * 1e3 for k in range(87, 151)}
    z |= {k * 1e3 for k in range(155, 301, 5)}
    z |= {k * 1e3 for k in range(325, 1001, 25)}
    z |= {e * 1e3 for e in (91, 95, 97, 100, 110, 115, 120, 150, 500)}
    z |= {86.5e3, 90.5e3, 109.5e3, 119.5e3, 180.25e3, 433.3e3, 999.9e3}
    return np.array(sorted(z))


def main():
    z = altitudes()
    ds = ussa1976.compute(z=z, variables=["t", "p", "rho", "cs", "n"])
    species = [str(s) for s in ds.s.values]
    out = pathlib.Path(__file__).resolve().parents[2] / "crates/flight/tests/data/ussa1976_upper_reference.csv"
    with open(out, "w") as f:
        f.write(f"# U.S. Standard Atmosphere 1976, 80-1000 km, from ussa1976 {version('ussa1976')} "
                f"(numpy {np.__version__})\n")
        f.write("# made by tools/atmosphere/make_upper_reference.py; altitude is geometric (m); "
                "speed of sound empty where ussa1976 does not define it (above 86 km)\n")
        f.write("altitude_m,temperature_K,pressure_Pa,density_kg_m3,speed_of_sound_m_s,"
                + ",".join(f"n_{s}_m3" for s in SPECIES) + "\n")
        for i, zi in enumerate(z):
            cs = float(ds.cs.values[i])
            cs_s = "" if math.isnan(cs) else f"{cs:.10e}"
            ns = [float(ds.n.values[species.index(s), i]) for s in SPECIES]
            f.write(f"{zi:.1f},{ds.t.values[i]:.10e},{ds.p.values[i]:.10e},"
                    f"{ds.rho.values[i]:.10e},{cs_s},"
                    + ",".join(f"{n:.10e}" for n in ns) + "\n")
    print(f"wrote {len(z)} rows to {out}")


if __name__ == "__main__":
    main()
