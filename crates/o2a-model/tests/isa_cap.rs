//! `dnnl::cap_isa_at_avx2`: once capped, oneDNN picks no AVX-512 or AMX
//! kernel, whatever the CPU (the cap is what lets committed runs repeat byte
//! for byte on AVX-512 machines). One test in its own binary: the cap is
//! process-wide and must come before the first primitive.

use o2a_model::dnnl::{self, Activation, ConvShape, DnnlConv, Dt, ISA_ENV, Precision};

#[test]
fn capped_onednn_dispatches_to_avx2_kernels_only() {
    let env_set = ISA_ENV.iter().any(|v| std::env::var_os(v).is_some());
    let capped = dnnl::cap_isa_at_avx2().unwrap();
    // oneDNN follows the environment's cap where one is set, and without
    // oneDNN there is nothing to cap.
    assert_eq!(capped, dnnl::available() && !env_set);
    assert_eq!(
        dnnl::cap_isa_at_avx2().unwrap(),
        capped,
        "a second call answers as the first"
    );
    if !capped {
        return;
    }
    let shape = ConvShape {
        src: [1, 16, 4, 8, 8],
        out_channels: 32,
        kernel: [3, 3, 3],
        stride: [1, 1, 1],
        pad_before: [1; 3],
        pad_after: [1; 3],
        act: Activation::Relu,
        groups: 1,
        precision: Precision::F32,
        io: Dt::F32,
    };
    let w = vec![0.01f32; 32 * 16 * 27];
    let conv = DnnlConv::new(shape, &w, &[0.0; 32]).unwrap();
    let imp = conv.implementation();
    assert!(!imp.is_empty());
    assert!(
        !imp.contains("avx512") && !imp.contains("amx"),
        "capped at AVX2, oneDNN chose {imp}"
    );
    // oneDNN 2.6's bf16 kernels start at avx512_core: none under the cap.
    assert!(!dnnl::bf16_supported());
}
