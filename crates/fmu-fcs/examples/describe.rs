//! Writes the model description, variable docs and packaging info of this FMU
//! (run by `cargo xtask package`).
fn main() {
    build_fmu_pack::describe_main::<fmu_fcs::FlightControl>();
}
