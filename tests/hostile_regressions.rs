//! Inputs that once crashed a reader (abort on allocation, index out of bounds, a leaked
//! internal marker) or ran for minutes, each now refused with a message naming the file or
//! spec, the field and how to raise the limit. Run under the default limits
//! ([`cagebench::limits`]); the seeded mutation fuzzing is in `tests/hostile_inputs.rs`.

use cagebench::families::load_scene;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

fn write(dir: &Path, name: &str, text: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The error of a load that must fail.
fn refused(what: &str, load: impl FnOnce() -> Result<String, String>) -> String {
    match catch_unwind(AssertUnwindSafe(load)) {
        Ok(Ok(s)) => panic!("{what}: accepted ({s}), expected a refusal"),
        Ok(Err(e)) => e,
        Err(_) => panic!("{what}: panicked"),
    }
}

fn scene_err(p: &Path) -> String {
    let spec = p.display().to_string();
    refused(&spec.clone(), || {
        load_scene(&spec).map(|s| s.name).map_err(|e| e.to_string())
    })
}

const BASE_SCENE: &str = r#"
name = "hostile"
bounds = [0.0, 0.0, 100.0, 60.0]
[cover]
obstacle_radius = 2.0
object_radius = 1.0
[[obstacle]]
polygon = [[10, 10], [30, 10], [30, 20], [10, 20]]
[object]
discs = [[-2, 0, 1], [0, 0, 1], [2, 0, 1]]
"#;

#[test]
fn inputs_that_once_crashed_or_hung_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // Family specs that aborted on allocation or ran for minutes.
    for spec in [
        "paper:R=1e-300",
        "paper:R=0.01",
        "ring:r=0.000001",
        "ring:inner=1e12",
    ] {
        let e = refused(spec, || {
            load_scene(spec).map(|s| s.name).map_err(|e| e.to_string())
        });
        assert!(e.contains("--limit"), "{spec}: {e}");
    }
    // Scene files: bounds of 1e300 (tol = inf), an obstacle radius of 1e-7, a polygon
    // coordinate of 1e300.
    let cases = [
        (
            "bounds.toml",
            BASE_SCENE.replace("100.0, 60.0]", "1e300, 60.0]"),
            "coordinate",
        ),
        (
            "radius.toml",
            BASE_SCENE.replace("obstacle_radius = 2.0", "obstacle_radius = 1e-7"),
            "discs",
        ),
        (
            "coord.toml",
            BASE_SCENE.replace("[30, 20]", "[1e300, 20]"),
            "coordinate",
        ),
    ];
    for (name, text, key) in cases {
        let p = write(d, name, text.as_bytes());
        let e = scene_err(&p);
        assert!(e.contains(name) && e.contains(key), "{name}: {e}");
    }
    // A folder given as SCENE.
    let e = scene_err(d);
    assert!(e.contains("is a folder"), "{e}");
    // Exported JSON: cover counts whose sum wraps past usize; a number past f64.
    let json = cagebench::interop::export::export_json(&load_scene("paper:R=10").unwrap()).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let n_discs = v["obstacles"]["discs"].as_array().unwrap().len() as u64;
    let c1 = v["obstacles"]["cover_counts"][1].as_u64().unwrap();
    v["obstacles"]["cover_counts"][0] = serde_json::json!(u64::MAX);
    v["obstacles"]["cover_counts"][1] = serde_json::json!(c1 + 1 + n_discs);
    let p = write(d, "counts.json", v.to_string().as_bytes());
    let e = scene_err(&p);
    assert!(
        e.contains("counts.json") && e.contains("cover_counts"),
        "{e}"
    );
    let p = write(
        d,
        "huge.json",
        json.replacen("\"obstacle_radius\": 10.0", "\"obstacle_radius\": 1e400", 1)
            .as_bytes(),
    );
    let e = scene_err(&p);
    assert!(
        e.contains("huge.json") && e.contains("1e400") && !e.contains('\u{1}'),
        "{e}"
    );
    // A suite grid of 1.6e8 cases.
    let values: Vec<String> = (0..400).map(|k| format!("\"{k}\"")).collect();
    let grid = values.join(", ");
    let suite = format!(
        "name = \"big\"\n[[scene]]\nfamily = \"ring\"\ngrid = {{ seed = [{grid}], gap = [{grid}] }}\n[[method]]\nname = \"slice\"\ngrid = {{ eps_frac = [{}] }}\n",
        (1..=1000).map(|k| format!("\"{}\"", 0.1 + k as f64 * 1e-4)).collect::<Vec<_>>().join(", ")
    );
    let p = write(d, "big.toml", suite.as_bytes());
    let e = refused("suite", || {
        cagebench::harness::run::list_cases(&p, None, &cagebench::harness::Registry::standard())
            .map(|c| c.len().to_string())
            .map_err(|e| e.to_string())
    });
    assert!(e.contains("cases") && e.contains("--limit"), "{e}");
}

#[test]
fn collada_files_that_once_crashed_are_refused() {
    let fx = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures");
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for f in ["planar.cfg", "planar_robot.dae", "planar_world.dae"] {
        std::fs::copy(fx.join("ompl").join(f), d.join(f)).unwrap();
    }
    // Found by the seeded fuzzing (tests/hostile_inputs.rs, seed 7): a `<p>` index that wraps
    // to 2^64 - 3 after the offset arithmetic (index out of bounds before).
    std::fs::copy(
        fx.join("hostile/p_index_world.dae"),
        d.join("planar_world.dae"),
    )
    .unwrap();
    let e = scene_err(&d.join("planar.cfg"));
    assert!(e.contains("planar_world.dae"), "{e}");
    // A world box 1e5 wide (an abort on allocation before): refused by the cover limit.
    let world = std::fs::read_to_string(fx.join("ompl/planar_world.dae")).unwrap();
    assert!(world.contains("<unit name=\"meter\" meter=\"1\"/>"));
    let wide = world.replace(
        "<unit name=\"meter\" meter=\"1\"/>",
        "<unit meter=\"10000\"/>",
    );
    std::fs::write(d.join("planar_world.dae"), wide).unwrap();
    let e = scene_err(&d.join("planar.cfg"));
    assert!(
        e.contains("planar.cfg") && e.contains("--limit discs"),
        "{e}"
    );
    // 30000 nested <node> elements (a stack overflow before).
    let deep = world.replacen("<node", &format!("{}<node", "<node>".repeat(30000)), 1);
    let deep = deep.replacen("</node>", &format!("</node>{}", "</node>".repeat(30000)), 1);
    std::fs::write(d.join("planar_world.dae"), deep).unwrap();
    let e = scene_err(&d.join("planar.cfg"));
    assert!(e.contains("planar_world.dae") && e.contains("deep"), "{e}");
}
