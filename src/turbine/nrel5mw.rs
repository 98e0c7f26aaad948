//! The built-in NREL 5-MW: the project's own data files, embedded at compile time.

use super::Turbine;
use super::parse;

macro_rules! turbine_file {
    ($name:literal) => {
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/ensembles/turbines/nrel5mw/",
            $name
        ))
    };
}

const TURBINE: &str = turbine_file!("turbine.toml");
const BLADE: &str = turbine_file!("blade.csv");
const STRUCTURE: [(&str, &str); 2] = [
    ("tower.csv", turbine_file!("tower.csv")),
    ("blade_structure.csv", turbine_file!("blade_structure.csv")),
];
const AIRFOILS: [(&str, &str); 8] = [
    ("Cylinder1", turbine_file!("airfoils/Cylinder1.csv")),
    ("Cylinder2", turbine_file!("airfoils/Cylinder2.csv")),
    ("DU40_A17", turbine_file!("airfoils/DU40_A17.csv")),
    ("DU35_A17", turbine_file!("airfoils/DU35_A17.csv")),
    ("DU30_A17", turbine_file!("airfoils/DU30_A17.csv")),
    ("DU25_A17", turbine_file!("airfoils/DU25_A17.csv")),
    ("DU21_A17", turbine_file!("airfoils/DU21_A17.csv")),
    ("NACA64_A17", turbine_file!("airfoils/NACA64_A17.csv")),
];

/// Parses the embedded files ([`parse::embedded`]).
pub(super) fn load() -> Turbine {
    parse::embedded("nrel5mw", TURBINE, BLADE, &STRUCTURE, &AIRFOILS)
}
