//! Importing a land-based turbine from its OpenFAST model: the `.fst` glue file, ElastoDyn
//! (geometry, masses, drivetrain, and its tower and blade files), AeroDyn 15 (blade, airfoils,
//! tower, air) and ServoDyn (generator efficiency). The import produces gale's own turbine
//! files in memory ([`Import`]): `gale import` writes them for review, and `turbine =
//! "Model.fst"` assembles them directly, so both read the model the same way.
//!
//! What gale does not model is an error naming the file and the key (BeamDyn, HydroDyn, SubDyn,
//! mooring, ice, MHK, teeter, furl, blade prebend or sweep unless ignored explicitly); what it
//! models differently is a note in [`Import::notes`]. Frames: ElastoDyn's signs are turned
//! into gale's (tilt and precone positive upwind-up and upwind, overhang positive upwind).

mod aerodyn;
mod input;
mod masses;
mod spec;

pub use input::InputFile;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::TurbineError;
use super::parse::Source;

/// Choices of an import.
#[derive(Clone, Debug, Default)]
pub struct ImportOptions {
    /// Drop AeroDyn's prebend and sweep (BlCrvAC, BlSwpAC, BlCrvAng; otherwise modelled): the
    /// blade becomes straight, and a note states their size.
    pub ignore_prebend: bool,
    /// The controller library to call (`[controller] kind = "dll"`), in place of ServoDyn's
    /// `DLL_FileName` (often a Windows build or a placeholder).
    pub controller_library: Option<PathBuf>,
    /// The controller's input file, in place of ServoDyn's `DLL_InFile`.
    pub controller_input: Option<PathBuf>,
    /// Fly ServoDyn's DISCON.IN (or `controller_input`) with gale's built-in ROSCO
    /// (`[controller] kind = "rosco"`) instead of a library.
    pub builtin_rosco: bool,
}

/// gale's turbine files made from an OpenFAST model.
#[derive(Clone, Debug)]
pub struct Import {
    /// `(path relative to the turbine folder, text)`: `turbine.toml` first, then the blade
    /// table, the airfoil polars (`airfoils/NAME.csv`) and the ElastoDyn tower and blade
    /// files it names.
    pub files: Vec<(String, String)>,
    /// `(path relative to the turbine folder, the OpenFAST file it was made from)`, so that
    /// an error in an imported table names the file the user can fix.
    pub sources: Vec<(String, String)>,
    /// What was read differently, ignored or left to the spec, one line each.
    pub notes: Vec<String>,
    /// A spec (`spec.toml`) that follows the model's DOFs, initial conditions, aerodynamic
    /// switches and inflow, for one case with `turbine = "turbine.toml"`.
    pub spec: String,
}

impl Import {
    /// The text of the file at relative path `name`.
    pub fn file(&self, name: &str) -> Option<&str> {
        self.files
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, t)| t.as_str())
    }

    /// The turbine, assembled from the imported files as if read from `origin`'s folder.
    pub fn turbine(&self, origin: &Path) -> Result<super::Turbine, TurbineError> {
        let src = |name: &str, rel: &str| Source {
            name: name.to_string(),
            origin: match self.sources.iter().find(|(r, _)| r == rel) {
                Some((_, from)) => format!("{from} (imported as {rel})"),
                None => format!("{} (imported: {rel})", origin.display()),
            },
            text: self.file(rel).unwrap_or_default().to_string(),
        };
        let turbine = src("turbine.toml", "turbine.toml");
        let blade = src(BLADE_FILE, BLADE_FILE);
        let airfoils: Vec<Source> = self
            .files
            .iter()
            .filter_map(|(n, _)| {
                let name = n.strip_prefix("airfoils/")?.strip_suffix(".csv")?;
                Some(src(name, n))
            })
            .collect();
        let structure: Vec<Source> = self
            .files
            .iter()
            .filter(|(n, _)| n.ends_with(".dat"))
            .map(|(n, _)| src(n, n))
            .collect();
        super::parse::assemble(&turbine, &blade, &airfoils, &structure)
    }
}

/// The blade table's name in an import.
const BLADE_FILE: &str = "blade.csv";

/// A module switch of the `.fst` that must be 0 (or absent) for a land turbine gale can model.
const UNSUPPORTED_MODULES: [(&str, &str); 6] = [
    ("CompHydro", "HydroDyn (hydrodynamic loads)"),
    ("CompSub", "SubDyn (substructure)"),
    ("CompMooring", "a mooring module"),
    ("CompIce", "an ice-load module"),
    ("MHK", "a marine hydrokinetic turbine"),
    ("CompSeaSt", "SeaState"),
];

/// A number for TOML: the shortest text that reads back as the same f64.
fn num(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// A TOML basic string.
fn quoted(s: &str) -> String {
    format!("{s:?}")
}

/// The file name of `p` (for the files copied into the import).
fn base_name(p: &Path) -> String {
    p.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// The value of the first of `keys` that the file has (v4 and v5 spell some keys apart).
fn first_path(f: &InputFile, keys: &[&str]) -> Result<Option<PathBuf>, TurbineError> {
    for k in keys {
        if f.find(k).is_some() {
            return f.path(k);
        }
    }
    Err(f.err(keys[0], "missing: not found in this file".into()))
}

/// Reads the file a key names, with an error naming the key if it is missing or unused.
fn named_file(f: &InputFile, keys: &[&str], what: &str) -> Result<InputFile, TurbineError> {
    let p = first_path(f, keys)?
        .ok_or_else(|| f.err(keys[0], format!("names no file; gale needs {what}")))?;
    InputFile::read(&p).map_err(|e| match e {
        TurbineError::Io { path, source } => TurbineError::Io {
            path: format!("{path} (named by {} in {})", keys[0], f.origin),
            source,
        },
        other => other,
    })
}

/// Imports the OpenFAST model whose glue file is `fst`.
pub fn import(fst: &Path, opts: &ImportOptions) -> Result<Import, TurbineError> {
    let fst = InputFile::read(fst)?;
    let mut notes = Vec::new();
    let elast = fst.integer("CompElast")?;
    if elast != 1 {
        return Err(fst.err(
            "CompElast",
            format!("{elast}: gale models the structure as ElastoDyn does (CompElast = 1); BeamDyn blades (2) and SimplifiedElastoDyn (3) are not modelled"),
        ));
    }
    for (key, what) in UNSUPPORTED_MODULES {
        if fst.find(key).is_some() && fst.integer(key)? != 0 {
            return Err(fst.err(
                key,
                format!(
                    "{}: {what} is not modelled by gale (land turbines only)",
                    fst.integer(key)?
                ),
            ));
        }
    }
    if fst.find("NRotors").is_some() && fst.integer("NRotors")? != 1 {
        return Err(fst.err("NRotors", "gale models one rotor".into()));
    }
    if fst.integer("CompAero")? != 2 {
        return Err(fst.err(
            "CompAero",
            "gale needs AeroDyn 15 (CompAero = 2) for the rotor's aerodynamics".into(),
        ));
    }
    let ed = named_file(&fst, &["EDFile"], "an ElastoDyn file")?;
    let ad = named_file(&fst, &["AeroFile"], "an AeroDyn 15 file")?;
    let srvd = if fst.integer("CompServo")? == 1 {
        Some(named_file(&fst, &["ServoFile"], "a ServoDyn file")?)
    } else {
        notes.push(format!(
            "{}: CompServo = 0: no ServoDyn, so the generator efficiency is taken as 100 % and there is no controller",
            fst.origin
        ));
        None
    };

    let geo = masses::geometry(&ed)?;
    let aero = aerodyn::read(&ad, &fst, &geo, opts, &mut notes)?;
    notes.extend(masses::dof_notes(&ed)?);
    let spec = spec::spec(&fst, &ed, &aero.aero_keys, geo.hub_height, &mut notes)?;

    let gen_eff = match &srvd {
        Some(s) => s.number("GenEff")? / 100.0,
        None => 1.0,
    };
    let controller_input = || -> Result<PathBuf, TurbineError> {
        match (&opts.controller_input, &srvd) {
            (Some(i), _) => Ok(i.clone()),
            (None, Some(s)) => s.path("DLL_InFile")?.ok_or_else(|| {
                s.err(
                    "DLL_InFile",
                    "names no input file; give --controller-input".into(),
                )
            }),
            (None, None) => Err(fst.err(
                "CompServo",
                "no ServoDyn, so no DLL_InFile: give the controller's input file".into(),
            )),
        }
    };
    let abs = |p: &Path| std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let controller = match (&srvd, &opts.controller_library) {
        (_, Some(lib)) => {
            let input = controller_input()?;
            notes.push(format!(
                "the controller is the library {} with input {} ([controller] kind = \"dll\", absolute paths)",
                abs(lib).display(),
                abs(&input).display()
            ));
            format!(
                "\n[controller]   # a Bladed-style library, called on the CPU backend\nkind = \"dll\"\nlibrary = {}\ninput = {}\n",
                quoted(&abs(lib).display().to_string()),
                quoted(&abs(&input).display().to_string())
            )
        }
        (_, None) if opts.builtin_rosco => {
            let input = controller_input()?;
            // Read now, so that a mode gale does not implement is named at import.
            let ipc = crate::turbine::discon::read_discon(&input, true)?.ipc_ignored;
            notes.push(format!(
                "the controller is gale's built-in ROSCO with input {} ([controller] kind = \"rosco\", absolute path){}",
                abs(&input).display(),
                if ipc {
                    "; its individual pitch control (IPC_ControlMode) is left out, ignore_ipc = true: gale pitches the blades together"
                } else {
                    ""
                }
            ));
            format!(
                "\n[controller]   # ROSCO's algorithms in gale, CPU backend\nkind = \"rosco\"\ninput = {}\n{}",
                quoted(&abs(&input).display().to_string()),
                if ipc { "ignore_ipc = true\n" } else { "" }
            )
        }
        (Some(s), None) => {
            notes.push(controller_note(s)?);
            String::new()
        }
        (None, None) => String::new(),
    };

    let tower_path = first_path(&ed, &["TwrFile"])?
        .ok_or_else(|| ed.err("TwrFile", "names no tower file".into()))?;
    let blade_path = first_path(&ed, &["BldFile(1)", "BldFile1"])?
        .ok_or_else(|| ed.err("BldFile(1)", "names no blade file".into()))?;
    for k in ["BldFile(2)", "BldFile2", "BldFile(3)", "BldFile3"] {
        if ed.find(k).is_some() && ed.path(k)? != Some(blade_path.clone()) {
            return Err(ed.err(
                k,
                "gale models identical blades; this names another file than blade 1's".into(),
            ));
        }
    }
    let tower_text = read_text(&tower_path, "TwrFile", &ed)?;
    let blade_text = read_text(&blade_path, "BldFile(1)", &ed)?;
    let blade_src = Source {
        name: blade_path.display().to_string(),
        origin: blade_path.display().to_string(),
        text: blade_text,
    };
    let top = masses::tower_top(&ed, &geo, &blade_src)?;
    let blade_text = blade_src.text;
    let (tower_name, mut blade_name) = (base_name(&tower_path), base_name(&blade_path));
    if blade_name == tower_name {
        blade_name = format!("blade_{blade_name}");
    }
    notes.extend(masses::tower_damping_notes(&tower_path, &tower_text));

    let mut toml = String::new();
    let _ = writeln!(
        toml,
        "# Imported by `gale import` from {}; the notes of the import are in import-notes.md.",
        fst.origin
    );
    let _ = writeln!(
        toml,
        "name = {}",
        quoted(&format!("imported from {}", fst.origin))
    );
    let _ = writeln!(toml, "\n[rotor]");
    let _ = writeln!(toml, "blades = {}", geo.blades);
    let _ = writeln!(toml, "tip_radius_m = {}   # ED TipRad", num(geo.tip_radius));
    let _ = writeln!(toml, "hub_radius_m = {}   # ED HubRad", num(geo.hub_radius));
    let _ = writeln!(
        toml,
        "hub_height_m = {}   # ED TowerHt + Twr2Shft + OverHang sin(ShftTilt)",
        num(geo.hub_height)
    );
    let _ = writeln!(
        toml,
        "inertia_kg_m2 = {}   # ED HubIner + the blades' inertia about the shaft",
        num(top.rotor_inertia)
    );
    let _ = writeln!(toml, "blade_file = {}", quoted(BLADE_FILE));
    let _ = writeln!(toml, "airfoil_dir = \"airfoils\"");
    let _ = writeln!(
        toml,
        "shaft_tilt_deg = {}   # −ED ShftTilt",
        num(-geo.shft_tilt_deg)
    );
    let _ = writeln!(
        toml,
        "precone_deg = {}   # −ED PreCone",
        num(-geo.precone_deg)
    );
    let _ = writeln!(toml, "overhang_m = {}   # −ED OverHang", num(-geo.overhang));
    let _ = writeln!(toml, "hub_mass_kg = {}   # ED HubMass", num(geo.hub_mass));
    toml.push_str(&aero.rotor_keys);
    toml.push_str(&aero.tower_aero);
    let _ = writeln!(toml, "\n[drivetrain]");
    let _ = writeln!(
        toml,
        "gearbox_ratio = {}   # ED GBRatio",
        num(ed.number("GBRatio")?)
    );
    let _ = writeln!(
        toml,
        "gearbox_efficiency = {}   # ED GBoxEff",
        num(ed.number("GBoxEff")? / 100.0)
    );
    let _ = writeln!(
        toml,
        "generator_inertia_kg_m2 = {}   # ED GenIner",
        num(ed.number("GenIner")?)
    );
    let _ = writeln!(
        toml,
        "generator_efficiency = {}   # SrvD GenEff",
        num(gen_eff)
    );
    let _ = writeln!(
        toml,
        "torsional_stiffness_nm_rad = {}   # ED DTTorSpr",
        num(ed.number("DTTorSpr")?)
    );
    let _ = writeln!(
        toml,
        "torsional_damping_nms_rad = {}   # ED DTTorDmp",
        num(ed.number("DTTorDmp")?)
    );
    let _ = writeln!(toml, "\n[environment]");
    let _ = writeln!(toml, "air_density_kg_m3 = {}", num(aero.air_density));
    let _ = writeln!(toml, "speed_of_sound_m_s = {}", num(aero.speed_of_sound));
    toml.push_str(&aero.airfoil_ua);
    let _ = writeln!(toml, "\n[tower]");
    let _ = writeln!(toml, "file = {}", quoted(&tower_name));
    let _ = writeln!(toml, "format = \"elastodyn\"");
    let _ = writeln!(
        toml,
        "height_m = {}   # ED TowerHt − TowerBsHt",
        num(geo.tower_height)
    );
    let _ = writeln!(
        toml,
        "\n[tower_top]   # rotor, nacelle and yaw bearing from ED's masses"
    );
    let _ = writeln!(toml, "mass_kg = {}", num(top.mass));
    let _ = writeln!(
        toml,
        "cm_offset_m = [{}, {}, {}]",
        num(top.cm[0]),
        num(top.cm[1]),
        num(top.cm[2])
    );
    let _ = writeln!(
        toml,
        "inertia_kg_m2 = [{}, {}, {}]",
        num(top.inertia[0]),
        num(top.inertia[1]),
        num(top.inertia[2])
    );
    toml.push_str(&controller);
    let _ = writeln!(toml, "\n[blade_structure]");
    let _ = writeln!(toml, "file = {}", quoted(&blade_name));
    let _ = writeln!(toml, "format = \"elastodyn\"");

    let mut files = vec![
        ("turbine.toml".to_string(), toml),
        (BLADE_FILE.to_string(), aero.blade_csv),
    ];
    let mut sources = vec![
        ("turbine.toml".to_string(), fst.origin.clone()),
        (BLADE_FILE.to_string(), aero.blade_source),
        (tower_name.clone(), tower_path.display().to_string()),
        (blade_name.clone(), blade_path.display().to_string()),
    ];
    sources.extend(aero.airfoil_sources);
    files.extend(aero.airfoils);
    files.push((tower_name, tower_text));
    files.push((blade_name, blade_text));
    Ok(Import {
        files,
        sources,
        notes,
        spec,
    })
}

fn read_text(p: &Path, key: &str, by: &InputFile) -> Result<String, TurbineError> {
    std::fs::read(p)
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .map_err(|source| TurbineError::Io {
            path: format!("{} (named by {key} in {})", p.display(), by.origin),
            source,
        })
}

/// What ServoDyn's controller is, and that the import leaves it out.
fn controller_note(s: &InputFile) -> Result<String, TurbineError> {
    let pc = s.integer("PCMode")?;
    let vs = s.integer("VSContrl")?;
    Ok(if pc == 5 || vs == 5 {
        let lib = s.string("DLL_FileName").unwrap_or_default();
        let input = s.string("DLL_InFile").unwrap_or_default();
        format!(
            "{}: the controller is the library {lib:?} with input {input:?} (PCMode {pc}, VSContrl {vs}); turbine.toml has no [controller] section: add `[controller] kind = \"dll\"` with `library` (a Linux build, such as ROSCO's libdiscon.so) and `input` (its DISCON.IN), or the baseline controller's keys (docs/model.md), before `gale run`",
            s.origin
        )
    } else {
        format!(
            "{}: PCMode {pc}, VSContrl {vs}: ServoDyn's built-in controllers are not imported; turbine.toml has no [controller] section",
            s.origin
        )
    })
}
