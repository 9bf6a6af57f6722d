// Reference images and detection photos: stored with what owns them, gone with it.
#include "seekd/storage/image_repository.hpp"

#include <gtest/gtest.h>

#include "seekd/storage/repositories.hpp"
#include "seekd/storage/search_repository.hpp"
#include "test_support.hpp"

namespace seekd::storage {
namespace {

struct ImageRepositoryTest : ::testing::Test {
  void SetUp() override {
    auto opened = Database::Open(dir.path() / "seekd.db", SeekdMigrations());
    ASSERT_TRUE(opened.ok()) << opened.status().ToString();
    db = std::move(opened).value();
    ASSERT_TRUE(ObjectRepository(*db).Create("glasses").ok());
  }
  seekd::testing::TempDir dir;
  std::unique_ptr<Database> db;
};

TEST_F(ImageRepositoryTest, AddListLoadDelete) {
  ImageRepository images(*db);
  auto a = images.AddObjectImage("glasses", "image/png", 30, 20, std::string("\x89PNG\0a", 6), 2);
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  EXPECT_EQ(a->id, "img-1");
  EXPECT_EQ(a->bytes, 6);
  auto b = images.AddObjectImage("glasses", "image/jpeg", 3, 2, "jpeg", 2);
  ASSERT_TRUE(b.ok());
  // The limit per object, with nothing written.
  EXPECT_EQ(images.AddObjectImage("glasses", "image/jpeg", 3, 2, "x", 2).status().code(),
            StatusCode::kResourceExhausted);
  EXPECT_EQ(images.AddObjectImage("keys", "image/jpeg", 3, 2, "x", 2).status().code(),
            StatusCode::kNotFound);
  auto listed = images.ListObjectImages("glasses");
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->size(), 2u);
  EXPECT_EQ((*listed)[1].media_type, "image/jpeg");
  auto loaded = images.GetObjectImage("img-1");
  ASSERT_TRUE(loaded.ok());
  EXPECT_EQ(loaded->record.object, "glasses");
  EXPECT_EQ(loaded->data, std::string("\x89PNG\0a", 6));  // binary-safe
  EXPECT_EQ(images.GetObjectImage("img-9").status().code(), StatusCode::kNotFound);
  EXPECT_TRUE(images.DeleteObjectImage("img-1").ok());
  EXPECT_EQ(images.DeleteObjectImage("img-1").code(), StatusCode::kNotFound);
  EXPECT_EQ(images.DeleteObjectImage("bogus").code(), StatusCode::kNotFound);
  EXPECT_EQ(images.ListObjectImages("glasses")->size(), 1u);
  // Deleting the object deletes its images.
  ASSERT_TRUE(ObjectRepository(*db).Delete("glasses", false).ok());
  EXPECT_EQ(images.GetObjectImage(b->id).status().code(), StatusCode::kNotFound);
}

TEST_F(ImageRepositoryTest, PhotosBelongToASearch) {
  ImageRepository images(*db);
  EXPECT_EQ(images.AddPhoto("search-9", "glasses", "jpeg", 0).status().code(), StatusCode::kNotFound);
  EXPECT_EQ(images.GetPhoto("photo-1").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(images.GetPhoto("nonsense").status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace seekd::storage
