#!/usr/bin/env python3
"""Reference data for the N2O equation of state, saturation, flashes and injector models.

Generates the CSV files under crates/motor/tests/data/ from CoolProp's HEOS backend for nitrous
oxide (Lemmon & Span 2006). Run from the repository root:

    pip install coolprop
    python3 tools/coolprop/make_n2o_reference.py

and record the CoolProp version it prints in crates/motor/tests/data/n2o_coolprop.md.
The injector tables are an independent computation of each model's defining equation
(SPI, HEM, Dyer NHNE) with CoolProp properties, with its own maximisation for choking.
"""
import csv
import math
import os

import CoolProp
import CoolProp.CoolProp as CP

FLUID = "HEOS::NitrousOxide"
OUT = os.path.join(os.path.dirname(__file__), "..", "..", "crates", "motor", "tests", "data")


def P(out, a, av, b, bv):
    return CP.PropsSI(out, a, av, b, bv, FLUID)


def write(name, header, rows):
    path = os.path.join(OUT, name)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for r in rows:
            w.writerow([repr(float(x)) for x in r])
    print(f"wrote {path} ({len(rows)} rows)")


def saturation():
    rows = []
    temps = [185.0 + 2.0 * i for i in range(62)] + [308.0, 308.5, 309.0]
    for T in temps:
        r = [T, P("P", "T", T, "Q", 0)]
        for q in (0, 1):
            r += [P(k, "T", T, "Q", q) for k in ("Dmass", "Hmass", "Smass", "Umass", "Cpmass", "Cvmass", "speed_of_sound")]
        rows.append(r)
    hdr = ["T_K", "p_Pa"]
    for ph in ("l", "v"):
        hdr += [f"{k}_{ph}" for k in ("rho", "h", "s", "u", "cp", "cv", "w")]
    write("n2o_saturation.csv", hdr, rows)


def single_phase():
    rows = []
    temps = [185.0, 200.0, 220.0, 240.0, 260.0, 280.0, 295.0, 305.0, 309.0, 312.0, 320.0, 350.0, 400.0, 450.0, 500.0]
    pressures = [5e4, 1e5, 5e5, 1e6, 2e6, 3.5e6, 5e6, 7e6, 7.245e6, 8e6, 1e7, 2e7, 3.5e7, 5e7]
    for T in temps:
        for p in pressures:
            if T < 309.52:
                ps = P("P", "T", T, "Q", 0)
                if abs(p / ps - 1.0) < 2e-2:
                    continue
            phase = 1.0 if (T < 309.52 and p > P("P", "T", T, "Q", 0)) else 0.0
            r = [T, p, phase] + [P(k, "T", T, "P", p) for k in ("Dmass", "Hmass", "Smass", "Umass", "Cpmass", "Cvmass", "speed_of_sound")]
            rows.append(r)
    write("n2o_single_phase.csv", ["T_K", "p_Pa", "liquid", "rho", "h", "s", "u", "cp", "cv", "w"], rows)


def tank_states():
    """Two-phase and single-phase (rho, u) states with CoolProp's T and p: the tank solve."""
    rows = []
    for T in [190.0, 220.0, 250.0, 270.0, 285.0, 295.0, 300.0, 305.0]:
        for x in [0.0, 0.01, 0.1, 0.5, 0.9, 1.0]:
            rho = P("Dmass", "T", T, "Q", x)
            u = P("Umass", "T", T, "Q", x)
            rows.append([rho, u, T, P("P", "T", T, "Q", x), x])
    for T, p in [(300.0, 2e6), (280.0, 1e6), (320.0, 8e6), (350.0, 3e7), (250.0, 5e5)]:
        rows.append([P("Dmass", "T", T, "P", p), P("Umass", "T", T, "P", p), T, p, -1.0])
    write("n2o_rho_u.csv", ["rho", "u", "T_K", "p_Pa", "quality"], rows)


def flashes():
    """(p, s) and (p, h) flashes from saturated liquid at T1 down to p2 (what HEM needs)."""
    rows = []
    for T1 in [240.0, 260.0, 280.0, 290.0, 300.0]:
        s1 = P("Smass", "T", T1, "Q", 0)
        h1 = P("Hmass", "T", T1, "Q", 0)
        p1 = P("P", "T", T1, "Q", 0)
        for f in [0.9, 0.7, 0.5, 0.3, 0.1]:
            p2 = f * p1
            rows.append([p2, s1, P("Hmass", "P", p2, "Smass", s1), P("Dmass", "P", p2, "Smass", s1), P("Q", "P", p2, "Smass", s1),
                         h1, P("T", "P", p2, "Hmass", h1), P("Dmass", "P", p2, "Hmass", h1)])
    write("n2o_flash.csv", ["p_Pa", "s", "h_at_ps", "rho_at_ps", "q_at_ps", "h", "T_at_ph", "rho_at_ph"], rows)


def hem_flux(p1, h1, s1, p2):
    h2 = P("Hmass", "P", p2, "Smass", s1)
    rho2 = P("Dmass", "P", p2, "Smass", s1)
    return rho2 * math.sqrt(max(2.0 * (h1 - h2), 0.0))


def hem_choked(p1, h1, s1, pc):
    """Maximum of the HEM flux over p2 in [pc, p1): a scan then golden-section refinement."""
    n = 200
    grid = [pc + (p1 - pc) * i / n for i in range(n)]
    g = [hem_flux(p1, h1, s1, p) for p in grid]
    i = max(range(n), key=lambda k: g[k])
    a = grid[max(i - 1, 0)]
    b = grid[min(i + 1, n - 1)]
    phi = (math.sqrt(5) - 1) / 2
    c, d = b - phi * (b - a), a + phi * (b - a)
    for _ in range(80):
        if hem_flux(p1, h1, s1, c) > hem_flux(p1, h1, s1, d):
            b = d
        else:
            a = c
        c, d = b - phi * (b - a), a + phi * (b - a)
    p2 = 0.5 * (a + b)
    return max(hem_flux(p1, h1, s1, p2), g[i]), p2


def injector():
    """Mass flux per unit C_d A (kg/(m^2 s)) of SPI, HEM and Dyer's NHNE blend."""
    rows = []
    cases = []
    for T1 in [250.0, 270.0, 280.0, 290.0, 298.0]:
        ps = P("P", "T", T1, "Q", 0)
        for sub in [1.0, 1.3, 2.0]:  # p1 / p_sat(T1): saturated, then subcooled (compressed) liquid
            for f in [0.3, 0.6, 0.85]:
                cases.append((T1, sub * ps, f * ps, ps))
    for T1, p1, pc, pv in cases:
        if p1 / pv - 1.0 < 1e-9:  # saturated liquid
            rho1 = P("Dmass", "T", T1, "Q", 0)
            h1 = P("Hmass", "T", T1, "Q", 0)
            s1 = P("Smass", "T", T1, "Q", 0)
        else:
            rho1 = P("Dmass", "T", T1, "P", p1)
            h1 = P("Hmass", "T", T1, "P", p1)
            s1 = P("Smass", "T", T1, "P", p1)
        g_spi = math.sqrt(2.0 * rho1 * (p1 - pc))
        g_hem, p_crit = hem_choked(p1, h1, s1, pc)
        kappa = math.sqrt((p1 - pc) / (pv - pc))
        g_dyer = kappa / (1.0 + kappa) * g_spi + 1.0 / (1.0 + kappa) * g_hem
        rows.append([T1, p1, pc, pv, rho1, h1, g_spi, g_hem, p_crit, kappa, g_dyer])
    write("n2o_injector.csv", ["T1_K", "p1_Pa", "pc_Pa", "pv_Pa", "rho1", "h1", "G_spi", "G_hem", "p_crit_Pa", "kappa", "G_dyer"], rows)


if __name__ == "__main__":
    print("CoolProp", CoolProp.__version__, CP.get_global_param_string("gitrevision"))
    saturation()
    single_phase()
    tank_states()
    flashes()
    injector()
