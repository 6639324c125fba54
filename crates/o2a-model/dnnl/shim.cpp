// A C ABI over the few oneDNN 2.6 calls o2a uses: a forward-inference 3D
// convolution on channels-last (NDHWC) f32 activations, with bias and an
// optional fused ReLU, computing in f32 or bf16 (AMX where the CPU has it),
// and 3D max pooling on the same layout.
//
// Why a shim and not direct FFI from Rust: oneDNN 2.6's C API passes
// `dnnl_memory_desc_t` by value, a ~1 KB struct with unions whose layout Rust
// would have to mirror exactly; here the C++ API keeps it on this side, and
// Rust sees opaque handles (src/dnnl.rs). Built by build.rs when Debian's
// libdnnl-dev (2.6.3) is installed; linked with -ldnnl (OpenMP threads).
#include <oneapi/dnnl/dnnl.hpp>

#include <cstdint>
#include <cstring>
#include <mutex>
#include <string>

using namespace dnnl;

namespace {

engine& cpu() {
    static engine e(engine::kind::cpu, 0);
    return e;
}

void set_err(char* err, size_t n, const std::string& msg) {
    if (err && n) {
        std::strncpy(err, msg.c_str(), n - 1);
        err[n - 1] = 0;
    }
}

}  // namespace

struct o2a_dnnl_conv {
    convolution_forward prim;
    memory::desc src_user;  // f32 ndhwc, as the caller holds it
    memory::desc src;       // what the primitive reads (f32 or bf16 ndhwc)
    memory::desc dst;       // f32 ndhwc
    memory weights;         // reordered once into the primitive's layout
    memory bias;
    memory half;            // bf16 copy of the input, allocated once (bf16 only)
    memory scratch;         // this primitive's own scratchpad (see below)
    bool bf16;
    std::string impl;
    reorder to_half;          // f32 -> bf16 of the input, built once (bf16 only)
    memory to_half_scratch;   // its own scratchpad
    std::mutex mu;  // one execution at a time per primitive
};

namespace {

// Reorders get their own scratchpad too: with the library's (shared between
// threads in Debian's build) two threads reordering at once could overwrite
// each other's.
primitive_attr user_scratchpad() {
    primitive_attr a;
    a.set_scratchpad_mode(scratchpad_mode::user);
    return a;
}

}  // namespace

extern "C" {

// dims: src n, c, d, h, w; kernel, stride, pad_l, pad_r: d, h, w.
// weights: [oc, ic, kd, kh, kw] f32 (PyTorch layout); bias: [oc] f32.
// groups: 1, or the channel count for a depthwise convolution (weights then
// [oc, ic/groups, kd, kh, kw] as PyTorch stores them). act: 0 none, 1 ReLU,
// 2 ReLU6 (clip to [0, 6]).
o2a_dnnl_conv* o2a_dnnl_conv_create(const int64_t* src_dims, int64_t oc, const int64_t* kernel,
                                    const int64_t* stride, const int64_t* pad_l,
                                    const int64_t* pad_r, const float* w, const float* b,
                                    int act, int64_t groups, int bf16, char* err,
                                    size_t errlen) {
    try {
        memory::dims src = {src_dims[0], src_dims[1], src_dims[2], src_dims[3], src_dims[4]};
        memory::dims dst = {src_dims[0], oc, 0, 0, 0};
        for (int i = 0; i < 3; i++) {
            int64_t span = src_dims[2 + i] + pad_l[i] + pad_r[i] - kernel[i];
            if (span < 0 || stride[i] <= 0) {
                set_err(err, errlen, "input smaller than the kernel, or a zero stride");
                return nullptr;
            }
            dst[2 + i] = span / stride[i] + 1;
        }
        if (groups < 1 || src_dims[1] % groups != 0 || oc % groups != 0) {
            set_err(err, errlen, "channels not divisible by the groups");
            return nullptr;
        }
        // A 3D convolution over a single frame with a single-frame kernel is
        // a 2D one: described as 2D, oneDNN picks its 2D kernels (its
        // depthwise ones among them). The memory layouts are the same bytes.
        bool flat = src_dims[2] == 1 && kernel[0] == 1 && stride[0] == 1 && pad_l[0] == 0 &&
                    pad_r[0] == 0;
        auto spatial = [&](const memory::dims& d5) {
            return flat ? memory::dims{d5[0], d5[1], d5[3], d5[4]} : d5;
        };
        memory::dims k = flat ? memory::dims{kernel[1], kernel[2]}
                              : memory::dims{kernel[0], kernel[1], kernel[2]};
        memory::dims wdims = groups == 1 ? memory::dims{oc, src_dims[1]}
                                         : memory::dims{groups, oc / groups, src_dims[1] / groups};
        wdims.insert(wdims.end(), k.begin(), k.end());
        auto wtag = groups == 1 ? (flat ? memory::format_tag::oihw : memory::format_tag::oidhw)
                                : (flat ? memory::format_tag::goihw : memory::format_tag::goidhw);
        auto act_tag = flat ? memory::format_tag::nhwc : memory::format_tag::ndhwc;
        auto f32 = memory::data_type::f32;
        auto dt = bf16 ? memory::data_type::bf16 : f32;
        auto src_md = memory::desc(spatial(src), dt, act_tag);
        auto dst_md = memory::desc(spatial(dst), f32, act_tag);
        auto w_any = memory::desc(wdims, dt, memory::format_tag::any);
        auto b_md = memory::desc({oc}, f32, memory::format_tag::x);
        auto v = [&](const int64_t* a) {
            return flat ? memory::dims{a[1], a[2]} : memory::dims{a[0], a[1], a[2]};
        };
        convolution_forward::desc d(prop_kind::forward_inference, algorithm::convolution_direct,
                                    src_md, w_any, b_md, dst_md, v(stride), v(pad_l), v(pad_r));
        post_ops po;
        if (act == 1) po.append_eltwise(1.f, algorithm::eltwise_relu, 0.f, 0.f);
        if (act == 2) po.append_eltwise(1.f, algorithm::eltwise_clip, 0.f, 6.f);
        primitive_attr attr;
        attr.set_post_ops(po);
        // oneDNN built without concurrent execution (Debian's) shares one
        // library scratchpad between all primitives; two threads running
        // convolutions (two rewards at once) would overwrite each other's.
        // Each primitive gets its own instead.
        attr.set_scratchpad_mode(scratchpad_mode::user);
        convolution_forward::primitive_desc pd(d, attr, cpu());
        auto user_md = memory::desc(spatial(src), f32, act_tag);
        reorder to_half;
        memory to_half_scratch;
        if (bf16) {
            reorder::primitive_desc rpd(cpu(), user_md, cpu(), src_md, user_scratchpad());
            to_half = reorder(rpd);
            to_half_scratch = memory(rpd.scratchpad_desc(), cpu());
        }
        auto c = new o2a_dnnl_conv{convolution_forward(pd),
                                   user_md,
                                   src_md,
                                   dst_md,
                                   memory(pd.weights_desc(), cpu()),
                                   memory(b_md, cpu()),
                                   bf16 ? memory(src_md, cpu()) : memory(),
                                   memory(pd.scratchpad_desc(), cpu()),
                                   bf16 != 0,
                                   pd.impl_info_str(),
                                   to_half,
                                   to_half_scratch,
                                   {}};
        memory wuser({wdims, f32, wtag}, cpu(), const_cast<float*>(w));
        stream s(cpu());
        reorder::primitive_desc wpd(cpu(), wuser.get_desc(), cpu(), c->weights.get_desc(),
                                    user_scratchpad());
        memory wscratch(wpd.scratchpad_desc(), cpu());
        reorder(wpd).execute(s, {{DNNL_ARG_FROM, wuser},
                                 {DNNL_ARG_TO, c->weights},
                                 {DNNL_ARG_SCRATCHPAD, wscratch}});
        s.wait();
        std::memcpy(c->bias.get_data_handle(), b, sizeof(float) * oc);
        return c;
    } catch (const std::exception& e) {
        set_err(err, errlen, e.what());
        return nullptr;
    }
}

// src: f32 ndhwc of the dims given at creation; dst: f32 ndhwc of the output.
int o2a_dnnl_conv_exec(o2a_dnnl_conv* c, const float* src, float* dst, char* err, size_t errlen) {
    try {
        std::lock_guard<std::mutex> lock(c->mu);
        stream s(cpu());
        memory user(c->src_user, cpu(), const_cast<float*>(src));
        memory out(c->dst, cpu(), dst);
        if (c->bf16) {
            c->to_half.execute(s, {{DNNL_ARG_FROM, user},
                                   {DNNL_ARG_TO, c->half},
                                   {DNNL_ARG_SCRATCHPAD, c->to_half_scratch}});
            c->prim.execute(s, {{DNNL_ARG_SRC, c->half},
                                {DNNL_ARG_WEIGHTS, c->weights},
                                {DNNL_ARG_BIAS, c->bias},
                                {DNNL_ARG_DST, out},
                                {DNNL_ARG_SCRATCHPAD, c->scratch}});
        } else {
            c->prim.execute(s, {{DNNL_ARG_SRC, user},
                                {DNNL_ARG_WEIGHTS, c->weights},
                                {DNNL_ARG_BIAS, c->bias},
                                {DNNL_ARG_DST, out},
                                {DNNL_ARG_SCRATCHPAD, c->scratch}});
        }
        s.wait();
        return 0;
    } catch (const std::exception& e) {
        set_err(err, errlen, e.what());
        return 1;
    }
}

struct o2a_dnnl_pool {
    pooling_forward prim;
    memory::desc src;
    memory::desc dst;
    memory scratch;
    std::mutex mu;
};

// Max pooling on f32 NDHWC; padded cells never win (TF "SAME" semantics).
// dims: src n, c, d, h, w; kernel, stride, pad_l, pad_r: d, h, w.
o2a_dnnl_pool* o2a_dnnl_pool_create(const int64_t* src_dims, const int64_t* kernel,
                                    const int64_t* stride, const int64_t* pad_l,
                                    const int64_t* pad_r, char* err, size_t errlen) {
    try {
        memory::dims src = {src_dims[0], src_dims[1], src_dims[2], src_dims[3], src_dims[4]};
        memory::dims dst = {src_dims[0], src_dims[1], 0, 0, 0};
        for (int i = 0; i < 3; i++) {
            int64_t span = src_dims[2 + i] + pad_l[i] + pad_r[i] - kernel[i];
            if (span < 0 || stride[i] <= 0) {
                set_err(err, errlen, "input smaller than the window, or a zero stride");
                return nullptr;
            }
            dst[2 + i] = span / stride[i] + 1;
        }
        auto f32 = memory::data_type::f32;
        auto src_md = memory::desc(src, f32, memory::format_tag::ndhwc);
        auto dst_md = memory::desc(dst, f32, memory::format_tag::ndhwc);
        pooling_forward::desc d(prop_kind::forward_inference, algorithm::pooling_max, src_md,
                                dst_md, {stride[0], stride[1], stride[2]},
                                {kernel[0], kernel[1], kernel[2]}, {pad_l[0], pad_l[1], pad_l[2]},
                                {pad_r[0], pad_r[1], pad_r[2]});
        primitive_attr attr;
        attr.set_scratchpad_mode(scratchpad_mode::user);  // as for convolutions
        pooling_forward::primitive_desc pd(d, attr, cpu());
        return new o2a_dnnl_pool{pooling_forward(pd), src_md, dst_md,
                                 memory(pd.scratchpad_desc(), cpu()), {}};
    } catch (const std::exception& e) {
        set_err(err, errlen, e.what());
        return nullptr;
    }
}

int o2a_dnnl_pool_exec(o2a_dnnl_pool* p, const float* src, float* dst, char* err, size_t errlen) {
    try {
        std::lock_guard<std::mutex> lock(p->mu);
        stream s(cpu());
        memory in(p->src, cpu(), const_cast<float*>(src));
        memory out(p->dst, cpu(), dst);
        p->prim.execute(s, {{DNNL_ARG_SRC, in}, {DNNL_ARG_DST, out}, {DNNL_ARG_SCRATCHPAD, p->scratch}});
        s.wait();
        return 0;
    } catch (const std::exception& e) {
        set_err(err, errlen, e.what());
        return 1;
    }
}

void o2a_dnnl_pool_destroy(o2a_dnnl_pool* p) { delete p; }

// The implementation oneDNN chose, e.g. "brgconv:avx512_core_amx_bf16".
const char* o2a_dnnl_conv_impl(const o2a_dnnl_conv* c) { return c->impl.c_str(); }

void o2a_dnnl_conv_destroy(o2a_dnnl_conv* c) { delete c; }

}  // extern "C"
