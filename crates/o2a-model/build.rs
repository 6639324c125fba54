//! Builds the oneDNN shim (dnnl/shim.cpp) where Debian's libdnnl-dev is
//! installed (`make setup` installs it) and sets `cfg(o2a_dnnl)`; elsewhere
//! the extractors run on candle alone. `O2A_NO_DNNL=1` forces the fallback.

use std::path::Path;

fn main() {
    println!("cargo::rustc-check-cfg=cfg(o2a_dnnl)");
    println!("cargo::rerun-if-changed=dnnl/shim.cpp");
    println!("cargo::rerun-if-env-changed=O2A_NO_DNNL");
    println!("cargo::rerun-if-env-changed=DNNL_INCLUDE_DIR");
    let include = std::env::var("DNNL_INCLUDE_DIR").unwrap_or_else(|_| "/usr/include".into());
    let header = Path::new(&include).join("oneapi/dnnl/dnnl.hpp");
    println!("cargo::rerun-if-changed={}", header.display());
    if std::env::var_os("O2A_NO_DNNL").is_some() || !header.is_file() {
        println!(
            "cargo::warning=oneDNN not found ({}): convolutions run on candle only; `make setup` installs libdnnl-dev",
            header.display()
        );
        return;
    }
    cc::Build::new()
        .cpp(true)
        .file("dnnl/shim.cpp")
        .include(&include)
        .flag("-std=c++14")
        .flag("-fopenmp") // omp.h: the training primitives pin their thread count
        .opt_level(2)
        .compile("o2a_dnnl_shim");
    println!("cargo::rustc-link-lib=dnnl");
    println!("cargo::rustc-link-lib=gomp"); // libdnnl's own OpenMP runtime
    println!("cargo::rustc-cfg=o2a_dnnl");
}
