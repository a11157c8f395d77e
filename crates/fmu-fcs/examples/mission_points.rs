//! Prints the planned transition points of a mission file (departure point, course, time
//! and along-track distance of every segment start), e.g. to place the aircraft of a
//! scenario: `cargo run -p fmu-fcs --example mission_points -- missions/rto.toml`.
fn main() {
    let Some(path) = std::env::args().nth(1) else {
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
    println!(
        "touchdown t = {:.1} s, s = {:.1} m; threshold s = {:.1} m; end t = {:.1} s",
        t.touchdown_time, t.touchdown_s, t.threshold_s, t.end_time
    );
}
