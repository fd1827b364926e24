//! A mock method and a mock scene family for the harness tests: the harness must work with
//! any method behind the trait, so its tests do not depend on the real ones.
#![allow(dead_code)]

use cagebench::geometry::Pose;
use cagebench::harness::{FamilyInfo, Registry};
use cagebench::method::{
    ComponentInfo, Location, Method, ParamReader, ParamSpec, ParamValue, Params, Prepared,
    Solution, VolumeBounds,
};
use cagebench::scene::{parse_scene_toml, Scene, SceneSource};
use cagebench::{Error, Result};
use std::collections::BTreeMap;
use std::path::Path;

/// Scene `mock:kappa=K,R=R,seed=S`: probes a1, a2 in the bounded region `a` (x = 10, 20),
/// b1 in the unbounded region `b` (x = 70). The designed truth connects a and b iff
/// kappa >= 0 (an open passage). Object disc radius 1.
pub fn mock_scene(spec: &str) -> Result<Scene> {
    let (name, given) = cagebench::families::parse_spec(spec)?;
    if name != "mock" {
        return Err(Error::UnknownFamily {
            name,
            known: "mock".into(),
        });
    }
    let mut values: BTreeMap<String, String> = [("kappa", "-1"), ("R", "4"), ("seed", "0")]
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    for (k, v) in given {
        if !values.contains_key(&k) {
            return Err(Error::BadParameter {
                spec: spec.into(),
                key: k,
                value: v,
                reason: "unknown key".into(),
            });
        }
        values.insert(k, v);
    }
    let kappa: f64 = values["kappa"].parse().map_err(|_| Error::BadParameter {
        spec: spec.into(),
        key: "kappa".into(),
        value: values["kappa"].clone(),
        reason: "not a number".into(),
    })?;
    let connected = if kappa >= 0.0 {
        "connected = [[\"a\", \"b\"]]"
    } else {
        ""
    };
    let text = format!(
        r#"
name = "mock"
bounds = [0.0, 0.0, 100.0, 60.0]
[cover]
obstacle_radius = 2.0
object_radius = 1.0
[[obstacle]]
discs = [[50, 50, 3.0]]
[object]
discs = [[-2, 0, 1], [0, 0, 1], [2, 0, 1]]
[[probe]]
name = "a1"
x = 10.0
y = 20.0
region = "a"
[[probe]]
name = "a2"
x = 20.0
y = 20.0
region = "a"
[[probe]]
name = "b1"
x = 70.0
y = 20.0
region = "b"
[truth]
regions = [{{ name = "a", bounded = true }}, {{ name = "b", bounded = false }}]
{connected}
"#
    );
    let mut s = parse_scene_toml(&text, "mock.toml")?;
    s.name = format!("mock kappa={kappa}");
    s.source = SceneSource::Family {
        family: "mock".into(),
        params: values,
    };
    Ok(s)
}

/// Method `mock`: cuts the plane at x = `cut` (components 0 left, bounded, and 1 right).
/// With `eps_frac` it reads kappa from the scene name and separates only when
/// kappa < -2 eps_frac r (the corridor theory's line). `seed` is accepted and recorded.
pub struct MockMethod;

struct MockPrepared {
    cut: f64,
    split: bool,
    params: Params,
}

struct MockSolution {
    cut: f64,
    split: bool,
}

impl Method for MockMethod {
    fn name(&self) -> &'static str {
        "mock"
    }
    fn description(&self) -> &'static str {
        "test double"
    }
    fn parameters(&self) -> Vec<ParamSpec> {
        vec![
            ParamSpec {
                key: "cut",
                default: Some(ParamValue::Float(50.0)),
                doc: "x of the cut",
            },
            ParamSpec {
                key: "eps_frac",
                default: None,
                doc: "delta sweep",
            },
            ParamSpec {
                key: "seed",
                default: Some(ParamValue::Int(0)),
                doc: "seed",
            },
            ParamSpec {
                key: "fail",
                default: Some(ParamValue::Bool(false)),
                doc: "refuse",
            },
        ]
    }
    fn prepare(
        &self,
        scene: &Scene,
        given: &BTreeMap<String, String>,
    ) -> Result<Box<dyn Prepared>> {
        let r = ParamReader {
            method: "mock",
            given,
        };
        r.check_known(&self.parameters())?;
        if r.bool("fail")?.unwrap_or(false) {
            return Err(Error::Refused {
                method: "mock".into(),
                scene: scene.name.clone(),
                reason: "asked to fail".into(),
            });
        }
        let cut = r.f64("cut")?.unwrap_or(50.0);
        let mut params = Params::new();
        params.insert("cut".into(), ParamValue::Float(cut));
        params.insert(
            "seed".into(),
            ParamValue::Int(r.u64("seed")?.unwrap_or(0) as i64),
        );
        let mut split = true;
        if let Some(e) = r.f64("eps_frac")? {
            params.insert("eps_frac".into(), ParamValue::Float(e));
            let kappa: f64 = scene
                .name
                .trim_start_matches("mock kappa=")
                .parse()
                .unwrap_or(0.0);
            split = kappa < -2.0 * e * scene.object.min_radius();
        }
        Ok(Box::new(MockPrepared { cut, split, params }))
    }
}

impl Prepared for MockPrepared {
    fn resolved_params(&self) -> Params {
        self.params.clone()
    }
    fn build(self: Box<Self>, _threads: usize) -> Result<Box<dyn Solution>> {
        Ok(Box::new(MockSolution {
            cut: self.cut,
            split: self.split,
        }))
    }
}

impl Solution for MockSolution {
    fn locate(&self, pose: &Pose) -> Location {
        if self.split && pose.x < self.cut {
            Location::Component(0)
        } else {
            Location::Component(1)
        }
    }
    fn component(&self, id: usize) -> ComponentInfo {
        ComponentInfo { bounded: id == 0 }
    }
    fn volume_bounds(&self, id: usize) -> Option<VolumeBounds> {
        (id == 0).then_some(VolumeBounds {
            lower: 100.0,
            upper: 120.0 + self.cut,
        })
    }
    fn stage_timings(&self) -> Vec<(String, f64)> {
        vec![("cut".to_string(), 0.001)]
    }
    fn stats(&self) -> serde_json::Value {
        serde_json::json!({ "cut": self.cut })
    }
}

pub fn registry() -> Registry {
    Registry {
        methods: vec![Box::new(MockMethod)],
        families: vec![FamilyInfo {
            name: "mock".into(),
            keys: vec!["kappa".into(), "R".into(), "seed".into()],
        }],
        loader: Box::new(mock_scene),
    }
}

/// Writes a suite file into `dir` and returns its path.
pub fn write_suite(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p
}

pub const SUITE: &str = r#"
name = "mock-suite"
repeats = 3
[[scene]]
family = "mock"
grid = { R = ["15", "10", "4"] }
[[method]]
name = "mock"
grid = { eps_frac = ["0.30", "0.40"], cut = ["50", "200"] }
"#;

pub const DELTA: &str = r#"
name = "mock-delta"
timed = false
[[scene]]
family = "mock"
grid = { kappa = ["-2", "-1", "-0.5", "0.5"] }
[[method]]
name = "mock"
grid = { eps_frac = ["0.2", "0.4", "0.6"] }
"#;
