#include "seekd/vision/categories.hpp"

#include <algorithm>
#include <set>

namespace seekd::vision {

const std::vector<Category>& KnownCategories() {
  static const std::vector<Category> kCategories = {
      {"mug", {"Mug", "Coffee cup"}},
      {"shoes", {"Footwear", "Boot", "High heels"}},
      {"person", {"Person"}},
      {"cat", {"Cat"}},
      {"dog", {"Dog"}},
      {"book", {"Book"}},
      {"bottle", {"Bottle"}},
      {"laptop", {"Laptop"}},
      {"box", {"Box"}},
      {"camera", {"Camera"}},
      {"chair", {"Chair"}},
      {"table", {"Table", "Desk"}},
      {"monitor", {"Computer monitor"}},
      {"mouse", {"Computer mouse"}},
      {"bicycle", {"Bicycle", "Stationary bicycle"}},
  };
  return kCategories;
}

std::string KnownCategoryNames() {
  std::string out;
  for (const auto& c : KnownCategories()) {
    if (!out.empty()) out += ", ";
    out += c.name;
  }
  return out;
}

Status ValidateCategories(const std::vector<std::string>& categories) {
  std::set<std::string_view> seen;
  for (const auto& word : categories) {
    const auto& known = KnownCategories();
    if (std::none_of(known.begin(), known.end(), [&](const Category& c) { return c.name == word; })) {
      return Status::InvalidArgument("unknown category " + Quoted(word) + " (known: " +
                                     KnownCategoryNames() + ")");
    }
    if (!seen.insert(word).second) {
      return Status::InvalidArgument("category " + Quoted(word) + " is named twice");
    }
  }
  return Status::Ok();
}

std::string_view CategoryOfLabel(std::string_view label) {
  for (const auto& c : KnownCategories()) {
    if (std::find(c.labels.begin(), c.labels.end(), label) != c.labels.end()) return c.name;
  }
  return {};
}

bool LabelIn(std::string_view label, const std::vector<std::string>& categories) {
  const std::string_view category = CategoryOfLabel(label);
  return !category.empty() &&
         std::find(categories.begin(), categories.end(), category) != categories.end();
}

}  // namespace seekd::vision
