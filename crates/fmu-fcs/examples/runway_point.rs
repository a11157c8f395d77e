//! Prints the geodetic position (rad and deg, height above the ellipsoid) of a point given in
//! a runway frame, e.g. the start of a final approach for a scenario:
//! `cargo run -p fmu-fcs --example runway_point -- <thr lat deg> <thr lon deg> <elev m>
//! <heading deg> <x m> <y m> <z m>` (x along the landing direction from the threshold,
//! y right, z down).
use environment::Vec3;
use environment::runway::Runway;

fn main() {
    let a: Vec<f64> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("numbers"))
        .collect();
    if a.len() != 7 {
        eprintln!("usage: runway_point <lat deg> <lon deg> <elev m> <heading deg> <x> <y> <z>");
        std::process::exit(2);
    }
    let rw = Runway::from_deg(a[0], a[1], a[2], a[3], 4000.0, 60.0);
    let g = rw.frame().runway_to_geodetic(Vec3::new(a[4], a[5], a[6]));
    println!(
        "lat {} rad ({:.9} deg), lon {} rad ({:.9} deg), h {:.3} m",
        g.lat,
        g.lat.to_degrees(),
        g.lon,
        g.lon.to_degrees(),
        g.h
    );
}
