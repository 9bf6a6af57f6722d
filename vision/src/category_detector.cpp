#include "seekd/vision/category_detector.hpp"

#include <cmath>
#include <string>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

namespace seekd::vision {

namespace {

constexpr int kInput = 300;  // the model's input, square
constexpr double kTileOverlap = 1.25;

}  // namespace

Result<std::unique_ptr<CategoryDetector>> CategoryDetector::Load(
    const std::filesystem::path& models_dir, const ModelSpec& spec, SsdDecodeOptions decode) {
  SEEKD_ASSIGN_OR_RETURN(auto model, ReadModel(models_dir, spec));
  SEEKD_ASSIGN_OR_RETURN(auto graph, ReadTfliteGraph(model.bytes, model.path.string()));
  SEEKD_ASSIGN_OR_RETURN(auto net, BuildNet(graph, model.path.string()));
  std::unique_ptr<CategoryDetector> d(new CategoryDetector);
  d->labels_ = std::move(model.labels);
  d->net_ = std::move(net);
  d->anchors_ = SsdAnchors({.input_width = kInput, .input_height = kInput});
  d->decode_ = decode;
  return d;
}

Result<std::vector<CategoryBox>> CategoryDetector::Detect(const cv::Mat& frame, int tiles) {
  if (frame.empty() || frame.depth() != CV_8U || (frame.channels() != 1 && frame.channels() != 3)) {
    return Status::InvalidArgument("a category detector takes a non-empty 8-bit BGR or grey frame");
  }
  if (tiles < 1 || tiles > kMaxTiles) {
    return Status::InvalidArgument(
        "category tiles must be 1 (the whole frame) to " + std::to_string(kMaxTiles) + ", not " +
        std::to_string(tiles));
  }
  cv::Mat bgr = frame;
  if (frame.channels() == 1) cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
  auto whole = Pass(bgr);
  if (!whole.ok() || tiles == 1) return whole;
  std::vector<CategoryBox> all = std::move(whole).value();
  for (const cv::Rect& tile : Tiles(bgr.size(), tiles)) {
    SEEKD_ASSIGN_OR_RETURN(auto found, Pass(bgr(tile)));
    for (CategoryBox b : found) {
      b.box.x += tile.x, b.box.y += tile.y;
      if (!CutByTile(b.box, tile, bgr.size())) all.push_back(b);
    }
  }
  return SuppressOverlaps(std::move(all), decode_.nms_iou);
}

Result<std::vector<CategoryBox>> CategoryDetector::Pass(const cv::Mat& bgr) {
  // The model's input: RGB, each channel scaled from [0, 255] to [-1, 1].
  const cv::Mat blob =
      cv::dnn::blobFromImage(bgr, 1 / 127.5, {kInput, kInput}, {127.5, 127.5, 127.5}, true, false);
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
                   bgr.size(), decode_);
}

std::vector<cv::Rect> CategoryDetector::Tiles(cv::Size frame, int n) {
  // n x n tiles, each a quarter wider and taller than a share of 1/n, spread edge to edge.
  auto spans = [n](int length) {
    const int size = std::min(length, static_cast<int>(std::ceil(length * kTileOverlap / n)));
    std::vector<std::pair<int, int>> out;
    for (int i = 0; i < n; ++i) out.emplace_back((length - size) * i / (n - 1), size);
    return out;
  };
  std::vector<cv::Rect> out;
  for (const auto& [y, h] : spans(frame.height))
    for (const auto& [x, w] : spans(frame.width)) out.emplace_back(x, y, w, h);
  return out;
}

bool CategoryDetector::CutByTile(const cv::Rect2d& box, const cv::Rect& tile, cv::Size frame) {
  constexpr double kMargin = 2;  // px: a box this close to a tile's inner edge runs over it
  return (tile.x > 0 && box.x < tile.x + kMargin) || (tile.y > 0 && box.y < tile.y + kMargin) ||
         (tile.br().x < frame.width && box.br().x > tile.br().x - kMargin) ||
         (tile.br().y < frame.height && box.br().y > tile.br().y - kMargin);
}

}  // namespace seekd::vision
