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
#include <omp.h>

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

// Every primitive is created under this one lock. oneDNN 2.6.3 (Debian's)
// sometimes makes a wrong convolution when two threads create convolutions
// at once, inference or training ones: every later run of it is wrong, in
// f32 and bf16 alike (relative errors from 0.8 to 1e37, from garbage reads).
// Measured on Zen 4 (brgconv:avx512_core and avx512_core_bf16) with the
// test `concurrent_creation_gives_correct_primitives` (6 threads creating
// 3-channel stems, C3D's and I3D's first layer, and training convolutions):
// 39 of 100 runs failed unlocked; 13 of 100 with only inference
// convolutions locked (training ones still created beside them); 0 of 100
// with inference and training convolutions locked, and 0 of 300 with every
// creation locked. Where in the library the race lies was not found.
// Reorders were not seen to race but take the lock too: creation happens
// once per layer and shape, so serialising it costs next to nothing, and
// executions (the per-clip work) still run concurrently.
std::mutex& creation_mu() {
    static std::mutex mu;
    return mu;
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
// The output dims [n, oc, d, h, w] of a convolution into `dst`; false, with
// the message set, for an input smaller than the kernel or a zero stride.
bool conv_dst(const int64_t* src_dims, int64_t oc, const int64_t* kernel, const int64_t* stride,
              const int64_t* pad_l, const int64_t* pad_r, memory::dims& dst, char* err,
              size_t errlen) {
    dst = {src_dims[0], oc, 0, 0, 0};
    for (int i = 0; i < 3; i++) {
        int64_t span = src_dims[2 + i] + pad_l[i] + pad_r[i] - kernel[i];
        if (span < 0 || stride[i] <= 0) {
            set_err(err, errlen, "input smaller than the kernel, or a zero stride");
            return false;
        }
        dst[2 + i] = span / stride[i] + 1;
    }
    return true;
}

primitive_attr user_scratchpad() {
    primitive_attr a;
    a.set_scratchpad_mode(scratchpad_mode::user);
    return a;
}

}  // namespace

extern "C" {

// Caps the ISA oneDNN dispatches to at AVX2 (with FMA) for the rest of the
// process; 0 on success. Must come before the first primitive is created
// (oneDNN refuses it afterwards).
int o2a_dnnl_cap_isa_avx2(char* err, size_t errlen) {
    try {
        set_max_cpu_isa(cpu_isa::avx2);
        return 0;
    } catch (const error& e) {
        set_err(err, errlen, e.what());
        return 1;
    }
}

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
    std::lock_guard<std::mutex> creating(creation_mu());
    try {
        memory::dims src = {src_dims[0], src_dims[1], src_dims[2], src_dims[3], src_dims[4]};
        memory::dims dst;
        if (!conv_dst(src_dims, oc, kernel, stride, pad_l, pad_r, dst, err, errlen)) return nullptr;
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
    std::lock_guard<std::mutex> creating(creation_mu());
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
    std::lock_guard<std::mutex> creating(creation_mu());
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
    std::lock_guard<std::mutex> creating(creation_mu());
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

// ---- Training: one 3D convolution's forward, backward-data and
// backward-weights passes on the caller's plain tensors (NCDHW f32
// activations and gradients, OIDHW f32 weights, as candle holds them), no
// fused activation. Each primitive uses the layouts it picks (format any);
// the reorders between those and the plain layouts are built once, with
// buffers allocated once, and skipped where the layouts already agree.

namespace {

// One tensor's way into (or out of) a primitive: where the primitive's
// layout differs from the caller's, a buffer in the primitive's layout and
// the reorder between them.
struct Staged {
    memory buf;
    reorder r;
    memory scratch;
    bool on = false;
};

// from -> to, with `to` (input) or `from` (output) the primitive's side.
Staged stage(const memory::desc& from, const memory::desc& to, const memory::desc& own) {
    Staged s;
    if (from == to) return s;
    reorder::primitive_desc pd(cpu(), from, cpu(), to, user_scratchpad());
    s.buf = memory(own, cpu());
    s.r = reorder(pd);
    s.scratch = memory(pd.scratchpad_desc(), cpu());
    s.on = true;
    return s;
}

// The memory a primitive reads for the caller's `user` input.
memory stage_in(stream& s, Staged& st, const memory::desc& md, const void* p) {
    memory user(md, cpu(), const_cast<void*>(p));
    if (!st.on) return user;
    st.r.execute(s, {{DNNL_ARG_FROM, user}, {DNNL_ARG_TO, st.buf}, {DNNL_ARG_SCRATCHPAD, st.scratch}});
    return st.buf;
}

// The memory a primitive writes for the caller's output (copied out by
// stage_out after the primitive ran).
memory stage_target(Staged& st, const memory::desc& md, void* p) {
    return st.on ? st.buf : memory(md, cpu(), p);
}

void stage_out(stream& s, Staged& st, const memory::desc& md, void* p) {
    if (!st.on) return;
    memory user(md, cpu(), p);
    st.r.execute(s, {{DNNL_ARG_FROM, st.buf}, {DNNL_ARG_TO, user}, {DNNL_ARG_SCRATCHPAD, st.scratch}});
}

}  // namespace

// The training primitives run on this many OpenMP threads, whatever the
// machine has: oneDNN's backward-weights pass splits its sums between
// threads, so its bits depend on their number (measured: 1 and 2 threads
// gave other losses from the first epoch). A fixed count keeps a
// pre-training's metrics the same on any thread count, at the price of
// idle cores on machines with more than two.
constexpr int kTrainThreads = 2;

// Sets the calling thread's OpenMP thread count for its lifetime, then
// restores it.
struct TrainThreads {
    int prev;
    TrainThreads() : prev(omp_get_max_threads()) { omp_set_num_threads(kTrainThreads); }
    ~TrainThreads() { omp_set_num_threads(prev); }
};

struct o2a_dnnl_conv_train {
    convolution_forward fwd;
    convolution_backward_data bwd_data;
    convolution_backward_weights bwd_weights;
    memory::desc src, wei, dst, bias;  // the caller's plain layouts
    Staged f_src, f_wei, f_dst;
    Staged d_diff_dst, d_wei, d_diff_src;
    Staged w_src, w_diff_dst, w_diff_wei;
    memory f_scratch, d_scratch, w_scratch;
    std::string impl;  // forward / backward-data / backward-weights
    std::mutex mu;
};

extern "C" {

// dims: src n, c, d, h, w; kernel, stride, pad_l, pad_r: d, h, w; oc output
// channels. f32 throughout.
o2a_dnnl_conv_train* o2a_dnnl_conv_train_create(const int64_t* src_dims, int64_t oc,
                                                const int64_t* kernel, const int64_t* stride,
                                                const int64_t* pad_l, const int64_t* pad_r,
                                                char* err, size_t errlen) {
    std::lock_guard<std::mutex> creating(creation_mu());
    try {
        TrainThreads pin;  // oneDNN fixes its work split when the primitive is made
        memory::dims src = {src_dims[0], src_dims[1], src_dims[2], src_dims[3], src_dims[4]};
        memory::dims dst;
        if (!conv_dst(src_dims, oc, kernel, stride, pad_l, pad_r, dst, err, errlen)) return nullptr;
        memory::dims wdims = {oc, src_dims[1], kernel[0], kernel[1], kernel[2]};
        memory::dims st = {stride[0], stride[1], stride[2]};
        memory::dims pl = {pad_l[0], pad_l[1], pad_l[2]};
        memory::dims pr = {pad_r[0], pad_r[1], pad_r[2]};
        auto f32 = memory::data_type::f32;
        auto any = memory::format_tag::any;
        memory::desc src_md(src, f32, memory::format_tag::ncdhw);
        memory::desc wei_md(wdims, f32, memory::format_tag::oidhw);
        memory::desc dst_md(dst, f32, memory::format_tag::ncdhw);
        memory::desc bias_md({oc}, f32, memory::format_tag::x);
        memory::desc src_any(src, f32, any), wei_any(wdims, f32, any), dst_any(dst, f32, any);
        auto attr = user_scratchpad();
        convolution_forward::primitive_desc fpd(
            convolution_forward::desc(prop_kind::forward_training, algorithm::convolution_direct,
                                      src_any, wei_any, bias_md, dst_any, st, pl, pr),
            attr, cpu());
        convolution_backward_data::primitive_desc dpd(
            convolution_backward_data::desc(algorithm::convolution_direct, src_any, wei_any,
                                            dst_any, st, pl, pr),
            attr, cpu(), fpd);
        convolution_backward_weights::primitive_desc wpd(
            convolution_backward_weights::desc(algorithm::convolution_direct, src_any, wei_any,
                                               bias_md, dst_any, st, pl, pr),
            attr, cpu(), fpd);
        auto c = new o2a_dnnl_conv_train{};
        c->fwd = convolution_forward(fpd);
        c->bwd_data = convolution_backward_data(dpd);
        c->bwd_weights = convolution_backward_weights(wpd);
        c->src = src_md;
        c->wei = wei_md;
        c->dst = dst_md;
        c->bias = bias_md;
        c->f_src = stage(src_md, fpd.src_desc(), fpd.src_desc());
        c->f_wei = stage(wei_md, fpd.weights_desc(), fpd.weights_desc());
        c->f_dst = stage(fpd.dst_desc(), dst_md, fpd.dst_desc());
        c->d_diff_dst = stage(dst_md, dpd.diff_dst_desc(), dpd.diff_dst_desc());
        c->d_wei = stage(wei_md, dpd.weights_desc(), dpd.weights_desc());
        c->d_diff_src = stage(dpd.diff_src_desc(), src_md, dpd.diff_src_desc());
        c->w_src = stage(src_md, wpd.src_desc(), wpd.src_desc());
        c->w_diff_dst = stage(dst_md, wpd.diff_dst_desc(), wpd.diff_dst_desc());
        c->w_diff_wei = stage(wpd.diff_weights_desc(), wei_md, wpd.diff_weights_desc());
        c->f_scratch = memory(fpd.scratchpad_desc(), cpu());
        c->d_scratch = memory(dpd.scratchpad_desc(), cpu());
        c->w_scratch = memory(wpd.scratchpad_desc(), cpu());
        c->impl = std::string(fpd.impl_info_str()) + " / " + dpd.impl_info_str() + " / " +
                  wpd.impl_info_str();
        return c;
    } catch (const std::exception& e) {
        set_err(err, errlen, e.what());
        return nullptr;
    }
}

}  // extern "C"

namespace {

// One pass of a training convolution: serialised per primitive, on the
// pinned thread count, errors reported as in the other entry points.
template <class F>
int train_pass(o2a_dnnl_conv_train* c, char* err, size_t errlen, F pass) {
    try {
        std::lock_guard<std::mutex> lock(c->mu);
        TrainThreads pin;
        stream s(cpu());
        pass(s);
        s.wait();
        return 0;
    } catch (const std::exception& e) {
        set_err(err, errlen, e.what());
        return 1;
    }
}

}  // namespace

extern "C" {

// dst = conv(src, wei) + bias.
int o2a_dnnl_conv_train_forward(o2a_dnnl_conv_train* c, const float* src, const float* wei,
                                const float* bias, float* dst, char* err, size_t errlen) {
    return train_pass(c, err, errlen, [&](stream& s) {
        memory x = stage_in(s, c->f_src, c->src, src);
        memory w = stage_in(s, c->f_wei, c->wei, wei);
        memory b(c->bias, cpu(), const_cast<float*>(bias));
        memory y = stage_target(c->f_dst, c->dst, dst);
        c->fwd.execute(s, {{DNNL_ARG_SRC, x},
                           {DNNL_ARG_WEIGHTS, w},
                           {DNNL_ARG_BIAS, b},
                           {DNNL_ARG_DST, y},
                           {DNNL_ARG_SCRATCHPAD, c->f_scratch}});
        stage_out(s, c->f_dst, c->dst, dst);
    });
}

// diff_src = the gradient of the input for the output's gradient diff_dst.
int o2a_dnnl_conv_train_backward_data(o2a_dnnl_conv_train* c, const float* diff_dst,
                                      const float* wei, float* diff_src, char* err,
                                      size_t errlen) {
    return train_pass(c, err, errlen, [&](stream& s) {
        memory dy = stage_in(s, c->d_diff_dst, c->dst, diff_dst);
        memory w = stage_in(s, c->d_wei, c->wei, wei);
        memory dx = stage_target(c->d_diff_src, c->src, diff_src);
        c->bwd_data.execute(s, {{DNNL_ARG_DIFF_DST, dy},
                                {DNNL_ARG_WEIGHTS, w},
                                {DNNL_ARG_DIFF_SRC, dx},
                                {DNNL_ARG_SCRATCHPAD, c->d_scratch}});
        stage_out(s, c->d_diff_src, c->src, diff_src);
    });
}

// diff_wei, diff_bias = the gradients of the weights and bias.
int o2a_dnnl_conv_train_backward_weights(o2a_dnnl_conv_train* c, const float* src,
                                         const float* diff_dst, float* diff_wei,
                                         float* diff_bias, char* err, size_t errlen) {
    return train_pass(c, err, errlen, [&](stream& s) {
        memory x = stage_in(s, c->w_src, c->src, src);
        memory dy = stage_in(s, c->w_diff_dst, c->dst, diff_dst);
        memory dw = stage_target(c->w_diff_wei, c->wei, diff_wei);
        memory db(c->bias, cpu(), diff_bias);
        c->bwd_weights.execute(s, {{DNNL_ARG_SRC, x},
                                   {DNNL_ARG_DIFF_DST, dy},
                                   {DNNL_ARG_DIFF_WEIGHTS, dw},
                                   {DNNL_ARG_DIFF_BIAS, db},
                                   {DNNL_ARG_SCRATCHPAD, c->w_scratch}});
        stage_out(s, c->w_diff_wei, c->wei, diff_wei);
    });
}

// Sets the calling thread's OpenMP thread count (for tests of the above).
void o2a_dnnl_set_threads(int n) { omp_set_num_threads(n); }

const char* o2a_dnnl_conv_train_impl(const o2a_dnnl_conv_train* c) { return c->impl.c_str(); }

void o2a_dnnl_conv_train_destroy(o2a_dnnl_conv_train* c) { delete c; }

}  // extern "C"
