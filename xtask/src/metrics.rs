//! Use-case metrics added to `<scenario>.summary.json` under `"metrics"`.

use master::{MetricsHook, RunReport};
use serde_json::{Map, Value as Json};

/// The metrics hook for a scenario, if the scenario has use-case metrics.
pub fn hook(name: &str) -> Option<MetricsHook> {
    match name {
        n if n.starts_with("oscillator") => Some(Box::new(|r: &RunReport| oscillator(r, false))),
        "twomass-crosscheck" => Some(Box::new(|r: &RunReport| oscillator(r, true))),
        n if n.starts_with("cruise-turn") => Some(Box::new(cruise_turn)),
        n if n.starts_with("force-fight") => Some(Box::new(force_fight)),
        n if n.starts_with("rto") => Some(Box::new(rto)),
        n if n.starts_with("autoland") => Some(Box::new(autoland)),
        n if n.starts_with("city-pair") => Some(Box::new(city_pair)),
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
            (
                0.5 * (t.sin() + (w2 * t).sin() / w2),
                0.5 * (t.sin() - (w2 * t).sin() / w2),
            )
        } else {
            // x(0) = (1, 0), v(0) = 0: x1 = (cos t + cos √3 t)/2, x2 = (cos t − cos √3 t)/2.
            (
                0.5 * (t.cos() + (w2 * t).cos()),
                0.5 * (t.cos() - (w2 * t).cos()),
            )
        };
        err = err.max((x1[i] - a).abs()).max((x2[i] - b).abs());
    }
    m.insert("max_error_vs_analytic_m".into(), Json::from(err));
    m
}

// ---- use cases of the aircraft simulator ---------------------------------------------------
//
// Column names are those of the scenarios' [output] sections (instances `airframe`, `fcs`,
// `actuators`, `gear` of scenarios/aircraft-system.toml). A metric whose columns were not
// recorded is left out.

const FT: f64 = 0.3048;
const KT: f64 = 1852.0 / 3600.0;

fn col(r: &RunReport, name: &str) -> Option<Vec<f64>> {
    r.series.column(name)
}

fn num(x: f64) -> Json {
    serde_json::Number::from_f64(x).map_or(Json::Null, Json::Number)
}

fn wrap_pi(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    (a + std::f64::consts::PI).rem_euclid(t) - std::f64::consts::PI
}

fn max_abs(x: &[f64]) -> f64 {
    x.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

/// Course-change manoeuvre: final course error, the largest course error once the new course
/// was first reached within 1 deg, capture time, altitude deviation from the initial
/// altitude, largest roll.
fn course_metrics(r: &RunReport, m: &mut Map<String, Json>) {
    let (Some(track), Some(chi), Some(h), Some(phi)) = (
        col(r, "airframe.nav.track"),
        col(r, "fcs.fms.chi_cmd"),
        col(r, "airframe.nav.h"),
        col(r, "airframe.att.phi"),
    ) else {
        return;
    };
    let n = track.len();
    if n == 0 {
        return;
    }
    let err: Vec<f64> = (0..n).map(|i| wrap_pi(track[i] - chi[i]).abs()).collect();
    m.insert(
        "final_course_error_deg".into(),
        num(err[n - 1].to_degrees()),
    );
    // The course command steps at the turn: capture = first time after the last command
    // change at which the error is below 1 deg.
    let last_change = (1..n).rev().find(|&i| (chi[i] - chi[i - 1]).abs() > 1e-9);
    if let Some(k) = last_change
        && let Some(c) = (k..n).find(|&i| err[i] < 1f64.to_radians())
    {
        m.insert(
            "course_capture_time_s".into(),
            num(r.series.time[c] - r.series.time[k]),
        );
        m.insert(
            "max_course_error_after_capture_deg".into(),
            num(err[c..].iter().fold(0.0_f64, |a, &b| a.max(b)).to_degrees()),
        );
    }
    let h0 = h[0];
    let dh = h.iter().fold(0.0_f64, |a, &b| a.max((b - h0).abs()));
    m.insert("max_altitude_deviation_ft".into(), num(dh / FT));
    m.insert("max_roll_deg".into(), num(max_abs(&phi).to_degrees()));
    if let Some(psi) = col(r, "airframe.att.psi") {
        m.insert("final_heading_deg".into(), num(psi[n - 1].to_degrees()));
    }
}

/// `cruise-turn`.
fn cruise_turn(r: &RunReport) -> Map<String, Json> {
    let mut m = Map::new();
    course_metrics(r, &mut m);
    m
}

/// `force-fight-*`: the course-change metrics and the largest aileron twisting moment
/// (EMA 2 deviation or failure case `ff.case`).
fn force_fight(r: &RunReport) -> Map<String, Json> {
    let mut m = Map::new();
    course_metrics(r, &mut m);
    if let Some(t) = col(r, "actuators.aileron.twist_moment") {
        m.insert("max_twist_moment_Nm".into(), num(max_abs(&t)));
        if let Some(&last) = t.last() {
            m.insert("final_twist_moment_Nm".into(), num(last));
        }
    }
    if let Some(d) = col(r, "actuators.surface.aileron.right") {
        m.insert(
            "max_right_aileron_deg".into(),
            num(max_abs(&d).to_degrees()),
        );
    }
    m
}

/// Ground-speed derivative over a centred window of about `w` seconds.
fn derivative(t: &[f64], x: &[f64], w: f64) -> Vec<f64> {
    let n = t.len();
    let mut d = vec![0.0; n];
    let mut lo = 0;
    let mut hi = 0;
    for i in 0..n {
        while t[i] - t[lo] > w / 2.0 {
            lo += 1;
        }
        while hi + 1 < n && t[hi + 1] - t[i] <= w / 2.0 {
            hi += 1;
        }
        if hi > lo {
            d[i] = (x[hi] - x[lo]) / (t[hi] - t[lo]);
        }
    }
    d
}

/// `rto`: abort speed (ground speed when the brakes came on), distance from brake release
/// (acceleration included) to the stop, largest lateral deviation and deceleration.
fn rto(r: &RunReport) -> Map<String, Json> {
    let mut m = Map::new();
    let t = &r.series.time;
    let (Some(x), Some(y), Some(gs), Some(brake)) = (
        col(r, "airframe.kin.rwy.x"),
        col(r, "airframe.kin.rwy.y"),
        col(r, "airframe.nav.gs"),
        col(r, "fcs.brake.left"),
    ) else {
        return m;
    };
    let n = t.len();
    if n < 2 {
        return m;
    }
    // Brake release: the parking brake comes off (first sample with brake < 0.5).
    let Some(rel) = (0..n).find(|&i| brake[i] < 0.5) else {
        return m;
    };
    // Abort: the brakes come on again once rolling.
    if let Some(ab) = (rel..n).find(|&i| brake[i] > 0.05 && gs[i] > 5.0) {
        // The FCS saw the speed of the previous tick: report the largest speed at the abort.
        let v = gs[ab.saturating_sub(1)..=ab]
            .iter()
            .fold(0.0_f64, |a, &b| a.max(b));
        m.insert("decision_speed_kt".into(), num(v / KT));
        m.insert("abort_time_s".into(), num(t[ab]));
        m.insert("abort_distance_m".into(), num(x[ab] - x[rel]));
        m.insert("max_ground_speed_kt".into(), num(max_abs(&gs) / KT));
    }
    m.insert("brake_release_time_s".into(), num(t[rel]));
    m.insert("stop_distance_m".into(), num(x[n - 1] - x[rel]));
    m.insert("final_ground_speed_mps".into(), num(gs[n - 1]));
    m.insert("max_lateral_deviation_m".into(), num(max_abs(&y[rel..])));
    let a = derivative(t, &gs, 0.5);
    m.insert(
        "max_deceleration_mps2".into(),
        num(a.iter().fold(0.0_f64, |acc, &v| acc.max(-v))),
    );
    m.insert("stop_time_s".into(), num(t[n - 1]));
    m
}

/// Touchdown (first weight on wheels after being airborne) and rollout metrics, in the
/// airframe's runway frame (CG position; x from the threshold along the runway, y right).
fn touchdown_metrics(r: &RunReport, m: &mut Map<String, Json>) {
    let t = &r.series.time;
    let (Some(wow), Some(x), Some(y), Some(vd), Some(theta)) = (
        col(r, "gear.gear.wow"),
        col(r, "airframe.kin.rwy.x"),
        col(r, "airframe.kin.rwy.y"),
        col(r, "airframe.nav.vd"),
        col(r, "airframe.kin.rwy.theta"),
    ) else {
        return;
    };
    let n = t.len();
    let Some(air) = (0..n).find(|&i| wow[i] < 0.5) else {
        return;
    };
    let Some(td) = (air..n).find(|&i| wow[i] > 0.5) else {
        m.insert("touchdown".into(), Json::Bool(false));
        return;
    };
    // The debounced WOW lags the contact by its on-delay: take the largest sink rate of the
    // last 0.5 s before it (at least the two samples before it when the output is sparse).
    let dt_out = if td > 0 { t[td] - t[td - 1] } else { 0.0 };
    let t0 = t[td] - 0.5_f64.max(2.0 * dt_out);
    let sink = (air..=td)
        .filter(|&i| t[i] >= t0)
        .map(|i| vd[i])
        .fold(f64::MIN, f64::max);
    m.insert("touchdown".into(), Json::Bool(true));
    m.insert("touchdown_time_s".into(), num(t[td]));
    m.insert("touchdown_sink_rate_mps".into(), num(sink));
    m.insert("touchdown_distance_from_threshold_m".into(), num(x[td]));
    m.insert("touchdown_lateral_offset_m".into(), num(y[td]));
    m.insert("touchdown_pitch_deg".into(), num(theta[td].to_degrees()));
    if let Some(gs) = col(r, "airframe.nav.gs") {
        m.insert("touchdown_ground_speed_kt".into(), num(gs[td] / KT));
        m.insert("final_ground_speed_mps".into(), num(gs[n - 1]));
    }
    m.insert(
        "max_rollout_lateral_deviation_m".into(),
        num(max_abs(&y[td..])),
    );
    m.insert("stop_distance_from_threshold_m".into(), num(x[n - 1]));
    m.insert("final_lateral_offset_m".into(), num(y[n - 1]));
}

/// `autoland`.
fn autoland(r: &RunReport) -> Map<String, Json> {
    let mut m = Map::new();
    touchdown_metrics(r, &mut m);
    if let Some(s) = col(r, "fcs.fms.state") {
        m.insert("flight_states".into(), state_sequence(&r.series.time, &s));
    }
    m
}

const STATE_NAMES: [&str; 9] = ["UN", "RU", "TA", "TO", "CL", "CR", "DE", "AP", "LD"];

/// The flight-state sequence with entry times: `[["RU", 0.0], ["TA", 900.0], ...]`.
fn state_sequence(t: &[f64], s: &[f64]) -> Json {
    let mut seq = Vec::new();
    let mut prev = f64::NAN;
    for (i, &v) in s.iter().enumerate() {
        if v != prev {
            let name = STATE_NAMES
                .get((v as usize).wrapping_sub(1))
                .copied()
                .unwrap_or("?");
            seq.push(Json::Array(vec![Json::from(name), num(t[i])]));
            prev = v;
        }
    }
    Json::Array(seq)
}

/// `city-pair`: block time, fuel, flight states, cruise tracking errors, touchdown.
fn city_pair(r: &RunReport) -> Map<String, Json> {
    let mut m = Map::new();
    let t = &r.series.time;
    let n = t.len();
    if n == 0 {
        return m;
    }
    m.insert("block_time_s".into(), num(t[n - 1] - t[0]));
    if let Some(f) = col(r, "airframe.fuel.mass") {
        m.insert("fuel_burned_kg".into(), num(f[0] - f[n - 1]));
    }
    if let Some(s) = col(r, "fcs.fms.state") {
        m.insert("flight_states".into(), state_sequence(t, &s));
        let cr: Vec<usize> = (0..n).filter(|&i| s[i] == 6.0).collect();
        if let (Some(h), Some(hc)) = (col(r, "airframe.nav.h"), col(r, "fcs.fms.h_cmd")) {
            let e = cr.iter().fold(0.0_f64, |a, &i| a.max((h[i] - hc[i]).abs()));
            m.insert("max_cruise_altitude_error_ft".into(), num(e / FT));
        }
        if let (Some(v), Some(vc)) = (col(r, "airframe.air.tas"), col(r, "fcs.fms.v_cmd")) {
            let e = cr.iter().fold(0.0_f64, |a, &i| a.max((v[i] - vc[i]).abs()));
            m.insert("max_cruise_speed_error_kt".into(), num(e / KT));
        }
        m.insert(
            "cruise_time_s".into(),
            num(cr.len() as f64 * (t[n - 1] - t[0]) / (n.max(2) - 1) as f64),
        );
    }
    touchdown_metrics(r, &mut m);
    if let Some(y) = col(r, "airframe.kin.rwy.y") {
        m.insert("landing_runway_lateral_offset_m".into(), num(y[n - 1]));
    }
    if let Some(fin) = col(r, "fcs.fms.finished") {
        m.insert("finished".into(), Json::Bool(fin[n - 1] > 0.5));
    }
    m
}
