//! Prints the planned transition points of a mission file (departure point, course, time
//! and along-track distance of every segment start), e.g. to place the aircraft of a
//! scenario: `cargo run -p fmu-fcs --example mission_points -- missions/rto.toml`.
//! With `--at <t>` it also prints the planned state at plan time `t` (s): position,
//! course, altitude above the ellipsoid and speed (to start a scenario mid-mission).
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let at: Option<f64> = args
        .iter()
        .position(|a| a == "--at")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok());
    let Some(path) = args.get(1).cloned() else {
        eprintln!("usage: mission_points <mission.toml>");
        std::process::exit(2);
    };
    let m = match fmu_fcs::mission::load(std::path::Path::new(&path)) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let t = fmu_fcs::trajectory::Trajectory::new(&m);
    println!(
        "departure {:.9} {:.9} deg, course {:.6} deg",
        t.departure.lat.to_degrees(),
        t.departure.lon.to_degrees(),
        t.departure_course.to_degrees()
    );
    for s in &t.segments {
        println!(
            "{:>20} start t = {:8.1} s, s = {:10.1} m, at {:.9} {:.9} deg, course {:.6} deg, h {:.1}..{:.1} m, v {:.2}..{:.2} m/s",
            s.name,
            s.start.time,
            s.start.s,
            s.start.pos.lat.to_degrees(),
            s.start.pos.lon.to_degrees(),
            s.start.course.to_degrees(),
            s.h.0,
            s.h.1,
            s.v.0,
            s.v.1
        );
    }
    if let Some(t_at) = at {
        let s_at = t.s_at(t_at);
        let p = t.position_at(s_at);
        let r = t.reference(t_at, s_at);
        println!(
            "at t = {t_at} s: s = {s_at:.1} m, lat {} rad ({:.9} deg), lon {} rad ({:.9} deg), course {} rad ({:.6} deg), alt {:.2} m, v {:.3} m/s, h_dot {:.3} m/s, phase {:?}",
            p.lat,
            p.lat.to_degrees(),
            p.lon,
            p.lon.to_degrees(),
            r.chi,
            r.chi.to_degrees(),
            r.alt,
            r.v,
            r.h_dot,
            r.kind
        );
    }
    println!(
        "touchdown t = {:.1} s, s = {:.1} m; threshold s = {:.1} m; end t = {:.1} s",
        t.touchdown_time, t.touchdown_s, t.threshold_s, t.end_time
    );
}
