//! Stoichiometric mixture ratio from the reactants' formulas, as NASA CEA defines it: the
//! oxidizer-to-fuel mass ratio at which the oxidizing and reducing valences cancel (C +4, H +1,
//! O −2, F −1, Cl −1, N 0, …), so every C burns to CO2 and every H to H2O.
//!
//! ## Reference
//! Gordon & McBride, NASA RP-1311 (1994), Part I §2.2 (equivalence ratio and valences).

use crate::error::ThermoError;
use crate::species::Species;

/// CEA's valence of an element (oxidizing negative, reducing positive); `None` if unknown.
pub fn valence(element: &str) -> Option<f64> {
    Some(match element {
        "C" => 4.0,
        "H" => 1.0,
        "O" => -2.0,
        "N" => 0.0,
        "F" => -1.0,
        "Cl" => -1.0,
        "Br" => -1.0,
        "Al" => 3.0,
        "B" => 3.0,
        "Li" => 1.0,
        "Mg" => 2.0,
        "Be" => 2.0,
        "Na" => 1.0,
        "K" => 1.0,
        "S" => 4.0,
        "Ar" | "He" | "Ne" | "Xe" | "Kr" => 0.0,
        "E" => -1.0,
        _ => return None,
    })
}

/// Total valence per kilogram of `s`, mol/kg.
fn valence_per_kg(s: &Species) -> Result<f64, ThermoError> {
    let mut v = 0.0;
    for (e, n) in &s.elements {
        let val = valence(e).ok_or_else(|| ThermoError::OutOfRange {
            field: "reactant element",
            value: f64::NAN,
            bound: format!("no CEA valence is known for element '{e}' of '{}'", s.name),
        })?;
        v += val * n;
    }
    Ok(v / s.molar_mass_kg_mol)
}

/// Stoichiometric O/F (by mass) of `fuel` burnt with `oxidizer`.
pub fn stoichiometric_of(fuel: &Species, oxidizer: &Species) -> Result<f64, ThermoError> {
    let vf = valence_per_kg(fuel)?;
    let vo = valence_per_kg(oxidizer)?;
    let of = -vf / vo;
    if !(of.is_finite() && of > 0.0) {
        return Err(ThermoError::OutOfRange {
            field: "stoichiometric O/F",
            value: of,
            bound: format!(
                "'{}' must reduce (valence > 0) and '{}' oxidize (valence < 0)",
                fuel.name, oxidizer.name
            ),
        });
    }
    Ok(of)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Database;

    /// C8H16 + 12 O2: O/F = 12 · M(O2) / M(C8H16), from the database's molar masses.
    #[test]
    fn octene_oxygen_matches_the_balanced_reaction() {
        let db = Database::nasa().unwrap();
        let f = db.get("C8H16,1-octene").unwrap();
        let o = db.get("O2").unwrap();
        let of = stoichiometric_of(f, o).unwrap();
        let expected = 12.0 * o.molar_mass_kg_mol / f.molar_mass_kg_mol;
        assert!(
            (of - expected).abs() < 1e-12 * expected,
            "{of} vs {expected}"
        );
        assert!((of - 3.4219).abs() < 1e-3);
        // H2/O2: 8 (mass).
        let h2 = db.get("H2").unwrap();
        assert!((stoichiometric_of(h2, o).unwrap() - 7.9366).abs() < 1e-3);
        assert!(stoichiometric_of(o, h2).is_err());
    }
}
