//! Linker arguments of a Python extension module (`-undefined dynamic_lookup`
//! on macOS; nothing elsewhere), so a plain `cargo build` of the cdylib links
//! without libpython, as maturin's build does.

fn main() {
    pyo3_build_config::add_extension_module_link_args();
}
