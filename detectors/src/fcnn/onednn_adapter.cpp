// The one file of the FCNN detector where oneDNN types appear: the network of
// detectors/src/fcnn/architecture.cpp as oneDNN 2.6 primitives (dnnl.hpp), made once per input
// size and reused for every frame of that size.
//
// Layout: activations are NHWC (oneDNN's brgemm convolutions pick it for these widths when given
// format `any`; its blocked nChw16c kernels pad 12- and 24-channel maps to 16 and 32 and were
// slower), weights in whatever layout the primitive asks for (`any`), reordered once. ReLU is a
// post-op of its convolution.
//
// Deconvolutions: oneDNN 2.6's 4x4 stride-2 deconvolution (its convolution backward-data JIT)
// ran at ~1 GMAC/s here, 10x slower than its convolutions. A 4x4 stride-2 pad-1 transposed
// convolution is four 2x2 convolutions, one per output phase (the sub-pixel view of Shi et al.,
// CVPR 2016): out(2m + a, 2n + b) takes inputs m - 1 + a + r, n - 1 + b + s (r, s in {0, 1})
// with kernel taps (3 - a - 2r, 3 - b - 2s). All four phases are one 2x2 convolution with pad 1
// and 4 x out channels over (H + 1) x (W + 1) (phase (a, b) of output (m, n) sits at
// (m + a, n + b)), then one strided reorder puts the phases in place: the pixel shuffle. It
// writes straight into the second half of the next concat's buffer (the encoder map is reordered
// into the first half), so there is no concat primitive. deconv0's shuffle into the caller's
// NCHW output is a loop of this file's own (shuffle_into_nchw): four strided reorders there
// wrote every cache line of the 22 MB output twice and were 7 % of a 672-cell frame.
//
// Debian's libdnnl 2.6 runs on OpenMP (dnnl_config.h: DNNL_CPU_RUNTIME_OMP): the thread count
// is OpenMP's, set on the calling thread before each forward pass.
#include <omp.h>

#include <atomic>
#include <dnnl.hpp>
#include <functional>
#include <lb/core/error.hpp>
#include <map>
#include <optional>
#include <unordered_map>

#include "engine.hpp"

namespace lb {
namespace {

using dnnl::memory;
using Tag = memory::format_tag;
using Dt = memory::data_type;

std::atomic<int> g_threads{0};  // set_fcnn_threads; 0 = OpenMP's default

struct Step {
  dnnl::primitive prim;
  std::unordered_map<int, memory> args;
};

// A deconvolution before its pixel shuffle: (H + 1) x (W + 1) x 4 OC, NHWC (see the top).
struct Phases {
  memory raw;
  int h = 0, w = 0, oc = 0;
};

// Everything one input size needs.
struct Plan {
  int channels = 0, rows = 0, cols = 0;
  memory user_in;  // 1 x C x H x W f32 NCHW, pointed at the frame's features
  Phases out;      // deconv0's phases (f32), shuffled into the caller's output after the steps
  std::vector<memory> keep;  // weights the steps refer to
  std::vector<Step> steps;
};

using Dims = memory::dims;

// Phase (a, b) of the phases' buffer as a 1 x OC x H x W view: cell (m, n) at row m + a, column
// n + b, channels (2a + b) OC ..; `offset` [elements] is where the view starts.
memory::desc phase_view(const Phases& p, Dt dt, int a, int b, memory::dim* offset) {
  const memory::dim pix = 4 * p.oc, row = (p.w + 1) * pix;
  *offset = a * row + b * pix + (2 * a + b) * p.oc;
  return memory::desc({1, p.oc, p.h, p.w}, dt, Dims{(p.h + 1) * row, 1, row, pix});
}

// Where phase (a, b) goes in an NHWC 2H x 2W map of `pix` channels per cell (a concat's 2 OC):
// cells (2m + a, 2n + b).
memory::desc nhwc_phase_view(const Phases& p, memory::dim pix, Dt dt, int a, int b,
                             memory::dim* offset) {
  const memory::dim row = 2 * p.w * pix;
  *offset = a * row + b * pix;
  return memory::desc({1, p.oc, p.h, p.w}, dt, Dims{2 * p.h * row, 1, 2 * row, 2 * pix});
}

// The pixel shuffle of the network's last deconvolution into an NCHW OC x 2H x 2W float map:
// out(c, 2m + a, 2n + b) = phases(m + a, n + b, (2a + b) OC + c), exact copies, one pass over
// the output (rows split over OpenMP's team, which does not change a value).
void shuffle_into_nchw(const Phases& p, float* out) {
  const float* raw = static_cast<const float*>(p.raw.get_data_handle());
  const std::ptrdiff_t pix = 4 * p.oc, row = static_cast<std::ptrdiff_t>(p.w + 1) * pix;
  const std::ptrdiff_t out_w = 2 * p.w, out_h = 2 * p.h, plane = out_w * out_h;
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t y = 0; y < out_h; ++y) {
    const std::ptrdiff_t a = y % 2;
    const float* src = raw + (y / 2 + a) * row + 2 * a * p.oc;  // phase (a, 0) at column 0
    for (int c = 0; c < p.oc; ++c) {
      float* dst = out + c * plane + y * out_w;
      const float* s0 = src + c;               // (a, 0): cell (m + a, n)
      const float* s1 = src + pix + p.oc + c;  // (a, 1): cell (m + a, n + 1)
      for (int n = 0; n < p.w; ++n) {
        dst[2 * n] = s0[n * pix];
        dst[2 * n + 1] = s1[n * pix];
      }
    }
  }
}

memory::desc nhwc(int c, int h, int w, Dt dt) { return {{1, c, h, w}, dt, Tag::nhwc}; }

// The 4x4 stride-2 pad-1 deconvolution's blob (in, out, 4, 4) as the 2x2 convolution's
// (4 out, in, 2, 2): output channel (2a + b) OC + o, tap (r, s) = deconv tap (3 - a - 2r,
// 3 - b - 2s); the bias repeated per phase.
FcnnLayerWeights phase_weights(const FcnnLayer& l, const FcnnLayerWeights& w) {
  const int in = l.in_channels, oc = l.out_channels;
  FcnnLayerWeights p;
  p.shape = {4 * oc, in, 2, 2};
  p.weight.resize(static_cast<std::size_t>(16) * oc * in);
  p.bias.resize(4 * oc);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int o = 0; o < oc; ++o) {
        const int po = (2 * a + b) * oc + o;
        p.bias[po] = w.bias[o];
        for (int i = 0; i < in; ++i)
          for (int r = 0; r < 2; ++r)
            for (int s = 0; s < 2; ++s)
              p.weight[((static_cast<std::size_t>(po) * in + i) * 2 + r) * 2 + s] =
                  w.weight[((static_cast<std::size_t>(i) * oc + o) * 4 + (3 - a - 2 * r)) * 4 +
                           (3 - b - 2 * s)];
      }
  return p;
}

class OneDnnNet final : public FcnnNet::Impl {
 public:
  OneDnnNet(const FcnnArchitecture& arch, const FcnnWeights& weights, FcnnPrecision precision)
      : arch_(arch), dt_(precision == FcnnPrecision::kBf16 ? Dt::bf16 : Dt::f32) {
    for (const FcnnLayer& l : arch_.layers) {
      if (l.kind == FcnnLayerKind::kConcat) continue;
      if (l.kind == FcnnLayerKind::kDeconv && (l.kernel != 4 || l.stride != 2 || l.pad != 1))
        throw RuntimeError("fcnn: oneDNN backend: deconvolution '" + l.name +
                           "' is not 4x4 stride 2 pad 1");
      weights_[l.name] = l.kind == FcnnLayerKind::kDeconv ? phase_weights(l, weights.at(l.name))
                                                          : weights.at(l.name);
    }
  }
  void forward(const FcnnFeatures& f, FcnnRawOutput& out) override;

 private:
  Plan make_plan(int channels, int rows, int cols);
  memory conv(const FcnnLayer& l, const memory& src, int kernel, int pad_l, int pad_r, int oc,
              Dt dst_dt, Plan& plan);
  void reorder(const memory& src, const memory& dst, Plan& plan);
  using ViewFn = std::function<memory::desc(int a, int b, memory::dim* offset)>;
  void shuffle(const Phases& p, Dt dt, char* base, const ViewFn& view, Plan& plan);
  memory concat(const memory& enc, const Phases& p, Plan& plan);
  memory put_weights(const memory::desc& user, const memory::desc& want, const float* data);

  FcnnArchitecture arch_;
  FcnnWeights weights_;  // deconvolutions already as their 2x2 phase convolutions
  Dt dt_;                // activations and weights
  dnnl::engine engine_{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream_{engine_};
  std::optional<Plan> plan_;
};

void OneDnnNet::reorder(const memory& src, const memory& dst, Plan& plan) {
  plan.steps.push_back({dnnl::reorder(src, dst), {{DNNL_ARG_FROM, src}, {DNNL_ARG_TO, dst}}});
}

// Weights or bias from the float blob into the layout the primitive asked for, once.
memory OneDnnNet::put_weights(const memory::desc& user, const memory::desc& want,
                              const float* data) {
  memory src(user, engine_, const_cast<float*>(data));  // only read
  memory dst(want, engine_);
  dnnl::reorder(src, dst).execute(stream_, src, dst);
  return dst;
}

// A stride-1/2 convolution (NHWC in and out) with the layer's ReLU; `kernel`, the pads and `oc`
// are the layer's, or for a deconvolution those of its 2x2 phase convolution.
memory OneDnnNet::conv(const FcnnLayer& l, const memory& src_in, int kernel, int pad_l, int pad_r,
                       int oc, Dt dst_dt, Plan& plan) {
  const Dims& in = src_in.get_desc().dims();
  const int h = static_cast<int>(in[2]), w = static_cast<int>(in[3]);
  const int stride = l.kind == FcnnLayerKind::kDeconv ? 1 : l.stride;
  const int oh = (h + pad_l + pad_r - kernel) / stride + 1;
  const int ow = (w + pad_l + pad_r - kernel) / stride + 1;
  const memory::desc src_md = nhwc(l.in_channels, h, w, dt_);
  memory src = src_in;
  if (src_in.get_desc() != src_md) {  // the network's input: NCHW f32
    src = memory(src_md, engine_);
    reorder(src_in, src, plan);
  }
  const memory::desc w_md({oc, l.in_channels, kernel, kernel}, dt_, Tag::any);
  const memory::desc b_md({oc}, Dt::f32, Tag::any);
  const memory::desc dst_md = nhwc(oc, oh, ow, dst_dt);
  dnnl::primitive_attr attr;
  if (l.relu) {
    dnnl::post_ops ops;
    ops.append_eltwise(1.0f, dnnl::algorithm::eltwise_relu, 0.0f, 0.0f);
    attr.set_post_ops(ops);
  }
  const dnnl::convolution_forward::desc d(
      dnnl::prop_kind::forward_inference, dnnl::algorithm::convolution_direct, src_md, w_md, b_md,
      dst_md, Dims{stride, stride}, Dims{pad_l, pad_l}, Dims{pad_r, pad_r});
  const dnnl::convolution_forward::primitive_desc pd(d, attr, engine_);
  const FcnnLayerWeights& lw = weights_.at(l.name);
  plan.keep.push_back(put_weights({{oc, l.in_channels, kernel, kernel}, Dt::f32, Tag::oihw},
                                  pd.weights_desc(), lw.weight.data()));
  const memory wm = plan.keep.back();
  plan.keep.push_back(put_weights({{oc}, Dt::f32, Tag::x}, pd.bias_desc(), lw.bias.data()));
  const memory bm = plan.keep.back();
  memory dst(pd.dst_desc(), engine_);
  plan.steps.push_back(
      {dnnl::convolution_forward(pd),
       {{DNNL_ARG_SRC, src}, {DNNL_ARG_WEIGHTS, wm}, {DNNL_ARG_BIAS, bm}, {DNNL_ARG_DST, dst}}});
  return dst;
}

// The four reorders that put a deconvolution's phases in place: phase (a, b) into
// `view(a, b, &offset)` at `base` + offset elements.
void OneDnnNet::shuffle(const Phases& p, Dt dt, char* base, const ViewFn& view, Plan& plan) {
  const auto esize = static_cast<memory::dim>(memory::data_type_size(dt));
  char* raw = static_cast<char*>(p.raw.get_data_handle());
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      memory::dim from = 0, to = 0;
      const memory::desc src = phase_view(p, dt, a, b, &from);
      const memory::desc dst = view(a, b, &to);  // sets `to` before it is used below
      reorder(memory(src, engine_, raw + from * esize), memory(dst, engine_, base + to * esize),
              plan);
    }
}

// concat(encoder map, deconvolution) as one NHWC buffer, each written into its half.
memory OneDnnNet::concat(const memory& enc, const Phases& p, Plan& plan) {
  const memory::dim c = 2 * p.oc, h = 2 * p.h, w = 2 * p.w;
  memory buf(nhwc(static_cast<int>(c), static_cast<int>(h), static_cast<int>(w), dt_), engine_);
  char* base = static_cast<char*>(buf.get_data_handle());
  reorder(enc,
          memory(memory::desc({1, p.oc, h, w}, dt_, Dims{h * w * c, 1, w * c, c}), engine_, base),
          plan);
  const auto esize = static_cast<memory::dim>(memory::data_type_size(dt_));
  shuffle(
      p, dt_, base + p.oc * esize,
      [&](int a, int b, memory::dim* off) { return nhwc_phase_view(p, c, dt_, a, b, off); }, plan);
  return buf;
}

Plan OneDnnNet::make_plan(int channels, int rows, int cols) {
  Plan plan;
  plan.channels = channels, plan.rows = rows, plan.cols = cols;
  plan.user_in = memory({{1, channels, rows, cols}, Dt::f32, Tag::nchw}, engine_, DNNL_MEMORY_NONE);
  std::map<std::string, memory> maps{{arch_.input_name, plan.user_in}};  // dense NHWC
  std::map<std::string, Phases> phases;  // deconvolutions waiting for their shuffle
  for (const FcnnLayer& l : arch_.layers) {
    if (l.kind == FcnnLayerKind::kConv) {
      maps[l.name] =
          conv(l, maps.at(l.inputs[0]), l.kernel, l.pad, l.pad, l.out_channels, dt_, plan);
    } else if (l.kind == FcnnLayerKind::kDeconv) {
      const memory& src = maps.at(l.inputs[0]);
      const bool last = l.name == arch_.output_name;  // writes float, whatever the precision
      Phases& p = phases[l.name];
      p.h = static_cast<int>(src.get_desc().dims()[2]);
      p.w = static_cast<int>(src.get_desc().dims()[3]);
      p.oc = l.out_channels;
      p.raw = conv(l, src, 2, 1, 1, 4 * l.out_channels, last ? Dt::f32 : dt_, plan);
      if (last) plan.out = p;
    } else {
      maps[l.name] = concat(maps.at(l.inputs[0]), phases.at(l.inputs[1]), plan);
    }
  }
  if (!plan.out.raw) throw RuntimeError("fcnn: oneDNN backend: the output is not a deconvolution");
  stream_.wait();  // the weight reorders
  return plan;
}

void OneDnnNet::forward(const FcnnFeatures& f, FcnnRawOutput& out) {
  if (f.channels != arch_.in_channels || f.rows % 32 != 0 || f.cols % 32 != 0 || f.rows <= 0 ||
      f.cols <= 0 || f.data.size() != static_cast<std::size_t>(f.channels) * f.rows * f.cols)
    throw RuntimeError("fcnn: oneDNN input is not " + std::to_string(arch_.in_channels) +
                       " x H x W with H, W multiples of 32");
  if (const int n = g_threads.load(); n > 0) omp_set_num_threads(n);
  out.rows = f.rows;
  out.cols = f.cols;
  out.data.resize(static_cast<std::size_t>(kFcnnOutputChannels) * f.rows * f.cols);
  try {
    if (!plan_ || plan_->channels != f.channels || plan_->rows != f.rows || plan_->cols != f.cols)
      plan_ = make_plan(f.channels, f.rows, f.cols);
    plan_->user_in.set_data_handle(const_cast<float*>(f.data.data()));  // only read
    for (Step& s : plan_->steps) s.prim.execute(stream_, s.args);
    stream_.wait();
    shuffle_into_nchw(plan_->out, out.data.data());
  } catch (const dnnl::error& e) {
    plan_.reset();
    throw RuntimeError(std::string("fcnn: oneDNN inference failed: ") + e.what());
  }
}

}  // namespace

std::unique_ptr<FcnnNet::Impl> build_onednn_net(const FcnnArchitecture& arch,
                                                const FcnnWeights& weights,
                                                FcnnPrecision precision) {
  require_fcnn_precision(precision);
  try {
    return std::make_unique<OneDnnNet>(arch, weights, precision);
  } catch (const dnnl::error& e) {
    throw RuntimeError(std::string("fcnn: oneDNN: ") + e.what());
  }
}

void require_fcnn_precision(FcnnPrecision precision) {
  if (!fcnn_precision_available(precision))
    throw RuntimeError(std::string("fcnn: precision '") + to_string(precision) +
                       "' needs a CPU with AVX512_BF16 (oneDNN's avx512_core_bf16)");
}

void set_onednn_threads(int threads) {
  if (threads > 0) g_threads = threads;
}

bool fcnn_precision_available(FcnnPrecision precision) {
  if (precision != FcnnPrecision::kBf16) return true;  // fp32, or auto (falls back to fp32)
  const dnnl::cpu_isa isa = dnnl::get_effective_cpu_isa();
  return isa == dnnl::cpu_isa::avx512_core_bf16 || isa == dnnl::cpu_isa::avx512_core_amx;
}

}  // namespace lb
