#include "seekd/vision/model_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace seekd::vision {
namespace {

namespace fs = std::filesystem;

const fs::path kInstalled = SEEKD_MODELS_DIR;

bool Installed() { return fs::exists(kInstalled / OidV4Detector().file); }

void Write(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

class ModelFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("seekd-model-test-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ModelFileTest, TheInstalledDetectorReadsWithItsLabels) {
  if (!Installed()) {
    GTEST_SKIP() << "no model in " << kInstalled << ": run scripts/install-models.sh";
  }
  auto model = ReadModel(kInstalled, OidV4Detector());
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  EXPECT_EQ(model->bytes.size(), 9987912u - 184u);
  ASSERT_EQ(model->labels.size(), 24u);
  EXPECT_EQ(model->labels[0], "???");
  EXPECT_EQ(model->labels[4], "Person");
  EXPECT_EQ(model->labels[12], "Mug");
  EXPECT_EQ(model->labels[20], "Dog");
}

TEST_F(ModelFileTest, AMissingModelSaysWhichFileAndHowToInstallIt) {
  auto model = ReadModel(dir_, OidV4Detector());
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), StatusCode::kNotFound);
  EXPECT_NE(model.status().message().find((dir_ / OidV4Detector().file).string()),
            std::string::npos);
  EXPECT_NE(model.status().message().find("install-models.sh"), std::string::npos);
}

TEST_F(ModelFileTest, ATruncatedOrAlteredModelIsRefusedByItsHash) {
  if (!Installed()) {
    GTEST_SKIP() << "no model in " << kInstalled << ": run scripts/install-models.sh";
  }
  auto whole = ReadModel(kInstalled, OidV4Detector());
  ASSERT_TRUE(whole.ok()) << whole.status().ToString();
  fs::copy_file(kInstalled / OidV4Detector().labels, dir_ / OidV4Detector().labels);
  std::vector<std::uint8_t> cut(whole->bytes.begin(), whole->bytes.begin() + 1'000'000);
  Write(dir_ / OidV4Detector().file, cut);
  auto truncated = ReadModel(dir_, OidV4Detector());
  ASSERT_FALSE(truncated.ok());
  EXPECT_EQ(truncated.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(truncated.status().message().find("1000000 bytes"), std::string::npos)
      << truncated.status().message();
  std::vector<std::uint8_t> altered = whole->bytes;
  altered[altered.size() / 2] ^= 1;
  Write(dir_ / OidV4Detector().file, altered);
  auto changed = ReadModel(dir_, OidV4Detector());
  ASSERT_FALSE(changed.ok());
  EXPECT_NE(changed.status().message().find("not the model expected"), std::string::npos);
}

TEST_F(ModelFileTest, AFileWithTheRightHashMustStillBeAFlatbufferWithLabels) {
  const std::vector<std::uint8_t> junk{'n', 'o', 't', ' ', 'a', ' ', 'm', 'o', 'd', 'e', 'l'};
  Write(dir_ / "junk.tflite", junk);
  const ModelSpec spec{"junk.tflite", "junk.txt", Sha256Hex(junk)};
  auto model = ReadModel(dir_, spec);
  ASSERT_FALSE(model.ok());
  EXPECT_NE(model.status().message().find("no TFLite flatbuffer"), std::string::npos);
  std::vector<std::uint8_t> tiny{0, 0, 0, 0, 'T', 'F', 'L', '3'};
  Write(dir_ / "tiny.tflite", tiny);
  Write(dir_ / "empty.txt", {});
  auto unlabelled = ReadModel(dir_, {"tiny.tflite", "empty.txt", Sha256Hex(tiny)});
  ASSERT_FALSE(unlabelled.ok());
  EXPECT_NE(unlabelled.status().message().find("is empty"), std::string::npos);
}

TEST(ModelFileSha256Test, MatchesTheStandardsTestVector) {
  const std::string abc = "abc";
  EXPECT_EQ(Sha256Hex({abc.begin(), abc.end()}),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

}  // namespace
}  // namespace seekd::vision
