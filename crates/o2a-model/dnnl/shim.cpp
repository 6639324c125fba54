// A C ABI over the few oneDNN 2.6 calls o2a uses: a forward-inference 3D
// convolution on channels-last (NDHWC) activations, with bias and an
// optional fused ReLU, computing in f32 or bf16 (AMX where the CPU has it);
// 3D max pooling on the same layout; reorders (layout and type changes,
// channel slices) and channel concatenation. Activations are f32, or bf16
// end to end where a network keeps them so (no conversion between layers).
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
#include <unordered_map>
#include <vector>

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
    memory::desc src_user;  // ndhwc as the caller holds it (f32, or bf16 with act_bf16)
    memory::desc src;       // what the primitive reads (f32 or bf16 ndhwc)
    memory::desc dst;       // ndhwc: f32, or bf16 with act_bf16
    memory weights;         // reordered once into the primitive's layout
    memory bias;
    memory half;            // bf16 copy of the input, allocated once (bf16 only)
    memory scratch;         // this primitive's own scratchpad (see below)
    bool bf16;
    bool convert;  // bf16 compute on f32 activations: reorder the input first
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
// 2 ReLU6 (clip to [0, 6]). bf16: compute in bf16; act_bf16 (with bf16):
// the caller's input and output are bf16 too, else f32 (the input is then
// converted before each run).
o2a_dnnl_conv* o2a_dnnl_conv_create(const int64_t* src_dims, int64_t oc, const int64_t* kernel,
                                    const int64_t* stride, const int64_t* pad_l,
                                    const int64_t* pad_r, const float* w, const float* b,
                                    int act, int64_t groups, int bf16, int act_bf16, char* err,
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
        auto io = bf16 && act_bf16 ? memory::data_type::bf16 : f32;
        bool convert = bf16 && !act_bf16;
        auto src_md = memory::desc(spatial(src), dt, act_tag);
        auto dst_md = memory::desc(spatial(dst), io, act_tag);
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
        auto user_md = memory::desc(spatial(src), io, act_tag);
        reorder to_half;
        memory to_half_scratch;
        if (convert) {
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
                                   convert ? memory(src_md, cpu()) : memory(),
                                   memory(pd.scratchpad_desc(), cpu()),
                                   bf16 != 0,
                                   convert,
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

// src: ndhwc of the dims given at creation; dst: ndhwc of the output (each
// f32, or bf16 with act_bf16).
int o2a_dnnl_conv_exec(o2a_dnnl_conv* c, const void* src, void* dst, char* err, size_t errlen) {
    try {
        std::lock_guard<std::mutex> lock(c->mu);
        stream s(cpu());
        memory user(c->src_user, cpu(), const_cast<void*>(src));
        memory out(c->dst, cpu(), dst);
        if (c->convert) {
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

// Max pooling on NDHWC (f32, or bf16); padded cells never win (TF "SAME"
// semantics). dims: src n, c, d, h, w; kernel, stride, pad_l, pad_r: d, h, w.
o2a_dnnl_pool* o2a_dnnl_pool_create(const int64_t* src_dims, const int64_t* kernel,
                                    const int64_t* stride, const int64_t* pad_l,
                                    const int64_t* pad_r, int bf16, char* err, size_t errlen) {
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
        auto dt = bf16 ? memory::data_type::bf16 : memory::data_type::f32;
        auto src_md = memory::desc(src, dt, memory::format_tag::ndhwc);
        auto dst_md = memory::desc(dst, dt, memory::format_tag::ndhwc);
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

int o2a_dnnl_pool_exec(o2a_dnnl_pool* p, const void* src, void* dst, char* err, size_t errlen) {
    try {
        std::lock_guard<std::mutex> lock(p->mu);
        stream s(cpu());
        memory in(p->src, cpu(), const_cast<void*>(src));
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

struct o2a_dnnl_reorder {
    reorder prim;
    memory::desc src;
    memory::desc dst;
    memory scratch;
    std::mutex mu;
};

// A copy of an n-d tensor (n <= 12) between two strided layouts, converting
// the type: NCDHW f32 <-> NDHWC f32/bf16 at a network's ends, one channel
// range of an NDHWC activation into its own dense one, or a space-to-depth
// rearrangement (the caller offsets the pointers). Strides in elements;
// bf16 flags per side.
o2a_dnnl_reorder* o2a_dnnl_reorder_create(int ndims, const int64_t* dims,
                                          const int64_t* src_strides, int src_bf16,
                                          const int64_t* dst_strides, int dst_bf16, char* err,
                                          size_t errlen) {
    try {
        memory::dims d(dims, dims + ndims);
        auto dt = [](int b) { return b ? memory::data_type::bf16 : memory::data_type::f32; };
        memory::desc src_md(d, dt(src_bf16), memory::dims(src_strides, src_strides + ndims));
        memory::desc dst_md(d, dt(dst_bf16), memory::dims(dst_strides, dst_strides + ndims));
        reorder::primitive_desc pd(cpu(), src_md, cpu(), dst_md, user_scratchpad());
        return new o2a_dnnl_reorder{reorder(pd), src_md, dst_md,
                                    memory(pd.scratchpad_desc(), cpu()), {}};
    } catch (const std::exception& e) {
        set_err(err, errlen, e.what());
        return nullptr;
    }
}

int o2a_dnnl_reorder_exec(o2a_dnnl_reorder* r, const void* src, void* dst, char* err,
                          size_t errlen) {
    try {
        std::lock_guard<std::mutex> lock(r->mu);
        stream s(cpu());
        memory in(r->src, cpu(), const_cast<void*>(src));
        memory out(r->dst, cpu(), dst);
        r->prim.execute(s, {{DNNL_ARG_FROM, in}, {DNNL_ARG_TO, out}, {DNNL_ARG_SCRATCHPAD, r->scratch}});
        s.wait();
        return 0;
    } catch (const std::exception& e) {
        set_err(err, errlen, e.what());
        return 1;
    }
}

void o2a_dnnl_reorder_destroy(o2a_dnnl_reorder* r) { delete r; }

struct o2a_dnnl_concat {
    concat prim;
    std::vector<memory::desc> srcs;
    memory::desc dst;
    memory scratch;
    std::mutex mu;
};

// Concatenation of n NDHWC activations (dims n x 5, equal but for the
// channels) along the channels, f32 or bf16.
o2a_dnnl_concat* o2a_dnnl_concat_create(int64_t n, const int64_t* dims, int bf16, char* err,
                                        size_t errlen) {
    try {
        auto dt = bf16 ? memory::data_type::bf16 : memory::data_type::f32;
        std::vector<memory::desc> srcs;
        for (int64_t i = 0; i < n; i++)
            srcs.emplace_back(memory::dims(dims + 5 * i, dims + 5 * i + 5), dt,
                              memory::format_tag::ndhwc);
        memory::dims out(dims, dims + 5);
        out[1] = 0;
        for (int64_t i = 0; i < n; i++) out[1] += dims[5 * i + 1];
        memory::desc dst_md(out, dt, memory::format_tag::ndhwc);
        concat::primitive_desc pd(dst_md, 1, srcs, cpu(), user_scratchpad());
        return new o2a_dnnl_concat{concat(pd), srcs, dst_md, memory(pd.scratchpad_desc(), cpu()),
                                   {}};
    } catch (const std::exception& e) {
        set_err(err, errlen, e.what());
        return nullptr;
    }
}

int o2a_dnnl_concat_exec(o2a_dnnl_concat* c, const void* const* srcs, void* dst, char* err,
                         size_t errlen) {
    try {
        std::lock_guard<std::mutex> lock(c->mu);
        stream s(cpu());
        std::unordered_map<int, memory> args;
        for (size_t i = 0; i < c->srcs.size(); i++)
            args.insert({DNNL_ARG_MULTIPLE_SRC + (int)i,
                         memory(c->srcs[i], cpu(), const_cast<void*>(srcs[i]))});
        args.insert({DNNL_ARG_DST, memory(c->dst, cpu(), dst)});
        args.insert({DNNL_ARG_SCRATCHPAD, c->scratch});
        c->prim.execute(s, args);
        s.wait();
        return 0;
    } catch (const std::exception& e) {
        set_err(err, errlen, e.what());
        return 1;
    }
}

void o2a_dnnl_concat_destroy(o2a_dnnl_concat* c) { delete c; }

// The implementation oneDNN chose, e.g. "brgconv:avx512_core_amx_bf16".
const char* o2a_dnnl_conv_impl(const o2a_dnnl_conv* c) { return c->impl.c_str(); }

void o2a_dnnl_conv_destroy(o2a_dnnl_conv* c) { delete c; }

}  // extern "C"
