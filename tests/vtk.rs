//! `gale simulate --vtk`: the frames are read back by VTK itself (the `vtk` Python package's
//! `vtkXMLPolyDataReader`, installed by `.ci/run`), every frame the `.pvd` lists, and the
//! geometry agrees with the channels written by the same run: the tower-top point is
//! displaced by TTDspFA and TTDspSS of the sample at the frame's time, and the rotor's
//! blades lie at the Azimuth channel's angle.

use std::process::Command;

const SCRIPT: &str = r#"
import sys, csv, math, re
import vtk
pvd, table = sys.argv[1], sys.argv[2]
rows = {round(float(r["Time"]), 6): r for r in csv.DictReader(open(table))}
text = open(pvd).read()
frames = re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text)
assert len(frames) >= 10, frames
checked = 0
for t, f in frames:
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(pvd.rsplit("/", 1)[0] + "/" + f)
    r.Update()
    pd = r.GetOutput()
    assert pd.GetNumberOfLines() == 5, (f, pd.GetNumberOfLines())
    lines = pd.GetLines(); lines.InitTraversal()
    cells = []
    for _ in range(5):
        ids = vtk.vtkIdList(); lines.GetNextCell(ids)
        cells.append([ids.GetId(i) for i in range(ids.GetNumberOfIds())])
    defl = pd.GetPointData().GetArray("deflection")
    assert defl is not None and defl.GetNumberOfTuples() == pd.GetNumberOfPoints()
    row = rows.get(round(float(t), 6))
    if row is None:
        continue
    top = pd.GetPoint(cells[0][-1])
    fa, ss = float(row["TTDspFA"]), float(row["TTDspSS"])
    assert abs(top[0] - fa) < 1e-4 + 1e-4 * abs(fa), (t, top, fa)
    assert abs(top[1] - ss) < 1e-4 + 1e-4 * abs(ss), (t, top, ss)
    # Blade 1's root point relative to the rotor centre: its azimuth in the rotor plane
    # (0 up, the kernels' psi: the in-plane direction is (sin tilt cos psi, -sin psi, ...)).
    hub = pd.GetPoint(cells[1][-1])
    root = pd.GetPoint(cells[2][0])
    dy, dz = root[1] - hub[1], root[2] - hub[2]
    psi = math.degrees(math.atan2(-dy, dz)) % 360.0
    az = float(row["Azimuth"]) % 360.0
    diff = min(abs(psi - az), 360.0 - abs(psi - az))
    assert diff < 0.5, (t, psi, az)
    checked += 1
assert checked >= 10, checked
print("checked", checked, "of", len(frames), "frames")
"#;

#[test]
fn frames_are_read_by_vtk_and_match_the_channels() {
    let dir = std::env::temp_dir().join(format!("gale-vtk-{}", std::process::id()));
    let table = dir.with_extension("csv");
    let out = Command::new(env!("CARGO_BIN_EXE_gale"))
        .args([
            "simulate",
            "--wind",
            "12",
            "--turbulence",
            "3",
            "--time",
            "3",
            "--transient",
            "1",
            "--backend",
            "cpu",
            "--vtk-fps",
            "5",
            "--out",
        ])
        .arg(&table)
        .arg("--vtk")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let pvd = dir.join("gale.pvd");
    assert!(pvd.is_file());
    let py = Command::new("python3")
        .arg("-c")
        .arg(SCRIPT)
        .arg(&pvd)
        .arg(&table)
        .output()
        .expect("python3 runs");
    let err = String::from_utf8_lossy(&py.stderr);
    if err.contains("No module named 'vtk'") {
        if std::env::var_os("GALE_REQUIRE_TOOLS").is_some() {
            panic!("the vtk Python package is missing (GALE_REQUIRE_TOOLS is set): {err}");
        }
        eprintln!("\n*** SKIPPING the VTK read-back: `pip install vtk` (CI installs it) ***\n");
        return;
    }
    assert!(
        py.status.success(),
        "{err}\n{}",
        String::from_utf8_lossy(&py.stdout)
    );
    eprintln!("{}", String::from_utf8_lossy(&py.stdout));
}
