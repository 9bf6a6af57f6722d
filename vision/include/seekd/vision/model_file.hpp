#pragma once
// A pretrained model as installed by scripts/install-models.sh: the TFLite flatbuffer, checked by
// its SHA-256 before anything reads it, and its label map (one label a line; the first, "???",
// is the background class).

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/status.hpp"

namespace seekd::vision {

// The SSD MobileNetV2 (Open Images, 24 labels) of @mediapipe/objectron.
struct ModelSpec {
  std::string file;    // in the models folder
  std::string labels;  // in the models folder
  std::string sha256;  // of `file`, lower-case hex
};
const ModelSpec& OidV4Detector();

struct ModelFile {
  std::filesystem::path path;
  std::vector<std::uint8_t> bytes;  // a TFLite flatbuffer ("TFL3")
  std::vector<std::string> labels;  // index = class id
};

// The lower-case hex SHA-256 of `bytes`.
std::string Sha256Hex(const std::vector<std::uint8_t>& bytes);

// Reads `spec` from `models_dir`. Every error names the file and what to do: NOT_FOUND when a
// file is missing (install it with scripts/install-models.sh), FAILED_PRECONDITION when the
// model is not the one expected (truncated, another file, another version: its SHA-256 differs)
// or is no TFLite flatbuffer, or when the label map is empty.
Result<ModelFile> ReadModel(const std::filesystem::path& models_dir, const ModelSpec& spec);

}  // namespace seekd::vision
