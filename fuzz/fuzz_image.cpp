// Reference-image uploads: DecodeGrey reads the PNG/JPEG header's size first (to refuse a huge
// image before decoding it), then decodes with libpng or libjpeg-turbo. Whatever the bytes, it must
// return an image within the pixel limit or INVALID_ARGUMENT, never crash or read out of bounds.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "seekd/vision/recogniser.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  constexpr long kMaxPixels = 1'000'000;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  auto grey = seekd::vision::DecodeGrey(bytes, kMaxPixels);
  if (grey.ok()) {
    if (grey->empty() || static_cast<long>(grey->total()) > kMaxPixels) std::abort();
  } else if (grey.status().code() != seekd::StatusCode::kInvalidArgument) {
    std::abort();
  }
  return 0;
}
