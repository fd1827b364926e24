//! `scenes` and `methods`: the scene families and the methods, with their parameters.

use super::{outln, print_json};
use crate::families::families;
use crate::solve::methods as all_methods;
use anyhow::Result;

#[derive(clap::Args, Clone)]
pub struct ListArgs {
    #[arg(long)]
    pub json: bool,
}

pub fn scenes(a: &ListArgs, out: &mut String) -> Result<i32> {
    let fams = families();
    if a.json {
        let v: Vec<serde_json::Value> = fams
            .iter()
            .map(|f| {
                serde_json::json!({
                    "name": f.name(),
                    "description": f.description(),
                    "parameters": f.parameters(),
                })
            })
            .collect();
        return print_json(out, &v);
    }
    for f in fams {
        outln!(out, "{}: {}", f.name(), f.description());
        for p in f.parameters() {
            outln!(out, "    {:<10} default {:<8} {}", p.key, p.default, p.doc);
        }
    }
    Ok(0)
}

pub fn methods(a: &ListArgs, out: &mut String) -> Result<i32> {
    let ms = all_methods();
    if a.json {
        let v: Vec<serde_json::Value> = ms
            .iter()
            .map(|m| {
                serde_json::json!({
                    "name": m.name(),
                    "description": m.description(),
                    "parameters": m.parameters(),
                })
            })
            .collect();
        return print_json(out, &v);
    }
    for m in ms {
        outln!(out, "{}: {}", m.name(), m.description());
        for p in m.parameters() {
            let d = p
                .default
                .map(|d| d.to_string())
                .unwrap_or_else(|| "(derived)".to_string());
            outln!(out, "    {:<12} default {:<10} {}", p.key, d, p.doc);
        }
    }
    Ok(0)
}
