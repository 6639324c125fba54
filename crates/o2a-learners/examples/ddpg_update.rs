//! Times DDPG updates at Table 4.4's sizes (for profiling: `perf record`).
fn main() {
    let cfg = o2a_learners::ddpg::DdpgConfig::default();
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    let ms = o2a_learners::bench::ddpg_update_ms(&cfg, 9, 3, n).expect("bench");
    println!("{ms:.3} ms per update");
}
