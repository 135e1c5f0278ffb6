#!/usr/bin/env python3
"""Make NASA CEA reference data for liquid N2O entering at its tank enthalpy
(crates/motor/tests/data/cea_n2o_tank.csv; provenance in cea_n2o_tank.md).

The oxidizer is saturated liquid N2O at a tank temperature T, put on thermo.inp's basis as
hyflight does (crates/motor/src/n2o_motor.rs):

    h_ox(T) = h°_N2O(T) [CEA's thermo.inp, ideal gas] + M (h_real(T, ρ′) − h_ideal(T))

with the real-fluid departure from CoolProp's NitrousOxide (HEOS; the same Lemmon & Span
equation, independent code): h_real = H(T, Q=0), h_ideal = H(T, ρ = 1e-9 kg/m³). That enthalpy
goes to CEA as a user reactant `N 2 O 1` at `enthalpy` kJ/mol and temperature T, with two fuels:
thermo.inp's `Paraffin` record and polyethylene `C 1 H 2` at -28.5 kJ/mol (cases/n2o/k240h.toml).

Usage: python3 tools/cea/make_n2o_tank_reference.py [OUTDIR]   (pip install cea CoolProp;
cea 3.3.4 and CoolProp 8.1.0 used)
"""
import csv
import itertools
import os
import sys

import numpy as np
import cea
from CoolProp.CoolProp import PropsSI

M_N2O = 44.0128e-3  # kg/mol (thermo.inp's N2O record)
T_TANK = [250.0, 265.0, 280.0, 290.0, 300.0]
FUELS = {
    "Paraffin": (None, None),
    "PE": ({"C": 1.0, "H": 2.0}, -28.5),
}
FROZEN_CHON = ["CH4", "O2", "H2O", "CO2", "H2", "CO", "OH", "O", "H", "HO2", "H2O2", "O3",
               "HCO", "CH3", "C2H2,acetylene", "C(gr)", "N2", "NO", "N", "NO2", "N2O", "HNO",
               "NH3", "HCN", "CN"]
SETS = [(6.0, 30.0, 5.0), (8.0, 30.0, 5.0), (7.0, 15.0, 9.0)]  # (O/F, pc bar, Ae/At)
COLUMNS = ["fuel", "fuel_formula", "fuel_h_kJ_mol", "t_tank_K", "h_liquid_minus_ideal_J_kg",
           "ox_h_kJ_mol", "of", "pc_bar", "area_ratio", "frozen", "Tc", "MWc", "cstar", "ivac"]


def ox_enthalpy_kj_mol(t):
    h0 = cea.Mixture(["N2O"]).calc_property(cea.ENTHALPY, np.array([1.0]), np.array([t]))
    dep = PropsSI("Hmass", "T", t, "Q", 0, "NitrousOxide") - PropsSI(
        "Hmass", "T", t, "Dmass", 1e-9, "NitrousOxide")
    return (h0 * M_N2O + M_N2O * dep) / 1e3, dep


def solve(fuel, t, h_ox, of, pc, eps, frozen):
    formula, hf = FUELS[fuel]
    f = fuel if formula is None else cea.Reactant(fuel, formula=formula, enthalpy=hf,
                                                    enthalpy_units="kJ/mol", temperature=298.15)
    o = cea.Reactant("N2O(tank)", formula={"N": 2.0, "O": 1.0}, enthalpy=h_ox,
                     enthalpy_units="kJ/mol", temperature=t)
    reac = cea.Mixture([f, o])
    prod = cea.Mixture(FROZEN_CHON) if frozen else cea.Mixture([f, o], products_from_reactants=True)
    solver = cea.RocketSolver(prod, reactants=reac)
    soln = cea.RocketSolution(solver)
    w = reac.of_ratio_to_weights(np.array([0.0, 1.0]), np.array([1.0, 0.0]), of)
    hc = reac.calc_property(cea.ENTHALPY, w, np.array([298.15, t])) / cea.R
    kw = dict(supar=[eps], hc=hc, iac=True)
    if frozen:
        kw["n_frz"] = 1
    solver.solve(soln, w, pc, **kw)
    if not soln.converged:
        return None
    last = soln.num_pts - 1
    return [soln.T[0], soln.MW[0], soln.c_star[last], soln.Isp_vacuum[last]]


def main():
    outdir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(__file__), "..", "..", "crates", "motor", "tests", "data")
    path = os.path.join(outdir, "cea_n2o_tank.csv")
    n = 0
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for fuel, t, (of, pc, eps), frozen in itertools.product(FUELS, T_TANK, SETS, [1, 0]):
            h_ox, dep = ox_enthalpy_kj_mol(t)
            try:
                r = solve(fuel, t, h_ox, of, pc, eps, frozen)
            except Exception as e:  # CEA raising on a case: leave it out
                print(f"{fuel} T {t} O/F {of}: {e}", file=sys.stderr)
                r = None
            if r is None or not all(np.isfinite(r)):
                print(f"{fuel} T {t} O/F {of} frozen {frozen}: left out", file=sys.stderr)
                continue
            formula, hf = FUELS[fuel]
            ftext = "" if formula is None else " ".join(f"{k} {v}" for k, v in formula.items())
            w.writerow([fuel, ftext, "" if hf is None else hf, t, f"{dep:.10g}", f"{h_ox:.10g}",
                        of, pc, eps, frozen] + [f"{v:.7g}" for v in r])
            n += 1
    print(f"{path}: {n} rows")


if __name__ == "__main__":
    main()
