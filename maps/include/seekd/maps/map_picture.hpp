#pragma once
// The home as a picture (OpenCV, BGR): the map image lightened so that drawings stand out, the
// furniture filled and outlined in a palette, and named. seekctl draws plans on it; seekd serves
// it as a PNG (MapService.RenderMap).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "seekd/core/status.hpp"
#include "seekd/maps/occupancy_grid.hpp"
#include "seekd/maps/polygon.hpp"

namespace seekd::maps {

struct NamedPolygon {
  std::string name;
  Polygon polygon;  // map frame, m
};

class MapPicture {
 public:
  // From the stored map image (PGM or PNG bytes), scaled by a whole factor so that its longest
  // side is about `longest_px`, with `header_px` white rows on top for a title.
  // INVALID_ARGUMENT when the image does not decode.
  [[nodiscard]] static Result<MapPicture> FromImage(std::string_view bytes, const GridInfo& info,
                                                    int longest_px = 900, int header_px = 0);

  cv::Point Px(double x, double y) const;  // a map-frame point (m) on the picture
  cv::Mat& canvas() { return canvas_; }
  int scale() const { return scale_; }        // picture pixels per map cell
  static const cv::Scalar& Colour(size_t i);  // the palette, for the i-th piece of furniture

  // Each piece filled translucent and outlined in Colour(i).
  void DrawFurniture(const std::vector<NamedPolygon>& furniture);
  // labels[i] (furniture[i].name when labels is empty) on white at each polygon's vertex mean,
  // kept inside the picture.
  void DrawNames(const std::vector<NamedPolygon>& furniture,
                 const std::vector<std::string>& labels = {});
  [[nodiscard]] Result<std::string> Png() const;

 private:
  MapPicture(cv::Mat canvas, const GridInfo& info, int scale, int header_px)
      : canvas_(std::move(canvas)), info_(info), scale_(scale), header_px_(header_px) {}
  std::vector<cv::Point> Points(const Polygon& polygon) const;

  cv::Mat canvas_;
  GridInfo info_;
  int scale_ = 1;
  int header_px_ = 0;
};

}  // namespace seekd::maps
