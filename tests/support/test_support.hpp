#pragma once
// Helpers shared by the tests: reference data, files and temporary folders.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace seekd::testing {

// The reference data in the repository's data/ (maps, annotations, scenarios).
inline std::filesystem::path ReferenceData(const std::string& file) {
  return std::filesystem::path(SEEKD_DATA_DIR) / file;
}

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes a home CA, a server certificate (127.0.0.1, localhost) and a client certificate into
// `dir` with scripts/seekd-cert.sh. False when openssl is not installed (the test skips).
inline bool MakeCertificates(const std::filesystem::path& dir) {
  if (std::system("command -v openssl >/dev/null 2>&1") != 0) return false;
  const std::string script = std::string(SEEKD_SOURCE_DIR) + "/scripts/seekd-cert.sh";
  if (std::system(("bash " + script + " " + dir.string() + " >/dev/null").c_str()) != 0)
    throw std::runtime_error("scripts/seekd-cert.sh failed");
  return true;
}

// A folder under the system temp dir, removed with its contents on destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("seekd-test-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace seekd::testing
