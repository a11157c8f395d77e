//! Compiles the C shim that turns the variadic FMI 2 logger callback into a call of a
//! non-variadic Rust function (stable Rust cannot define variadic functions).

fn main() {
    println!("cargo:rerun-if-changed=src/c/logger.c");
    cc::Build::new()
        .file("src/c/logger.c")
        .warnings(true)
        .flag_if_supported("-std=c99")
        .compile("master_fmi2_logger");
}
