#include "seekd/maps/image_codec.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "test_support.hpp"

namespace seekd::maps {
namespace {

Image8 Gradient(int width, int height, int channels) {
  Image8 image{width, height, channels, {}};
  for (int i = 0; i < width * height * channels; ++i) {
    image.pixels.push_back(static_cast<std::uint8_t>((i * 37) % 256));
  }
  return image;
}

TEST(ImageCodecTest, PngRoundTripsEveryChannelCount) {
  for (int channels = 1; channels <= 4; ++channels) {
    const Image8 image = Gradient(5, 3, channels);
    auto png = EncodePng(image);
    ASSERT_TRUE(png.ok()) << png.status().ToString();
    auto decoded = DecodeImage(*png);
    ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
    EXPECT_EQ(decoded->width, 5);
    EXPECT_EQ(decoded->height, 3);
    EXPECT_EQ(decoded->channels, channels);
    EXPECT_EQ(decoded->pixels, image.pixels) << channels << " channel(s)";
  }
}

TEST(ImageCodecTest, DecodesPngsThatOpenCvWrites) {
  // A palette-free colour PNG from another encoder; OpenCV writes BGR as RGB on disk.
  cv::Mat bgr(2, 2, CV_8UC3, cv::Scalar(10, 20, 30));
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(cv::imencode(".png", bgr, bytes));
  auto decoded = DecodeImage(std::string(bytes.begin(), bytes.end()));
  ASSERT_TRUE(decoded.ok()) << decoded.status().ToString();
  ASSERT_EQ(decoded->channels, 3);
  EXPECT_EQ((std::vector<std::uint8_t>{decoded->pixels.begin(), decoded->pixels.begin() + 3}),
            (std::vector<std::uint8_t>{30, 20, 10}));
}

TEST(ImageCodecTest, ReadsBinaryAndAsciiPgmAlike) {
  std::string binary = "P5\n# a comment\n3 2\n255\n";
  for (int v : {0, 255, 205, 255, 255, 0}) binary.push_back(static_cast<char>(v));
  const std::string ascii = "P2\n3 2 # size\n255\n0 255 205\n255 255 0\n";
  auto a = DecodeImage(binary), b = DecodeImage(ascii);
  ASSERT_TRUE(a.ok() && b.ok()) << a.status().ToString() << b.status().ToString();
  EXPECT_EQ(a->pixels, (std::vector<std::uint8_t>{0, 255, 205, 255, 255, 0}));
  EXPECT_EQ(a->pixels, b->pixels);
}

TEST(ImageCodecTest, ScalesPgmSamplesToTheFullRangeAsMapServerDoes) {
  auto image = DecodeImage("P2\n3 1\n15\n0 7 15\n");
  ASSERT_TRUE(image.ok()) << image.status().ToString();
  EXPECT_EQ(image->pixels, (std::vector<std::uint8_t>{0, 119, 255}));  // v * 255 / 15
}

TEST(ImageCodecTest, NamesTheFormatsItRefusesWithoutDecoding) {
  // A TIFF header claiming 30000 x 30000 pixels, as in a decompression bomb: refused by name.
  const std::string tiff("II*\0\x08\0\0\0", 8);
  const std::pair<std::string, std::string> cases[] = {
      {tiff, "TIFF"},
      {"\xFF\xD8\xFF\xE0 jfif", "JPEG"},
      {"BM\x36\0\0\0", "BMP"},
      {"GIF89a", "GIF"},
      {"P6\n2 2\n255\n", "PPM"},
      {"hello", "unknown format"},
      {std::string("RIFF\0\0\0\0WEBPVP8 ", 16), "WebP"},
      // Found by fuzz_map_import: a RIFF header shorter than 12 bytes threw out_of_range.
      {std::string("RIFF\0d\x82", 7), "unknown format"}};
  for (const auto& [bytes, name] : cases) {
    auto header = ReadImageHeader(bytes);
    ASSERT_FALSE(header.ok()) << name;
    EXPECT_EQ(header.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(header.status().message().find(name), std::string::npos) << header.status().message();
    EXPECT_NE(header.status().message().find("PGM or PNG"), std::string::npos);
  }
}

TEST(ImageCodecTest, RefusesSixteenBitImages) {
  cv::Mat deep(2, 2, CV_16UC1, cv::Scalar(1000));
  std::vector<std::uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", deep, png));
  auto header = ReadImageHeader(std::string(png.begin(), png.end()));
  ASSERT_FALSE(header.ok());
  EXPECT_NE(header.status().message().find("8 bits"), std::string::npos);
  auto pgm = ReadImageHeader("P5\n2 2\n65535\n");
  ASSERT_FALSE(pgm.ok());
  EXPECT_NE(pgm.status().message().find("8 bits"), std::string::npos);
}

TEST(ImageCodecTest, ReportsTheHeaderSizeOfAHugeImageCheaply) {
  auto header = ReadImageHeader("P5\n100000 100000\n255\n\x01");
  ASSERT_TRUE(header.ok()) << header.status().ToString();
  EXPECT_EQ(header->format, ImageFormat::kPgm);
  EXPECT_EQ(header->width, 100000u);
  EXPECT_EQ(header->height, 100000u);
}

TEST(ImageCodecTest, RefusesTruncatedAndCorruptData) {
  EXPECT_EQ(DecodeImage("P5\n3 2\n255\n\x01\x02").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeImage("P2\n3 2\n255\n1 2 3").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeImage("P2\n2 1\n15\n1 16\n").status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(DecodeImage("P5 x").status().code(), StatusCode::kInvalidArgument);
  auto png = EncodePng(Gradient(64, 64, 3));
  ASSERT_TRUE(png.ok());
  const std::string truncated = png->substr(0, png->size() / 2);
  EXPECT_EQ(DecodeImage(truncated).status().code(), StatusCode::kInvalidArgument);
  std::string corrupt = *png;
  for (std::size_t i = 60; i < corrupt.size() - 20; i += 7) corrupt[i] = '\x55';
  EXPECT_EQ(DecodeImage(corrupt).status().code(), StatusCode::kInvalidArgument);
}

TEST(ImageCodecTest, RefusesToEncodeAnInconsistentImage) {
  Image8 image = Gradient(4, 4, 3);
  image.pixels.pop_back();
  EXPECT_EQ(EncodePng(image).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(EncodePng(Image8{}).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace seekd::maps
