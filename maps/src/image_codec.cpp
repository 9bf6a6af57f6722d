#include "seekd/maps/image_codec.hpp"

#include <png.h>

#include <cctype>
#include <cstring>

namespace seekd::maps {
namespace {

constexpr std::string_view kPngSignature("\x89PNG\r\n\x1a\n", 8);
constexpr std::uint64_t kNumberCap = 1ull << 40;  // larger numbers are refused as sizes anyway
constexpr std::uint64_t kMaxSide = 1u << 20;      // pixels; DecodeImage's own backstop

bool IsPgm(std::string_view b) {
  return b.size() >= 3 && b[0] == 'P' && (b[1] == '5' || b[1] == '2');
}

// Names a format that seekd does not read, from its magic bytes, for the error message.
std::string_view OtherFormatName(std::string_view b) {
  auto starts = [&](std::string_view magic) { return b.substr(0, magic.size()) == magic; };
  if (starts(std::string_view("II*\0", 4)) || starts(std::string_view("MM\0*", 4))) return "TIFF";
  if (starts("\xFF\xD8\xFF")) return "JPEG";
  if (starts("BM")) return "BMP";
  if (starts("GIF8")) return "GIF";
  if (starts("RIFF") && b.size() >= 12 && b.substr(8, 4) == "WEBP") return "WebP";
  if (starts("P1") || starts("P4")) return "PBM";
  if (starts("P3") || starts("P6")) return "PPM (colour)";
  return "";
}

Status NotPgmOrPng(std::string_view bytes) {
  const std::string_view name = OtherFormatName(bytes);
  std::string what = name.empty() ? "an unknown format" : "a " + std::string(name) + " file";
  return Status::InvalidArgument("map image is " + what + "; seekd reads PGM or PNG only");
}

// A Netpbm header: magic, width, height, maxval, with whitespace and '#' comments between.
struct PgmHeader {
  bool ascii = false;
  std::uint64_t width = 0, height = 0, maxval = 0;
  std::size_t data_offset = 0;  // first pixel byte (P5) or first sample's text (P2)
};

// Skips whitespace and comments from `pos`, then reads one decimal number (capped).
bool ReadPgmNumber(std::string_view b, std::size_t& pos, std::uint64_t& value) {
  while (pos < b.size()) {
    if (b[pos] == '#') {
      while (pos < b.size() && b[pos] != '\n') ++pos;
    } else if (std::isspace(static_cast<unsigned char>(b[pos]))) {
      ++pos;
    } else {
      break;
    }
  }
  if (pos >= b.size() || !std::isdigit(static_cast<unsigned char>(b[pos]))) return false;
  value = 0;
  while (pos < b.size() && std::isdigit(static_cast<unsigned char>(b[pos]))) {
    value = std::min(kNumberCap, value * 10 + static_cast<std::uint64_t>(b[pos] - '0'));
    ++pos;
  }
  return true;
}

Result<PgmHeader> ParsePgmHeader(std::string_view b) {
  PgmHeader h;
  h.ascii = b[1] == '2';
  std::size_t pos = 2;
  if (!ReadPgmNumber(b, pos, h.width) || !ReadPgmNumber(b, pos, h.height) ||
      !ReadPgmNumber(b, pos, h.maxval)) {
    return Status::InvalidArgument("map image: the PGM header is malformed");
  }
  if (h.width == 0 || h.height == 0) {
    return Status::InvalidArgument("map image: the PGM has no pixels");
  }
  if (h.maxval == 0 || h.maxval > 255) {
    return Status::InvalidArgument("map image: the PGM's maxval is " + std::to_string(h.maxval) +
                                   "; the image must have 8 bits per channel (maxval 1-255)");
  }
  if (pos >= b.size() || !std::isspace(static_cast<unsigned char>(b[pos]))) {
    return Status::InvalidArgument("map image: the PGM header is malformed");
  }
  h.data_offset = pos + 1;  // exactly one whitespace character ends the header
  return h;
}

Result<ImageHeader> ReadPngHeader(std::string_view b) {
  // The signature is followed by the IHDR chunk: length, "IHDR", width, height, depth, colour.
  if (b.size() < 33 || b.substr(12, 4) != "IHDR") {
    return Status::InvalidArgument("map image: the PNG header is malformed");
  }
  auto be32 = [&](std::size_t at) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<std::uint8_t>(b[at + i]);
    return v;
  };
  const int depth = static_cast<std::uint8_t>(b[24]);
  if (depth > 8) {
    return Status::InvalidArgument("map image is a " + std::to_string(depth) +
                                   "-bit PNG; the image must have 8 bits per channel");
  }
  return ImageHeader{ImageFormat::kPng, be32(16), be32(20)};
}

Result<Image8> DecodePgm(std::string_view b) {
  SEEKD_ASSIGN_OR_RETURN(auto header, ParsePgmHeader(b));
  const PgmHeader& h = header;
  Image8 image{static_cast<int>(h.width), static_cast<int>(h.height), 1, {}};
  const std::size_t n = static_cast<std::size_t>(h.width * h.height);
  image.pixels.resize(n);
  std::size_t pos = h.data_offset;
  if (!h.ascii) {
    if (b.size() - pos < n) return Status::InvalidArgument("map image: the PGM is truncated");
    std::memcpy(image.pixels.data(), b.data() + pos, n);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t v = 0;
      if (!ReadPgmNumber(b, pos, v))
        return Status::InvalidArgument("map image: the PGM is truncated");
      image.pixels[i] = static_cast<std::uint8_t>(std::min<std::uint64_t>(v, 255));
    }
  }
  for (auto& v : image.pixels) {
    if (v > h.maxval) {
      return Status::InvalidArgument("map image: a PGM sample exceeds the maxval " +
                                     std::to_string(h.maxval));
    }
    if (h.maxval < 255) v = static_cast<std::uint8_t>(v * 255u / h.maxval);
  }
  return image;
}

Result<Image8> DecodePng(std::string_view b) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, b.data(), b.size())) {
    return Status::InvalidArgument(std::string("map image: the PNG does not decode: ") +
                                   png.message);
  }
  // Keep the file's channels (a palette becomes RGB or RGBA), 8 bits each.
  png.format &= ~(PNG_FORMAT_FLAG_COLORMAP | PNG_FORMAT_FLAG_LINEAR);
  Image8 image{static_cast<int>(png.width),
               static_cast<int>(png.height),
               static_cast<int>(PNG_IMAGE_SAMPLE_CHANNELS(png.format)),
               {}};
  image.pixels.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.pixels.data(), 0, nullptr)) {
    return Status::InvalidArgument(std::string("map image: the PNG does not decode: ") +
                                   png.message);
  }
  return image;
}

}  // namespace

Result<ImageHeader> ReadImageHeader(std::string_view bytes) {
  if (bytes.substr(0, kPngSignature.size()) == kPngSignature) return ReadPngHeader(bytes);
  if (IsPgm(bytes)) {
    SEEKD_ASSIGN_OR_RETURN(auto h, ParsePgmHeader(bytes));
    return ImageHeader{ImageFormat::kPgm, h.width, h.height};
  }
  return NotPgmOrPng(bytes);
}

Result<Image8> DecodeImage(std::string_view bytes) {
  SEEKD_ASSIGN_OR_RETURN(auto header, ReadImageHeader(bytes));
  if (header.width > kMaxSide || header.height > kMaxSide) {
    return Status::InvalidArgument("map image: the header claims " + std::to_string(header.width) +
                                   " x " + std::to_string(header.height) + " pixels");
  }
  if (header.format == ImageFormat::kPng) return DecodePng(bytes);
  return DecodePgm(bytes);
}

Result<std::string> EncodePng(const Image8& image) {
  static constexpr png_uint_32 kFormats[] = {PNG_FORMAT_GRAY, PNG_FORMAT_GA, PNG_FORMAT_RGB,
                                             PNG_FORMAT_RGBA};
  if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4 ||
      image.pixels.size() !=
          static_cast<std::size_t>(image.width) * image.height * image.channels) {
    return Status::InvalidArgument("cannot encode an empty or inconsistent image as PNG");
  }
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = kFormats[image.channels - 1];
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&png, nullptr, &size, 0, image.pixels.data(), 0, nullptr)) {
    return Status::Internal(std::string("PNG encoding failed: ") + png.message);
  }
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, image.pixels.data(), 0, nullptr)) {
    return Status::Internal(std::string("PNG encoding failed: ") + png.message);
  }
  out.resize(size);
  return out;
}

}  // namespace seekd::maps
