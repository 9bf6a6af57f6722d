#include "seekd/vision/category_detector.hpp"

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

namespace seekd::vision {

namespace {

constexpr int kInput = 300;  // the model's input, square

}  // namespace

Result<std::unique_ptr<CategoryDetector>> CategoryDetector::Load(
    const std::filesystem::path& models_dir, const ModelSpec& spec, SsdDecodeOptions decode) {
  auto model = ReadModel(models_dir, spec);
  if (!model.ok()) return model.status();
  auto graph = ReadTfliteGraph(model->bytes, model->path.string());
  if (!graph.ok()) return graph.status();
  auto net = BuildNet(*graph, model->path.string());
  if (!net.ok()) return net.status();
  std::unique_ptr<CategoryDetector> d(new CategoryDetector);
  d->labels_ = std::move(model->labels);
  d->net_ = std::move(net).value();
  d->anchors_ = SsdAnchors({.input_width = kInput, .input_height = kInput});
  d->decode_ = decode;
  return d;
}

Result<std::vector<CategoryBox>> CategoryDetector::Detect(const cv::Mat& frame) {
  if (frame.empty() || frame.depth() != CV_8U || (frame.channels() != 1 && frame.channels() != 3)) {
    return Status::InvalidArgument("a category detector takes a non-empty 8-bit BGR or grey frame");
  }
  cv::Mat bgr = frame;
  if (frame.channels() == 1) cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
  // The model's input: RGB, each channel scaled from [0, 255] to [-1, 1].
  const cv::Mat blob = cv::dnn::blobFromImage(bgr, 1 / 127.5, {kInput, kInput},
                                              {127.5, 127.5, 127.5}, true, false);
  std::vector<cv::Mat> out;
  {
    std::scoped_lock lock(mutex_);
    net_.net.setInput(blob);
    net_.net.forward(out, std::vector<cv::String>(net_.outputs.begin(), net_.outputs.end()));
  }
  if (out.size() != 2 || out[0].dims != 3 || out[1].dims != 3) {
    return Status::Internal("the category detector's network gave outputs of another shape");
  }
  const bool scores_first = out[0].size[2] == static_cast<int>(labels_.size());
  return DecodeSsd(scores_first ? out[1] : out[0], scores_first ? out[0] : out[1], anchors_,
                   frame.size(), decode_);
}

}  // namespace seekd::vision
