#include "seekd/vision/recogniser.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace seekd::vision {

Result<FeatureKind> ParseFeatureKind(std::string_view name) {
  if (name == "sift") return FeatureKind::kSift;
  if (name == "orb") return FeatureKind::kOrb;
  if (name == "akaze") return FeatureKind::kAkaze;
  return Status::InvalidArgument("features must be sift, orb or akaze, not '" + std::string(name) +
                                 "'");
}

std::string_view FeatureKindName(FeatureKind kind) {
  switch (kind) {
    case FeatureKind::kSift: return "sift";
    case FeatureKind::kOrb: return "orb";
    case FeatureKind::kAkaze: return "akaze";
  }
  return "?";
}

Recogniser::Recogniser(RecogniserOptions options) : options_(options) {}

void Recogniser::KeepStrongest(Features& f, int n) {
  if (static_cast<int>(f.keypoints.size()) <= n) return;
  std::vector<int> order(f.keypoints.size());
  std::iota(order.begin(), order.end(), 0);
  std::partial_sort(order.begin(), order.begin() + n, order.end(), [&](int a, int b) {
    return f.keypoints[a].response > f.keypoints[b].response;
  });
  Features kept;
  for (int i = 0; i < n; ++i) {
    kept.keypoints.push_back(f.keypoints[order[i]]);
    kept.descriptors.push_back(f.descriptors.row(order[i]));
  }
  f = std::move(kept);
}

Recogniser::Features Recogniser::Extract(const cv::Mat& grey) const {
  cv::Ptr<cv::Feature2D> f;
  switch (options_.features) {
    case FeatureKind::kSift:
      f = cv::SIFT::create(0, 3, options_.sift_contrast, 10, 1.6);
      break;
    case FeatureKind::kOrb: f = cv::ORB::create(3000, 1.2f, 8, 15, 0, 2, cv::ORB::HARRIS_SCORE, 15, 10); break;
    case FeatureKind::kAkaze: f = cv::AKAZE::create(); break;
  }
  Features out;
  f->detectAndCompute(grey, cv::noArray(), out.keypoints, out.descriptors);
  return out;
}

Result<ObjectModel> Recogniser::Model(std::string object, std::string image_id,
                                      const cv::Mat& grey) const {
  cv::Mat scaled = grey;
  const int side = std::max(grey.cols, grey.rows);
  if (side > options_.max_reference_side) {
    const double k = static_cast<double>(options_.max_reference_side) / side;
    cv::resize(grey, scaled, cv::Size(), k, k, cv::INTER_AREA);
  }
  Features f;
  for (double k : options_.reference_scales) {
    cv::Mat level = scaled;
    if (k != 1.0) cv::resize(scaled, level, cv::Size(), k, k, cv::INTER_AREA);
    Features at = Extract(level);
    for (auto& kp : at.keypoints) kp.pt /= static_cast<float>(k);
    f.keypoints.insert(f.keypoints.end(), at.keypoints.begin(), at.keypoints.end());
    if (!at.descriptors.empty()) f.descriptors.push_back(at.descriptors);
  }
  if (options_.features == FeatureKind::kSift && options_.max_reference_features > 0) {
    KeepStrongest(f, options_.max_reference_features);
  }
  const int needed = 4 * options_.min_inliers;
  if (static_cast<int>(f.keypoints.size()) < needed) {
    return Status::InvalidArgument("the image has " + std::to_string(f.keypoints.size()) +
                                   " features; at least " + std::to_string(needed) +
                                   " are needed to recognise it (use a photo with texture, "
                                   "not a plain surface)");
  }
  return ObjectModel{std::move(object), std::move(image_id), scaled.size(), std::move(f.keypoints),
                     std::move(f.descriptors)};
}

bool PlausibleOutline(const std::array<cv::Point2f, 4>& c, double min_area_px) {
  std::vector<cv::Point2f> poly(c.begin(), c.end());
  for (const auto& p : poly) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
  }
  if (!cv::isContourConvex(poly)) return false;
  if (std::abs(cv::contourArea(poly)) < min_area_px) return false;
  auto len = [&](int a, int b) { return std::hypot(c[a].x - c[b].x, c[a].y - c[b].y); };
  const double top = len(0, 1), right = len(1, 2), bottom = len(2, 3), left = len(3, 0);
  auto similar = [](double a, double b) { return std::min(a, b) * 4 > std::max(a, b); };
  return similar(top, bottom) && similar(left, right);
}

bool Recogniser::Match(const Features& frame, const ObjectModel& model, Recognition& out) const {
  if (frame.descriptors.empty() || model.descriptors.empty()) return false;
  const int norm = options_.features == FeatureKind::kSift ? cv::NORM_L2 : cv::NORM_HAMMING;
  std::vector<std::vector<cv::DMatch>> knn;
  cv::BFMatcher(norm).knnMatch(model.descriptors, frame.descriptors, knn, 2);
  std::vector<cv::Point2f> from, to;
  for (const auto& m : knn) {
    if (m.size() == 2 && m[0].distance < options_.ratio * m[1].distance) {
      from.push_back(model.keypoints[m[0].queryIdx].pt);
      to.push_back(frame.keypoints[m[0].trainIdx].pt);
    }
  }
  out.matches = static_cast<int>(from.size());
  if (out.matches < options_.min_inliers) return false;
  std::vector<unsigned char> mask;
  const int method = options_.usac ? cv::USAC_DEFAULT : cv::RANSAC;
  const cv::Mat h = cv::findHomography(from, to, method, options_.ransac_px, mask, 2000, 0.995);
  if (h.empty()) return false;
  out.inliers = cv::countNonZero(mask);
  if (out.inliers < options_.min_inliers) return false;
  const float w = static_cast<float>(model.size.width), ht = static_cast<float>(model.size.height);
  std::vector<cv::Point2f> ref{{0, 0}, {w, 0}, {w, ht}, {0, ht}, {w / 2, ht / 2}}, img;
  cv::perspectiveTransform(ref, img, h);
  std::copy_n(img.begin(), 4, out.corners.begin());
  out.centre = img[4];
  std::array<cv::Point2f, 4> by_height = out.corners;
  std::sort(by_height.begin(), by_height.end(),
            [](const cv::Point2f& a, const cv::Point2f& b) { return a.y > b.y; });
  out.foot = (by_height[0] + by_height[1]) * 0.5f;
  if (!PlausibleOutline(out.corners, options_.min_area_px)) return false;
  // 0.5 for a match that just passes the checks (the least inliers), towards 1 with many
  // inliers and a large share of the ratio-test matches: a chance fit has neither. The
  // detection study found no false positive among matches that pass the checks, so a search's
  // default threshold (0.5) accepts them all (docs/detection.md).
  const double share = static_cast<double>(out.inliers) / out.matches;
  const double count = 1.0 - std::exp(-(out.inliers - options_.min_inliers) / 12.0);
  out.confidence = std::clamp(0.5 + 0.5 * count * (0.5 + 0.5 * share), 0.0, 1.0);
  out.object = model.object;
  out.image_id = model.image_id;
  return true;
}

std::vector<Recognition> Recogniser::Find(const cv::Mat& grey_frame,
                                          const std::vector<const ObjectModel*>& models) const {
  Features frame;
  if (options_.frame_scale != 1.0) {
    cv::Mat small;
    const double k = options_.frame_scale;
    cv::resize(grey_frame, small, cv::Size(), k, k, cv::INTER_AREA);
    frame = Extract(small);
    for (auto& kp : frame.keypoints) kp.pt /= static_cast<float>(k);
  } else {
    frame = Extract(grey_frame);
  }
  std::map<std::string, Recognition> best;
  for (const ObjectModel* m : models) {
    Recognition r;
    if (!Match(frame, *m, r)) continue;
    auto [it, fresh] = best.emplace(r.object, r);
    if (!fresh && r.confidence > it->second.confidence) it->second = r;
  }
  std::vector<Recognition> out;
  for (auto& [name, r] : best) out.push_back(std::move(r));
  std::sort(out.begin(), out.end(),
            [](const Recognition& a, const Recognition& b) { return a.confidence > b.confidence; });
  return out;
}

}  // namespace seekd::vision
