//! Which machine computed a result. Runs repeat to the bit on one machine
//! kind; on another CPU oneDNN and gemm may pick other kernels, and DDPG
//! turns last-digit differences into other learning outcomes. So `run.json`
//! records each machine that worked on a run, and a baseline the machine
//! that measured it.

/// What identifies a machine for results and baselines: architecture, CPU model (name,
/// and family/model/stepping, since a virtual machine may name every
/// generation alike), the widest vector instructions oneDNN and gemm pick
/// kernels by, and logical cores (Linux's `/proc/cpuinfo`; elsewhere the
/// architecture alone).
pub fn fingerprint() -> String {
    let cpuinfo = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    fingerprint_of(&cpuinfo, std::env::consts::ARCH, cores)
}

/// [`fingerprint`] of a `/proc/cpuinfo` text. Two "AMD EPYC" virtual
/// machines of these workplaces, one AVX2-only and one Zen 4 with AVX-512,
/// once shared a fingerprint, so results that differ in the 7th digit
/// between them were judged with same-machine tolerances.
pub fn fingerprint_of(cpuinfo: &str, arch: &str, cores: usize) -> String {
    let field = |key: &str| {
        cpuinfo.lines().find_map(|l| {
            let (k, v) = l.split_once(':')?;
            (k.trim() == key).then(|| v.trim().to_string())
        })
    };
    let Some(model) = field("model name") else {
        return format!("{arch}, unknown CPU, {cores} cores");
    };
    let id = match (field("cpu family"), field("model"), field("stepping")) {
        (Some(f), Some(m), Some(s)) => format!(" (family {f} model {m} stepping {s})"),
        _ => String::new(),
    };
    let flags: Vec<&str> = cpuinfo
        .lines()
        .find_map(|l| {
            let (k, v) = l.split_once(':')?;
            (k.trim() == "flags").then_some(v)
        })
        .map(|v| v.split_whitespace().collect())
        .unwrap_or_default();
    let isa = ["amx_bf16", "avx512_bf16", "avx512f", "avx2"]
        .into_iter()
        .find(|f| flags.contains(f))
        .map(|f| format!(", {f}"))
        .unwrap_or_default();
    format!("{arch}, {model}{id}{isa}, {cores} cores")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn machines_of_one_name_but_another_generation_or_isa_differ() {
        let zen4 = "processor\t: 0\ncpu family\t: 25\nmodel\t\t: 17\nmodel name\t: AMD EPYC\nstepping\t: 1\nflags\t\t: fpu avx avx2 avx512f avx512_bf16\n";
        let avx2 = "processor\t: 0\ncpu family\t: 23\nmodel\t\t: 49\nmodel name\t: AMD EPYC\nstepping\t: 0\nflags\t\t: fpu avx avx2\n";
        assert_eq!(
            fingerprint_of(zen4, "x86_64", 2),
            "x86_64, AMD EPYC (family 25 model 17 stepping 1), avx512_bf16, 2 cores"
        );
        assert_eq!(
            fingerprint_of(avx2, "x86_64", 2),
            "x86_64, AMD EPYC (family 23 model 49 stepping 0), avx2, 2 cores"
        );
        // The old fingerprint of both, as a baseline may still record it,
        // is another machine than either.
        assert_ne!(
            fingerprint_of(zen4, "x86_64", 2),
            "x86_64, AMD EPYC, 2 cores"
        );
        assert_eq!(
            fingerprint_of("", "aarch64", 4),
            "aarch64, unknown CPU, 4 cores"
        );
    }
}
