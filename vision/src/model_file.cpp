#include "seekd/vision/model_file.hpp"

#include <openssl/evp.h>

#include <array>
#include <fstream>
#include <iterator>

namespace seekd::vision {

namespace {

constexpr std::string_view kReinstall = "; install it with scripts/install-models.sh";

Result<std::vector<std::uint8_t>> ReadAll(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Status::NotFound("model file " + path.string() + " is missing" + std::string(kReinstall));
  }
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (!in.eof() && in.fail()) return Status::FailedPrecondition("cannot read " + path.string());
  return bytes;
}

std::vector<std::string> Lines(const std::vector<std::uint8_t>& bytes) {
  std::vector<std::string> out;
  std::string line;
  for (const std::uint8_t b : bytes) {
    if (b == '\n') {
      out.push_back(line);
      line.clear();
    } else if (b != '\r') {
      line.push_back(static_cast<char>(b));
    }
  }
  if (!line.empty()) out.push_back(line);
  return out;
}

}  // namespace

const ModelSpec& OidV4Detector() {
  static const ModelSpec spec{
      "ssd_mobilenetv2_oidv4_fp16.tflite", "ssd_mobilenetv2_oidv4_labels.txt",
      "d0a5255bf8c4f5a0bc4240741a76c41d5e939f7655078f945f50ab53a9375da6"};
  return spec;
}

std::string Sha256Hex(const std::vector<std::uint8_t>& bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int n = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest.data(), &n, EVP_sha256(), nullptr);
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < n; ++i) {
    out.push_back(kHex[digest[i] >> 4]);
    out.push_back(kHex[digest[i] & 15]);
  }
  return out;
}

Result<ModelFile> ReadModel(const std::filesystem::path& models_dir, const ModelSpec& spec) {
  ModelFile model;
  model.path = models_dir / spec.file;
  SEEKD_ASSIGN_OR_RETURN(auto bytes, ReadAll(model.path));
  const std::string sha = Sha256Hex(bytes);
  if (sha != spec.sha256) {
    return Status::FailedPrecondition(
        "model file " + model.path.string() + " is not the model expected (" +
        std::to_string(bytes.size()) + " bytes with SHA-256 " + sha + ", expected " + spec.sha256 +
        "): truncated or replaced" + std::string(kReinstall));
  }
  if (bytes.size() < 8 ||
      std::string_view(reinterpret_cast<const char*>(bytes.data()) + 4, 4) != "TFL3") {
    return Status::FailedPrecondition("model file " + model.path.string() +
                                      " is no TFLite flatbuffer (no TFL3 identifier)");
  }
  SEEKD_ASSIGN_OR_RETURN(auto labels, ReadAll(models_dir / spec.labels));
  model.labels = Lines(labels);
  if (model.labels.empty()) {
    return Status::FailedPrecondition("label map " + (models_dir / spec.labels).string() +
                                      " is empty" + std::string(kReinstall));
  }
  model.bytes = std::move(bytes);
  return model;
}

}  // namespace seekd::vision
