//! Helpers shared by this crate's integration tests.
#![allow(dead_code)]

/// `bytes` with `edits` (position, value) applied and cut to `keep` of its length.
pub fn mutate(mut bytes: Vec<u8>, edits: &[(usize, u8)], keep: f64) -> Vec<u8> {
    let n = bytes.len();
    for (i, v) in edits {
        bytes[i % n] = *v;
    }
    bytes.truncate(((n as f64) * keep).ceil() as usize);
    bytes
}
