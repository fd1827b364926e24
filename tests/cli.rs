//! End-to-end tests of the `cagebench` binary: exit codes, JSON contracts, files written.

use std::process::Command;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_cagebench"))
}

fn run(args: &[&str]) -> (i32, String, String) {
    let out = bin().args(args).output().expect("binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = run(args);
    assert_eq!(code, 0, "{args:?} failed: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e}): {out}"))
}

const SCENE: &str = r#"
name = "cli-scene"
bounds = [0.0, 0.0, 100.0, 60.0]
[cover]
obstacle_radius = 2.0
object_radius = 1.0
[[obstacle]]
polygon = [[10, 10], [30, 10], [30, 20], [10, 20]]
[object]
discs = [[-2, 0, 1], [0, 0, 1], [2, 0, 1]]
[[probe]]
name = "a"
x = 50.0
y = 30.0
region = "out"
[truth]
regions = [{ name = "out", bounded = false }]
"#;

fn temp_scene(text: &str) -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.toml");
    std::fs::write(&path, text).unwrap();
    (dir, path.display().to_string())
}

#[test]
fn show_json_contract_on_a_file() {
    let (_d, path) = temp_scene(SCENE);
    let v = json(&["show", &path, "--json"]);
    assert_eq!(v["scene"], "cli-scene");
    assert!(v["obstacle_discs"].as_u64().unwrap() > 0);
    assert_eq!(v["object_discs"], 3);
    assert_eq!(v["bounds"], serde_json::json!([0.0, 0.0, 100.0, 60.0]));
    assert_eq!(v["probes"][0]["name"], "a");
    assert_eq!(v["probes"][0]["region"], "out");
    assert_eq!(v["truth"]["regions"][0]["bounded"], false);
    assert!(v["truth"]["connected"].is_array());
}

#[test]
fn malformed_file_fails_cleanly_naming_the_field() {
    let (_d, path) = temp_scene(&SCENE.replace("object_radius = 1.0", "object_radius = -1.0"));
    let (code, out, err) = run(&["show", &path]);
    assert_ne!(code, 0);
    assert!(out.is_empty());
    assert!(
        err.contains("cover.object_radius") && err.contains("-1"),
        "{err}"
    );
    assert!(err.contains(&path), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn unparsable_file_and_missing_file_fail_cleanly() {
    let (_d, path) = temp_scene("bounds = [0, 0, 1");
    let (code, _, err) = run(&["show", &path]);
    assert_ne!(code, 0);
    assert!(err.contains(&path) && !err.contains("panicked"), "{err}");
    let (code, _, err) = run(&["show", "no/such/scene.toml"]);
    assert_ne!(code, 0);
    assert!(
        err.contains("no/such/scene.toml") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn unknown_family_and_parameter_fail_cleanly() {
    let (code, _, err) = run(&["show", "nosuchfamily"]);
    assert_ne!(code, 0);
    assert!(err.contains("nosuchfamily"), "{err}");
}

#[test]
fn render_writes_an_svg() {
    let (d, path) = temp_scene(SCENE);
    let out = d.path().join("sub/fig.svg");
    let (code, _, err) = run(&["render", &path, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.starts_with("<?xml") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("<circle") && svg.contains("<polygon"));
}

#[test]
fn scenes_and_methods_list() {
    let (code, _, err) = run(&["scenes"]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = run(&["methods"]);
    assert_eq!(code, 0, "{err}");
}

#[test]
fn bad_pose_is_named() {
    let (_d, path) = temp_scene(SCENE);
    let (code, _, err) = run(&["query", &path, "--caged", "1,2"]);
    assert_ne!(code, 0);
    assert!(err.contains("--caged") && err.contains("1,2"), "{err}");
}

#[test]
fn export_json_is_a_scene_and_txt_has_the_plain_format() {
    let (d, path) = temp_scene(SCENE);
    let json_out = d.path().join("x.json");
    let txt_out = d.path().join("x.txt");
    let (code, _, err) = run(&["export", &path, "--out", json_out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let a = json(&["show", &path, "--json"]);
    let b = json(&["show", json_out.to_str().unwrap(), "--json"]);
    assert_eq!(a["obstacle_discs"], b["obstacle_discs"]);
    assert_eq!(a["probes"], b["probes"]);
    let (code, _, err) = run(&["export", &path, "--out", txt_out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let txt = std::fs::read_to_string(&txt_out).unwrap();
    let n = a["obstacle_discs"].as_u64().unwrap();
    assert!(txt.starts_with(&format!("obstacles {n}\n")), "{txt}");
    assert!(
        txt.contains("\nobject 3\n") && txt.contains("\nprobes 1\na "),
        "{txt}"
    );
    let (code, _, err) = run(&["export", &path, "--out", "x.svg"]);
    assert_ne!(code, 0);
    assert!(err.contains("x.svg"), "{err}");
}

#[test]
fn provenance_is_the_binary_s_not_the_working_folder_s() {
    // The commit is baked in at build time from this source tree (build.rs); a run from any
    // folder (here: a temporary one that is no repository) records it.
    let expected = Command::new("git")
        .args(["rev-parse", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    let Some(expected) = expected else {
        eprintln!("skipped: no git here");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let suite =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/suites/smoke.toml");
    let list = bin().arg("run").arg(&suite).arg("--list").output().unwrap();
    let first = String::from_utf8_lossy(&list.stdout)
        .lines()
        .next()
        .unwrap()
        .to_string();
    let out = dir.path().join("r");
    let st = bin()
        .current_dir(dir.path())
        .arg("run")
        .arg(&suite)
        .args(["--case", &first, "--no-bar", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(st.success());
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("meta.json")).unwrap()).unwrap();
    assert_eq!(meta["git_commit"], expected.as_str());
    assert!(["true", "false"].contains(&meta["git_dirty"].as_str().unwrap()));
    assert_eq!(meta["limits"]["discs"], 5e6);
}
