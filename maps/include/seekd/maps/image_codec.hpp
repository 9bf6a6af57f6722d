#pragma once
// The two image formats seekd reads and writes for maps: PGM (binary P5 or ASCII P2) and PNG,
// both 8 bits per sample. Nothing else is decoded: a file is recognised by its magic bytes and
// its header is checked before any pixel is read, so a hostile file costs no more than its size.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/status.hpp"

namespace seekd::maps {

enum class ImageFormat {
  kPgm,  // Netpbm grey map, P5 (binary) or P2 (ASCII), maxval <= 255
  kPng,  // PNG, 8 bits per sample, any colour type
};

// What a header says, before decoding.
struct ImageHeader {
  ImageFormat format = ImageFormat::kPng;
  std::uint64_t width = 0;   // pixels
  std::uint64_t height = 0;  // pixels
};

// An 8-bit image: row-major, top row first, `channels` interleaved samples per pixel
// (1 grey, 2 grey + alpha, 3 RGB, 4 RGBA).
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> pixels;  // width * height * channels samples
};

// Reads the magic bytes and the header only. INVALID_ARGUMENT for any other format (named when
// recognised, e.g. TIFF or JPEG), a malformed header or a sample depth other than 8 bits.
[[nodiscard]] Result<ImageHeader> ReadImageHeader(std::string_view bytes);

// Decodes a PGM or PNG. PGM samples are scaled to 0-255 when maxval < 255 (as map_server's
// SDL_image does); a PNG palette is expanded. INVALID_ARGUMENT as ReadImageHeader, and for
// truncated or corrupt pixel data. Check the header's size against your limits first.
[[nodiscard]] Result<Image8> DecodeImage(std::string_view bytes);

// Encodes a 1-4 channel image as PNG bytes. INVALID_ARGUMENT for an empty or inconsistent image.
[[nodiscard]] Result<std::string> EncodePng(const Image8& image);

}  // namespace seekd::maps
