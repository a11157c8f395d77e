//! Whole-FCS checks with hand-made sensor values: start-up states, rejected take-off
//! trigger, snapshot round trip.

use fmu_fcs::{Fcs, FcsMode, FcsParams, FlightState, Sensors, mission};
use snapshot::{Reader, Snapshot};
use std::path::Path;

fn fcs(params: FcsParams) -> Fcs {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../missions/city-pair.toml");
    Fcs::new(&mission::load(&path).unwrap(), params)
}

fn at_gate(f: &Fcs) -> Sensors {
    Sensors {
        lat: f.traj.departure.lat,
        lon: f.traj.departure.lon,
        h: f.traj.runway.elevation,
        psi: f.traj.departure_course,
        track: f.traj.departure_course,
        wow: true,
        ..Default::default()
    }
}

#[test]
fn parked_then_taxi_by_the_clock() {
    let mut f = fcs(FcsParams::default());
    let s = at_gate(&f);
    f.initialise(&s);
    f.step(&s, 0.02);
    assert_eq!(f.state(), FlightState::RU);
    assert_eq!(f.commands().brake_left, 1.0);
    for _ in 0..(901.0 / 0.02) as usize {
        f.step(&s, 0.02);
    }
    assert_eq!(f.state(), FlightState::TA);
    for _ in 0..(100.0 / 0.02) as usize {
        f.step(&s, 0.02);
    }
    assert!(f.commands().throttle[0] > 0.0, "taxi asks for thrust");
    assert!(f.guidance().v_cmd > 0.0);
}

#[test]
fn rejected_takeoff_above_decision_speed() {
    let params = FcsParams {
        mode: FcsMode::RejectedTakeoff,
        ..Default::default()
    };
    let mut f = fcs(params);
    let mut s = at_gate(&f);
    s.gs = 30.0;
    s.cas = 30.0;
    s.tas = 30.0;
    f.initialise(&s);
    // Force the plan to the take-off segment: the aircraft is rolling.
    f.st.tracker.t_ref = f.traj.start_of(fmu_fcs::mission::PhaseKind::Takeoff);
    f.step(&s, 0.02);
    assert_eq!(f.state(), FlightState::TO);
    assert!(f.commands().throttle[0] > 0.0);
    s.gs = params.decision_speed + 1.0;
    s.cas = s.gs;
    f.step(&s, 0.02);
    assert!(f.st.rto);
    for _ in 0..200 {
        f.step(&s, 0.02);
    }
    let c = f.commands();
    assert_eq!(c.throttle[0], 0.0);
    assert!(c.brake_left > 0.95 && c.reverse[0] > 0.9);
    // Stop: the mission ends.
    s.gs = 0.0;
    s.cas = 0.0;
    s.tas = 0.0;
    for _ in 0..100 {
        f.step(&s, 0.02);
    }
    assert!(f.finished());
}

#[test]
fn snapshot_round_trip_continues_bit_exactly() {
    let mut a = fcs(FcsParams::default());
    let s = at_gate(&a);
    a.initialise(&s);
    for _ in 0..100 {
        a.step(&s, 0.02);
    }
    let mut bytes = Vec::new();
    a.save(&mut bytes);
    let mut b = fcs(FcsParams::default());
    b.load(&mut Reader::new(&bytes)).unwrap();
    for _ in 0..100 {
        a.step(&s, 0.02);
        b.step(&s, 0.02);
    }
    assert_eq!(a.commands(), b.commands());
    assert_eq!(a.guidance(), b.guidance());
}
