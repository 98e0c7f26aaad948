//! The built-in NREL 2.8-127: gale's import of its OpenFAST model (`ensembles/turbines/nrel2p8/`,
//! provenance in its README), embedded at compile time.

use super::Turbine;
use super::parse;

macro_rules! turbine_file {
    ($name:literal) => {
        include_str!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/ensembles/turbines/nrel2p8/",
            $name
        ))
    };
}

const TURBINE: &str = turbine_file!("turbine.toml");
const BLADE: &str = turbine_file!("blade.csv");
const STRUCTURE: [(&str, &str); 4] = [
    (
        "NREL-2p8-127_ElastoDyn_tower.dat",
        turbine_file!("NREL-2p8-127_ElastoDyn_tower.dat"),
    ),
    (
        "NREL-2p8-127_ElastoDyn_blade.dat",
        turbine_file!("NREL-2p8-127_ElastoDyn_blade.dat"),
    ),
    // The controller's input and its rotor-performance table ([controller] kind = "rosco").
    (
        "NREL-2p8-127_DISCON.IN",
        turbine_file!("NREL-2p8-127_DISCON.IN"),
    ),
    (
        "NREL-2p8-127_Cp_Ct_Cq.txt",
        turbine_file!("NREL-2p8-127_Cp_Ct_Cq.txt"),
    ),
];
const AIRFOILS: [(&str, &str); 30] = [
    (
        "NREL-2p8-127_AeroDyn15_Polar_00",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_00.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_01",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_01.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_02",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_02.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_03",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_03.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_04",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_04.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_05",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_05.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_06",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_06.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_07",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_07.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_08",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_08.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_09",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_09.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_10",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_10.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_11",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_11.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_12",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_12.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_13",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_13.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_14",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_14.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_15",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_15.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_16",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_16.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_17",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_17.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_18",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_18.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_19",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_19.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_20",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_20.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_21",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_21.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_22",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_22.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_23",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_23.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_24",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_24.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_25",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_25.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_26",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_26.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_27",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_27.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_28",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_28.csv"),
    ),
    (
        "NREL-2p8-127_AeroDyn15_Polar_29",
        turbine_file!("airfoils/NREL-2p8-127_AeroDyn15_Polar_29.csv"),
    ),
];

/// Parses the embedded files ([`parse::embedded`]).
pub(super) fn load() -> Turbine {
    parse::embedded("nrel2p8", TURBINE, BLADE, &STRUCTURE, &AIRFOILS)
}
