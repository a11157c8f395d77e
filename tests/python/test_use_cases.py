"""The paper's five use cases flown closed loop by the four FMUs through our master
(`cargo xtask run <scenario>`), each judged against the paper's figures or the aims stated
in its scenario file. The FMUs must be packaged (`cargo xtask test` does it first).

The numbers come from the run's summary.json (`metrics`, computed by xtask/src/metrics.rs
from the CSV); docs/validation.md lists the measured values."""
import csv
import json
import math
import pathlib
import subprocess
import tempfile

import pytest

from conftest import FMU_DIR, ROOT

KT = 0.514444
FT = 0.3048


def run(scenario, name=None):
    """Run a scenario (a name in scenarios/ or a file path); `name` is its `name` field when
    that differs from `scenario`."""
    name = name or scenario
    out = pathlib.Path(tempfile.mkdtemp(prefix=f"uc-{name}-"))
    subprocess.run(["cargo", "xtask", "run", str(scenario), "--no-package", "--out", str(out)],
                   cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    summary = json.loads((out / f"{name}.summary.json").read_text())
    return out, summary


def states(summary):
    return [s for s, _ in summary["metrics"]["flight_states"]]


def is_subsequence(sub, seq):
    it = iter(seq)
    return all(any(x == y for y in it) for x in sub)


@pytest.fixture(scope="module")
def cruise_turn():
    return run("cruise-turn")


def test_cruise_turn_holds_course_altitude_and_bank_limit(cruise_turn):
    _, s = cruise_turn
    m = s["metrics"]
    assert s["status"] == "completed"
    # Aims of scenarios/cruise-turn.toml: new course within 1 deg, altitude within 100 ft,
    # bank within the autopilot's 45 deg limit (paper §5.1).
    assert abs(m["final_course_error_deg"]) < 1.0
    assert m["max_course_error_after_capture_deg"] <= 1.0
    assert m["max_altitude_deviation_ft"] < 100.0
    assert m["max_roll_deg"] < 45.5
    assert abs(m["final_heading_deg"] - 45.0) < 1.0


@pytest.fixture(scope="module")
def force_fight():
    return run("force-fight")


def test_force_fight_trends_match_the_paper(force_fight):
    _, s = force_fight
    cases = s["metrics"]["cases"]
    for name in ["none", "gain", "delay", "offset", "stuck", "runaway-up", "runaway-down"]:
        assert cases[name]["status"] == "completed", name
        # The autopilot still completes the 45 deg course change with the deviated EMA2.
        assert abs(cases[name]["final_course_error_deg"]) < 1.0, name
    none, gain, delay, offset = (cases[k] for k in ["none", "gain", "delay", "offset"])
    # Identical EMAs do not twist the aileron.
    assert none["max_twist_moment_Nm"] < 1e-6
    # Paper §5.1, Figure 7: every deviation twists the surface while the actuators move...
    for c in (gain, delay, offset):
        assert c["max_twist_moment_Nm"] > 10.0
    # ...the time delay's moment vanishes once the new course is held (no control activity)...
    assert abs(delay["final_twist_moment_Nm"]) < 0.01 * delay["max_twist_moment_Nm"]
    # ...and the rod offset leaves a large, persisting twist: the largest of the three.
    assert abs(offset["final_twist_moment_Nm"]) > 0.9 * offset["max_twist_moment_Nm"]
    assert offset["max_twist_moment_Nm"] > max(gain["max_twist_moment_Nm"], delay["max_twist_moment_Nm"])
    # Runaways drive the surface into opposite stops: twists of opposite sign.
    assert cases["runaway-up"]["final_twist_moment_Nm"] * cases["runaway-down"]["final_twist_moment_Nm"] < 0


@pytest.fixture(scope="module")
def rto():
    return run("rto")


def test_rejected_takeoff_stops_near_the_papers_distance(rto):
    _, s = rto
    m = s["metrics"]
    assert s["status"] == "stopped"
    assert m["final_ground_speed_mps"] < 0.1
    # The abort happens at the decision speed (100 kt ground speed, FCS default).
    assert abs(m["decision_speed_kt"] - 100.0) < 2.0
    # Paper §5.2: 72.69 t stops after 882.5 m including the acceleration phase; ours is an
    # independent model of the same aircraft class: within 10 %.
    assert abs(m["stop_distance_m"] - 882.5) < 0.10 * 882.5
    # Centreline kept during acceleration and braking.
    assert m["max_lateral_deviation_m"] < 2.0
    # Braking deceleration bounded by the dry-runway friction (about 0.5-0.6 g at most).
    assert 2.0 < m["max_deceleration_mps2"] < 6.0


def test_rejected_takeoff_of_the_airbus_example_stops_within_its_asda():
    """The Airbus training example (aircraft-data.md §6): 55.8 t, dry, 10 kt tailwind, V1 118 kt,
    ASDA 1 500 m, run as a sweep row of the rto scenario (docs/examples/rto-airbus-asd.csv). The
    accelerate-stop distance must fit the 1 500 m available; a point-mass estimate without
    reversers gives 1.30-1.44 km for braking friction 0.45-0.35, ours brakes with reversers and
    the anti-skid's 0.56, so it may be somewhat shorter. Measured 2026-12-17 night: abort at
    128.4 kt ground speed after 676 m, stop at 1 207 m. (Before the α-rate fix of that night
    the tailwind over the aircraft at rest, α flipping between -π and π, pushed it backwards
    and the run ended at -38 m.)"""
    out = pathlib.Path(tempfile.mkdtemp(prefix="asd-"))
    subprocess.run(["cargo", "xtask", "sweep", "rto", str(ROOT / "docs/examples/rto-airbus-asd.csv"),
                    "--no-package", "--out", str(out)], cwd=ROOT, check=True, capture_output=True)
    with open(out / "sweep" / "rto" / "rto-airbus-asd.csv") as f:
        (row,) = list(csv.DictReader(f))
    assert row["status"] == "stopped", row
    assert abs(float(row["decision_speed_kt"]) - 128.0) < 2.0, row
    assert 1000.0 < float(row["stop_distance_m"]) <= 1500.0, row


def with_fixed_step(scenario, size):
    """scenarios/<scenario>.toml renamed <scenario>-<ms>ms with its [step] table replaced by a
    fixed step of `size` s, written with aircraft-system.toml into a temporary directory;
    returns (path, name)."""
    d = pathlib.Path(tempfile.mkdtemp(prefix=f"uc-{scenario}-step-"))
    system = (ROOT / "scenarios" / "aircraft-system.toml").read_text()
    fmus = FMU_DIR.resolve().as_posix()
    (d / "aircraft-system.toml").write_text(system.replace('"target/fmu/', f'"{fmus}/'))
    lines = (ROOT / "scenarios" / f"{scenario}.toml").read_text().splitlines()
    # The [step] table (up to the next table) becomes the fixed step.
    i = lines.index("[step]")
    j = next(k for k in range(i + 1, len(lines)) if lines[k].startswith("["))
    name = f"{scenario}-{round(size * 1000)}ms"
    assert lines.count(f'name = "{scenario}"') == 1
    lines = [f'name = "{name}"' if x == f'name = "{scenario}"' else x for x in lines]
    (d / f"{name}.toml").write_text("\n".join(lines[:i] + ["[step]", f"size = {size}", ""] + lines[j:]) + "\n")
    return d / f"{name}.toml", name


def test_rto_20_ms_step_agrees_with_10_ms(rto):
    """The rejected take-off's 20 ms macro step (scenarios/rto.toml) against the system's 10 ms:
    the same abort and stop within the bounds below. The abort is a discrete event, taken at a
    50 Hz FCS tick once the ground speed passes the decision speed, so the two steps may abort
    a tick or two apart (each 20 ms, about 1 m at 100 kt); the braking distance from the abort
    to the stop must agree closely. Measured 2026-12-17 evening, after the tyre's wheel force
    was bounded by friction: abort 1.7 m (two ticks) earlier, braking distance 0.48 m shorter,
    stop 2.2 m shorter, decision speed 0.05 kt lower, peak deceleration within 0.1 %."""
    path, name = with_fixed_step("rto", 0.01)
    _, fine = run(path, name)
    _, coarse = rto
    a, b = fine["metrics"], coarse["metrics"]
    assert coarse["step_size_s"] == 0.02 and fine["step_size_s"] == 0.01
    assert fine["status"] == coarse["status"] == "stopped"
    braking = [m["stop_distance_m"] - m["abort_distance_m"] for m in (a, b)]
    assert abs(braking[0] - braking[1]) < 1.0, braking
    assert abs(a["abort_distance_m"] - b["abort_distance_m"]) < 2.5
    assert abs(a["abort_time_s"] - b["abort_time_s"]) <= 0.041
    assert abs(a["stop_distance_m"] - b["stop_distance_m"]) < 3.5
    assert abs(a["decision_speed_kt"] - b["decision_speed_kt"]) < 0.1
    assert abs(a["max_deceleration_mps2"] - b["max_deceleration_mps2"]) < 0.03 * a["max_deceleration_mps2"]
    assert abs(a["max_lateral_deviation_m"] - b["max_lateral_deviation_m"]) < 0.05


def check_landing(m, rollout=True):
    assert m["touchdown"]
    # Aims (scenarios/autoland.toml): sink rate 0.3-0.9 m/s, 300-700 m past the threshold,
    # within 3 m of the centreline; stopped on the 4 000 m runway, on the centreline.
    assert 0.3 <= m["touchdown_sink_rate_mps"] <= 0.9
    assert 300.0 <= m["touchdown_distance_from_threshold_m"] <= 700.0
    assert abs(m["touchdown_lateral_offset_m"]) < 3.0
    assert 0.0 < m["touchdown_pitch_deg"] < 9.0  # no nose-first contact, no tail strike (~11 deg)
    if rollout:
        assert abs(m["max_rollout_lateral_deviation_m"]) < 5.0


@pytest.fixture(scope="module")
def autoland():
    return run("autoland")


def test_autoland_touches_down_in_the_touchdown_zone_and_stops_on_the_runway(autoland):
    _, s = autoland
    m = s["metrics"]
    assert s["status"] == "stopped"
    check_landing(m)
    assert m["stop_distance_from_threshold_m"] < 4000.0
    assert m["final_ground_speed_mps"] < 0.1
    assert is_subsequence(["AP", "LD"], states(s))


def test_autoland_holds_the_centreline_on_the_final(autoland):
    """From 500 ft to 100 ft radio altitude (before the decrab) the aircraft is on the
    runway centreline within 0.3 m: the localizer loop's integral removes the steady offset
    a proportional loop leaves (1.2 m at 50 deg N: the course error it needs for the bank
    that balances the lateral Coriolis acceleration). Measured 2026-12-17 night: at most
    0.016 m."""
    out, _ = autoland
    with open(out / "autoland.csv") as f:
        rows = list(csv.DictReader(f))
    final = [abs(float(r["airframe.kin.rwy.y"])) for r in rows
             if 100 * 0.3048 < float(r["airframe.radio.alt"]) < 500 * 0.3048]
    assert len(final) > 300
    assert max(final) < 0.3, max(final)


def test_autoland_approach_within_the_a320_ads_b_statistics(autoland):
    """The final approach and touchdown against OpenAP's WRAP statistics of A320 flights
    (ADS-B; physics.md §7.3, aircraft-data.md §3): final-approach airspeed 72.4 ± 3.5 m/s,
    vertical rate 3.55 ± 0.39 m/s, approach angle 3.06°, touchdown speed 69.4 ± 4.6 m/s. The
    final approach is taken from 1 000 ft to 100 ft radio altitude. Measured 2026-12-17 night:
    71.5 m/s, 3.78 m/s, 3.03°, 68.1 m/s."""
    out, s = autoland
    with open(out / "autoland.csv") as f:
        rows = list(csv.DictReader(f))
    ft = 0.3048
    final = [r for r in rows if float(r["fcs.fms.state"]) == 8
             and 100 * ft < float(r["airframe.radio.alt"]) < 1000 * ft]
    assert len(final) > 500
    tas = sum(float(r["airframe.air.tas"]) for r in final) / len(final)
    sink = sum(float(r["airframe.nav.vd"]) for r in final) / len(final)
    angle = sum(math.degrees(math.atan2(float(r["airframe.nav.vd"]), float(r["airframe.nav.gs"])))
                for r in final) / len(final)
    v_td = s["metrics"]["touchdown_ground_speed_kt"] * 0.514444
    assert abs(tas - 72.4) < 3.5, tas
    assert abs(sink - 3.55) < 0.39, sink
    assert abs(angle - 3.06) < 0.15, angle
    assert abs(v_td - 69.4) < 4.6, v_td


@pytest.fixture(scope="module")
def city_pair():
    return run("city-pair")


def test_city_pair_flies_every_phase_of_table_1(city_pair):
    out, s = city_pair
    m = s["metrics"]
    assert s["status"] == "stopped"
    assert m["finished"]
    # Paper §4.1: the flight states of the mission in order.
    assert is_subsequence(["RU", "TA", "TO", "CL", "CR", "DE", "AP", "LD", "TA"], states(s))
    check_landing(m)
    # Ends stopped on the destination runway: the taxi-in runs along the runway (there is
    # no taxiway network) and stops 150 m before its end.
    assert 0.0 < m["stop_distance_from_threshold_m"] < 4000.0
    assert abs(m["final_lateral_offset_m"]) < 5.0
    assert m["final_ground_speed_mps"] < 0.1
    # Cruise at FL390 / M 0.78 tracked closely (the aircraft is near its ceiling there); that
    # the commands are FL390 and M 0.78 is checked in the CSV test below.
    assert m["max_cruise_altitude_error_ft"] < 300.0
    assert m["max_cruise_speed_error_kt"] < 5.0
    # Trip fuel of the 1 037 km mission: OpenAP gives 2 590 kg/h at FL390, M 0.78, 65 t
    # (aircraft-data.md) for 45 min of cruise, plus climb, descent and 30 min of taxi:
    # 3-5.5 t is the plausible band for an A320-class aircraft.
    assert 3000.0 < m["fuel_burned_kg"] < 5500.0


def test_city_pair_variable_step_agrees_with_10_ms_throughout(city_pair):
    """The mission's macro step (50 ms, 10 ms near the ground at speed) changes nothing that
    matters against 10 ms for the whole flight: the same flight states, fuel, touchdown and
    stop point within the stated margins."""
    path, name = with_fixed_step("city-pair", 0.01)
    out_fixed, fixed = run(path, name)
    out_var, var = city_pair
    a, b = fixed["metrics"], var["metrics"]
    assert fixed["status"] == var["status"] == "stopped"
    assert fixed["step_policy"] == "fixed" and var["step_policy"] == "variable"
    assert var["macro_steps"] < 0.5 * fixed["macro_steps"]
    assert states(fixed) == states(var)
    assert abs(a["fuel_burned_kg"] - b["fuel_burned_kg"]) < 2.0
    assert abs(a["touchdown_distance_from_threshold_m"] - b["touchdown_distance_from_threshold_m"]) < 10.0
    assert abs(a["touchdown_sink_rate_mps"] - b["touchdown_sink_rate_mps"]) < 0.1
    assert abs(a["stop_distance_from_threshold_m"] - b["stop_distance_from_threshold_m"]) < 5.0
    assert abs(a["max_cruise_altitude_error_ft"] - b["max_cruise_altitude_error_ft"]) < 20.0
    # Parked through the 900 s ramp-up at 50 ms (the gear's Gauss-Seidel coupling holds it; a
    # Jacobi hold would not, crates/fmu-gear README): the same strut load, no creep.
    def parked(path):
        with open(path) as f:
            rows = [r for r in csv.DictReader(f) if 5.0 < float(r["time"]) < 899.0]
        fz = [float(r["gear.gear.left.strut.force"]) for r in rows]
        x = [float(r["airframe.kin.rwy.x"]) for r in rows]
        return sum(fz) / len(fz), max(fz) - min(fz), x[-1] - x[0]
    (m10, r10, dx10), (m50, r50, dx50) = parked(out_fixed / f"{name}.csv"), parked(out_var / "city-pair.csv")
    assert abs(m50 - m10) < 1e-3 * m10, (m50, m10)
    assert r50 < 2.0 * r10 + 100.0, (r50, r10)
    assert abs(dx50) < 0.01 and abs(dx10) < 0.01, (dx50, dx10)


def test_city_pair_csv_stays_finite_and_on_the_plan(city_pair):
    out, _ = city_pair
    with open(out / "city-pair.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) > 1000
    for row in rows:
        for k, v in row.items():
            assert v not in ("NaN", "nan", "inf", "-inf"), (k, row["time"])
    # Rollout on the runway (touchdown to the runway end, 4 000 m): on the centreline.
    on_runway = [r for r in rows if float(r["time"]) > 3000.0 and r["gear.gear.wow"] in ("1", "true")
                 and 0.0 < float(r["airframe.kin.rwy.x"]) < 4000.0]
    assert on_runway
    assert max(abs(float(r["airframe.kin.rwy.y"])) for r in on_runway) < 5.0
    # Never faster than VMO (350 kt) nor above the ceiling (12 500 m).
    assert max(float(r["airframe.air.cas"]) for r in rows) < 350.0 * KT
    assert max(float(r["airframe.nav.h"]) for r in rows) < 12500.0
    # The mass only decreases (fuel burn), by the fuel burned.
    m = [float(r["airframe.mass.total"]) for r in rows]
    assert all(b <= a + 1e-9 for a, b in zip(m, m[1:]))
    burned = city_pair[1]["metrics"]["fuel_burned_kg"]
    assert abs((m[0] - m[-1]) - burned) < 1e-6 * burned, (m[0] - m[-1], burned)
    fuel = [float(r["airframe.fuel.mass"]) for r in rows]
    assert abs((fuel[0] - fuel[-1]) - burned) < 1e-6 * burned, (fuel[0] - fuel[-1], burned)
    # The cruise the FCS commands is Table 1's: 39 000 ft above the threshold (elevation
    # 364 ft, missions/city-pair.toml) at M 0.78, i.e. 11 998.1 m and 0.78 * 295.07 m/s
    # (US76 speed of sound at 216.65 K, physics.md) = 230.15 m/s true airspeed.
    cruise = [r for r in rows if r["fcs.fms.state"] == "6"]  # FlightState CR
    assert cruise
    h_cmd = max(float(r["fcs.fms.h_cmd"]) for r in cruise)
    v_cmd = max(float(r["fcs.fms.v_cmd"]) for r in cruise)
    assert abs(h_cmd - (39000.0 + 364.0) * FT) < 1.0, h_cmd
    assert abs(v_cmd - 0.78 * 295.07) < 0.05, v_cmd
