#pragma once
// Helpers shared by the tests: reference data, files and temporary folders.

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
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
