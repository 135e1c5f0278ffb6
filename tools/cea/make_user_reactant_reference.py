#!/usr/bin/env python3
"""Make NASA CEA reference data for user reactants (data/reference/cea_user_reactants.csv).

A reactant given the CEA way: a formula, an assigned enthalpy (kJ/mol) and a temperature, fed to
NASA's `cea` Python package (`pip install cea`, 3.3.4 used) as `cea.Reactant(name, formula=...,
enthalpy=..., enthalpy_units="kJ/mol", temperature=...)`. The same values are in the CSV, so the
Rust test (crates/thermo/tests/val_cea_user_reactant.rs) builds exactly the same reactants.

Reactants:
- wax:      "C 7.337 H 10.982 O 0.058" at -58 kJ/mol, 298.15 K (a user paraffin-like fuel);
- Paraffin: thermo.inp's reactant record (C73H124, -1860.6 kJ/mol at 298.15 K), by name;
- N2O(L):   formula N 2 O 1 at 65.55 kJ/mol, 298.15 K: the gas's 82.05 kJ/mol minus 16.50 kJ/mol
            (the vaporisation enthalpy of N2O at its normal boiling point), the one assigned
            value this project uses for liquid nitrous oxide;
- O2:       the thermo.inp gas record at 298.15 K.
Products: CEA's full set made of the reactants' elements (products_from_reactants=True) for
shifting rows; frozen rows use the named list written in their `products` column (CEA's frozen
expansion does not converge with the full C-H-O-N list). Rows CEA does not converge are left out.

Usage: python3 tools/cea/make_user_reactant_reference.py [OUTDIR]   (default: data/reference)
"""
import csv
import itertools
import os
import sys

import numpy as np
import cea

T_REF = 298.15
N2O_LIQUID_KJ_MOL = 82.05 - 16.50

# (label, formula or None for a database record, enthalpy kJ/mol or None, temperature K)
REACTANTS = {
    "wax": ({"C": 7.337, "H": 10.982, "O": 0.058}, -58.0, T_REF),
    "Paraffin": (None, None, T_REF),
    "N2O(L)": ({"N": 2.0, "O": 1.0}, N2O_LIQUID_KJ_MOL, T_REF),
    "O2": (None, None, T_REF),
}

FROZEN_CHON = ["CH4", "O2", "H2O", "CO2", "H2", "CO", "OH", "O", "H", "HO2", "H2O2", "O3",
               "HCO", "CH3", "C2H2,acetylene", "C(gr)", "N2", "NO", "N", "NO2", "N2O", "HNO",
               "NH3", "HCN", "CN"]
FROZEN_CHO = FROZEN_CHON[:16]

# (fuel, oxidizer, O/F values, pc values in bar, area ratios)
SETS = [
    ("wax", "O2", [2.0, 2.5, 3.0], [30.0], [5.0, 25.0]),
    ("wax", "N2O(L)", [6.0, 7.5, 9.0], [30.0], [5.0, 25.0]),
    ("Paraffin", "N2O(L)", [6.0, 7.5, 9.0], [20.0, 50.0], [5.0, 25.0]),
]

COLUMNS = ["fuel", "fuel_formula", "fuel_h_kJ_mol", "t_fuel", "oxidizer", "oxidizer_formula",
           "oxidizer_h_kJ_mol", "t_ox", "products", "of", "pc_bar", "area_ratio", "frozen", "Tc",
           "MWc", "Tt", "Te", "pe_bar", "cstar", "ivac"]


def reactant(label):
    formula, h, t = REACTANTS[label]
    if formula is None:
        return label
    return cea.Reactant(label, formula=formula, enthalpy=h, enthalpy_units="kJ/mol",
                        temperature=t)


def formula_text(label):
    formula = REACTANTS[label][0]
    return "" if formula is None else " ".join(f"{e} {a}" for e, a in formula.items())


def solve_case(fuel, ox, of, pc_bar, eps, frozen):
    names = [reactant(fuel), reactant(ox)]
    reac = cea.Mixture(names)
    if frozen:
        plist = FROZEN_CHON if "N2O" in ox else FROZEN_CHO
        prod = cea.Mixture(plist)
    else:
        plist = None
        prod = cea.Mixture(names, products_from_reactants=True)
    solver = cea.RocketSolver(prod, reactants=reac)
    soln = cea.RocketSolution(solver)
    weights = reac.of_ratio_to_weights(np.array([0.0, 1.0]), np.array([1.0, 0.0]), of)
    t = np.array([REACTANTS[fuel][2], REACTANTS[ox][2]])
    hc = reac.calc_property(cea.ENTHALPY, weights, t) / cea.R
    kwargs = dict(supar=[eps], hc=hc, iac=True)
    if frozen:
        kwargs["n_frz"] = 1
    solver.solve(soln, weights, pc_bar, **kwargs)
    if not soln.converged:
        return None
    last = soln.num_pts - 1
    h = lambda lab: "" if REACTANTS[lab][1] is None else REACTANTS[lab][1]
    row = [fuel, formula_text(fuel), h(fuel), REACTANTS[fuel][2], ox, formula_text(ox), h(ox),
           REACTANTS[ox][2], "all" if plist is None else " ".join(plist), of, pc_bar, eps,
           int(frozen), soln.T[0], soln.MW[0], soln.T[1], soln.T[last], soln.P[last],
           soln.c_star[last], soln.Isp_vacuum[last]]
    if not all(np.isfinite(float(v)) for v in row[13:]):
        return None
    return row


def main():
    outdir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(__file__), "..", "..", "data", "reference")
    path = os.path.join(outdir, "cea_user_reactants.csv")
    n = 0
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(COLUMNS)
        for fuel, ox, ofs, pcs, epss in SETS:
            for of, pc, eps, frozen in itertools.product(ofs, pcs, epss, [1, 0]):
                try:
                    row = solve_case(fuel, ox, of, pc, eps, frozen)
                except Exception as e:  # CEA raising on a case: leave it out
                    print(f"{fuel}/{ox} O/F {of} pc {pc} eps {eps} frozen {frozen}: {e}",
                          file=sys.stderr)
                    row = None
                if row is None:
                    print(f"{fuel}/{ox} O/F {of} pc {pc} eps {eps} frozen {frozen}: left out",
                          file=sys.stderr)
                    continue
                w.writerow([f"{v:.7g}" if isinstance(v, float) else v for v in row])
                n += 1
    print(f"{path}: {n} rows")


if __name__ == "__main__":
    main()
