//! Use-case metrics added to `<scenario>.summary.json` under `"metrics"`.

use master::{MetricsHook, RunReport};
use serde_json::{Map, Value as Json};

/// The metrics hook for a scenario, if the scenario has use-case metrics.
pub fn hook(name: &str) -> Option<MetricsHook> {
    match name {
        n if n.starts_with("oscillator") => Some(Box::new(|r: &RunReport| oscillator(r, false))),
        "twomass-crosscheck" => Some(Box::new(|r: &RunReport| oscillator(r, true))),
        _ => None,
    }
}

/// Two-mass oscillator: the largest deviation from the analytic modal solution
/// (m1 = m2 = 1, k1 = k2 = kc = 1 in the shipped scenarios: modes ω = 1 and √3).
/// `moving`: x(0) = 0, v1(0) = 1 (the cross-check scenario) instead of x1(0) = 1, v(0) = 0.
fn oscillator(r: &RunReport, moving: bool) -> Map<String, Json> {
    let mut m = Map::new();
    let (Some(x1), Some(x2)) = (r.series.column("mass.x"), r.series.column("spring.x")) else {
        return m;
    };
    let w2 = 3f64.sqrt();
    let mut err: f64 = 0.0;
    for (i, &t) in r.series.time.iter().enumerate() {
        let (a, b) = if moving {
            // x(0) = 0, v(0) = (1, 0): x1 = (sin t + sin(√3 t)/√3)/2, x2 = (sin t − sin(√3 t)/√3)/2.
            (0.5 * (t.sin() + (w2 * t).sin() / w2), 0.5 * (t.sin() - (w2 * t).sin() / w2))
        } else {
            // x(0) = (1, 0), v(0) = 0: x1 = (cos t + cos √3 t)/2, x2 = (cos t − cos √3 t)/2.
            (0.5 * (t.cos() + (w2 * t).cos()), 0.5 * (t.cos() - (w2 * t).cos()))
        };
        err = err.max((x1[i] - a).abs()).max((x2[i] - b).abs());
    }
    m.insert("max_error_vs_analytic_m".into(), Json::from(err));
    m
}
