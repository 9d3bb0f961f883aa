// The one file of the FCNN detector where OpenCV types appear: model loading, the in-memory
// network builder, inference through cv::dnn, and reading a file's blobs for oneDNN.
#include <algorithm>
#include <lb/core/error.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/dnn/all_layers.hpp>
#include <stdexcept>

#include "engine.hpp"

namespace lb {
namespace {

class OpenCvNet final : public FcnnNet::Impl {
 public:
  cv::dnn::Net net;
  std::string output_name;
  void forward(const FcnnFeatures& f, FcnnRawOutput& out) override;

 private:
  std::vector<cv::Mat> outs_;  // views of the net's own output blobs, kept across frames
};

void select_backend(cv::dnn::Net& net, FcnnBackend backend) {
  require_fcnn_backend(backend);
  if (backend == FcnnBackend::kCuda) {
    net.setPreferableBackend(cv::dnn::DNN_BACKEND_CUDA);
    net.setPreferableTarget(cv::dnn::DNN_TARGET_CUDA);
    return;
  }
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
}

cv::Mat to_mat(const std::vector<int>& shape, const std::vector<float>& values) {
  cv::Mat m(static_cast<int>(shape.size()), shape.data(), CV_32F);
  std::copy(values.begin(), values.end(), m.ptr<float>());
  return m;
}

// A conv/deconv layer's parameters in OpenCV's (Caffe-style) vocabulary.
cv::dnn::LayerParams conv_params(const FcnnLayer& l, const FcnnLayerWeights& w) {
  cv::dnn::LayerParams p;
  p.name = l.name;
  p.type = l.kind == FcnnLayerKind::kConv ? "Convolution" : "Deconvolution";
  p.set("kernel_size", l.kernel);
  p.set("stride", l.stride);
  p.set("pad", l.pad);
  p.set("num_output", l.out_channels);
  p.set("bias_term", true);
  p.blobs = {to_mat(w.shape, w.weight), to_mat({1, l.out_channels}, w.bias)};
  return p;
}

}  // namespace

bool fcnn_cuda_available() {
  const std::vector<cv::dnn::Target> targets =
      cv::dnn::getAvailableTargets(cv::dnn::DNN_BACKEND_CUDA);
  return std::find(targets.begin(), targets.end(), cv::dnn::DNN_TARGET_CUDA) != targets.end();
}

void set_fcnn_threads(int threads) {
  if (threads > 0) cv::setNumThreads(threads);
  set_onednn_threads(threads);
}

namespace {

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

// readNetFromONNX / readNetFromCaffe with the project's messages.
cv::dnn::Net read_net(const std::string& model_path, const std::string& weights_path) {
  const std::string weights = fcnn_caffe_weights(model_path, weights_path);
  cv::dnn::Net net;
  // The importers log their own "[ERROR:0@...]" line before they throw: ours is the message.
  cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  try {
    net = weights.empty() ? cv::dnn::readNetFromONNX(model_path)
                          : cv::dnn::readNetFromCaffe(model_path, weights);
  } catch (const cv::Exception& e) {
    // e.what() is several lines (version, source file); the reason alone is one line.
    throw RuntimeError("fcnn: OpenCV cannot load '" + model_path +
                       "': " + (e.err.empty() ? std::string("unreadable model") : one_line(e.err)));
  }
  if (net.empty()) throw RuntimeError("fcnn: '" + model_path + "' holds no network");
  return net;
}

}  // namespace

void require_fcnn_backend(FcnnBackend backend) {
  if (backend == FcnnBackend::kCuda && !fcnn_cuda_available())
    throw RuntimeError("fcnn: backend 'cuda' requested but this OpenCV has no CUDA DNN backend");
}

std::unique_ptr<FcnnNet::Impl> load_opencv_net(const std::string& model_path,
                                               const std::string& weights_path,
                                               FcnnBackend backend) {
  auto impl = std::make_unique<OpenCvNet>();
  impl->net = read_net(model_path, weights_path);
  // Apollo's Caffe model is read at its 12-channel "deconv0"; an ONNX export names it the same.
  impl->output_name = impl->net.getLayerId("deconv0") >= 0 ? "deconv0" : "";
  select_backend(impl->net, backend);
  return impl;
}

std::unique_ptr<FcnnNet::Impl> build_opencv_net(const FcnnArchitecture& arch,
                                                const FcnnWeights& weights, FcnnBackend backend) {
  auto impl = std::make_unique<OpenCvNet>();
  cv::dnn::Net& net = impl->net;
  net.setInputsNames({arch.input_name});
  std::map<std::string, int> blob_layer{{arch.input_name, 0}};  // layer 0 is the input
  for (const FcnnLayer& l : arch.layers) {
    if (l.kind == FcnnLayerKind::kConcat) {
      cv::dnn::LayerParams p;
      p.set("axis", 1);
      const int id = net.addLayer(l.name, "Concat", p);
      for (int i = 0; i < 2; ++i) net.connect(blob_layer.at(l.inputs[i]), 0, id, i);
      blob_layer[l.name] = id;
      continue;
    }
    cv::dnn::LayerParams p = conv_params(l, weights.at(l.name));
    int id = net.addLayer(l.name, p.type, p);
    net.connect(blob_layer.at(l.inputs[0]), 0, id, 0);
    if (l.relu) {
      cv::dnn::LayerParams r;
      const int relu = net.addLayer(l.name + "_relu", "ReLU", r);
      net.connect(id, 0, relu, 0);
      id = relu;
    }
    blob_layer[l.name] = id;
  }
  impl->output_name = arch.output_name;
  select_backend(net, backend);
  return impl;
}

void OpenCvNet::forward(const FcnnFeatures& f, FcnnRawOutput& r) {
  const int in_shape[4] = {1, f.channels, f.rows, f.cols};
  // The feature buffer is wrapped, not copied; OpenCV only reads it.
  const cv::Mat in(4, in_shape, CV_32F, const_cast<float*>(f.data.data()));
  try {
    net.setInput(in);
    // Into views of the net's own blobs, which OpenCV keeps while the input size stays.
    net.forward(outs_, output_name);
  } catch (const cv::Exception& e) {
    throw RuntimeError(std::string("fcnn: inference failed: ") + e.what());
  }
  const cv::Mat out = outs_.empty() ? cv::Mat() : outs_[0];
  if (out.dims != 4 || out.size[0] != 1 || out.size[1] != kFcnnOutputChannels ||
      out.size[2] != f.rows || out.size[3] != f.cols || out.type() != CV_32F)
    throw RuntimeError("fcnn: the network output is not 1 x 12 x " + std::to_string(f.rows) +
                       " x " + std::to_string(f.cols));
  r.rows = f.rows;
  r.cols = f.cols;
  const cv::Mat cont = out.isContinuous() ? out : out.clone();
  r.data.assign(cont.ptr<float>(), cont.ptr<float>() + cont.total());  // reuses r's storage
}

namespace {

// The conv/deconv layers of a net read from a file, in file order, with their geometry.
struct FileConv {
  std::string name;
  bool deconv = false;
  int kernel = 0, stride = 0, pad = 0;
  FcnnLayerWeights w;
};

std::vector<int> mat_shape(const cv::Mat& m) {
  return std::vector<int>(m.size.p, m.size.p + m.dims);
}

FcnnLayerWeights to_weights(const cv::Ptr<cv::dnn::Layer>& l, const std::string& file) {
  if (l->blobs.empty() || l->blobs[0].dims != 4 || l->blobs[0].type() != CV_32F)
    throw RuntimeError("fcnn: '" + file + "': layer '" + l->name + "' has no 4-d float weights");
  FcnnLayerWeights w;
  const cv::Mat wm = l->blobs[0].isContinuous() ? l->blobs[0] : l->blobs[0].clone();
  w.shape = mat_shape(wm);
  w.weight.assign(wm.ptr<float>(), wm.ptr<float>() + wm.total());
  const int oc = l->type == "Deconvolution" ? w.shape[1] : w.shape[0];
  w.bias.assign(oc, 0.0f);
  if (l->blobs.size() > 1) {
    const cv::Mat b = l->blobs[1].isContinuous() ? l->blobs[1] : l->blobs[1].clone();
    if (b.total() != static_cast<std::size_t>(oc) || b.type() != CV_32F)
      throw RuntimeError("fcnn: '" + file + "': layer '" + l->name + "' has the wrong bias");
    w.bias.assign(b.ptr<float>(), b.ptr<float>() + b.total());
  }
  return w;
}

std::vector<FileConv> file_convs(cv::dnn::Net& net, const std::string& file, int* relus) {
  std::vector<FileConv> out;
  *relus = 0;
  for (const std::string& name : net.getLayerNames()) {
    const cv::Ptr<cv::dnn::Layer> l = net.getLayer(name);
    if (l->type == "ReLU") ++*relus;
    if (l->type != "Convolution" && l->type != "Deconvolution") continue;
    const auto* c = dynamic_cast<const cv::dnn::BaseConvolutionLayer*>(l.get());
    if (!c || c->kernel_size.size() != 2 || c->strides.size() != 2 || c->pads_begin.size() != 2)
      throw RuntimeError("fcnn: '" + file + "': layer '" + name + "' is not a 2-d convolution");
    FileConv fc;
    fc.name = name;
    fc.deconv = l->type == "Deconvolution";
    fc.kernel = static_cast<int>(c->kernel_size[0]);
    fc.stride = static_cast<int>(c->strides[0]);
    fc.pad = static_cast<int>(c->pads_begin[0]);
    const bool square = c->kernel_size[1] == c->kernel_size[0] && c->strides[1] == c->strides[0] &&
                        c->pads_begin[1] == c->pads_begin[0] && c->pads_end == c->pads_begin;
    if (!square) throw RuntimeError("fcnn: '" + file + "': layer '" + name + "' is not square");
    fc.w = to_weights(l, file);
    out.push_back(std::move(fc));
  }
  return out;
}

}  // namespace

FcnnFileNet read_fcnn_file(const std::string& model_path, const std::string& weights_path) {
  cv::dnn::Net net = read_net(model_path, weights_path);
  int relus = 0;
  std::vector<FileConv> convs = file_convs(net, model_path, &relus);
  const auto fail = [&](const std::string& why) {
    return RuntimeError("fcnn: '" + model_path + "' is not the project's FCNN (" + why +
                        "): backend 'onednn' runs only detectors/src/fcnn/architecture.cpp");
  };
  if (convs.empty() || convs[0].w.shape.size() != 4) throw fail("no convolution");
  // conv0_1 gives the input channels and the variant (24 outputs: full, 12: compact).
  const int c0 = convs[0].w.shape[0];
  if (c0 != 24 && c0 != 12) throw fail("conv0_1 has " + std::to_string(c0) + " outputs");
  FcnnFileNet r;
  r.arch =
      fcnn_architecture(c0 == 24 ? FcnnVariant::kFull : FcnnVariant::kCompact, convs[0].w.shape[1]);
  std::size_t k = 0;
  int arch_relus = 0;
  for (const FcnnLayer& l : r.arch.layers) {
    if (l.kind == FcnnLayerKind::kConcat) continue;
    arch_relus += l.relu ? 1 : 0;
    if (k >= convs.size()) throw fail(std::to_string(convs.size()) + " convolutions");
    FileConv& fc = convs[k++];
    if (fc.deconv != (l.kind == FcnnLayerKind::kDeconv) || fc.kernel != l.kernel ||
        fc.stride != l.stride || fc.pad != l.pad || fc.w.shape != fcnn_weight_shape(l))
      throw fail("layer '" + fc.name + "' does not match " + l.name);
    r.weights[l.name] = std::move(fc.w);
  }
  if (k != convs.size()) throw fail(std::to_string(convs.size()) + " convolutions");
  if (relus != arch_relus) throw fail(std::to_string(relus) + " ReLU layers");
  return r;
}

}  // namespace lb
