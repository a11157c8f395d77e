//! Writes the model description, variable docs and packaging info of the Airframe FMU
//! (run by `cargo xtask package`).
fn main() {
    build_fmu_pack::describe_main::<fmu_airframe::AirframeFmu>();
}
