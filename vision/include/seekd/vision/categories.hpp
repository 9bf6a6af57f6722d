#pragma once
// The categories an object may name (`mug`, `shoes`, `person`), each standing for one or more
// labels of the category detector's model (a mug is a Mug or a Coffee cup). Words are what
// people type and what is stored; labels belong to the model and may change with it.

#include <string>
#include <string_view>
#include <vector>

#include "seekd/core/status.hpp"

namespace seekd::vision {

struct Category {
  std::string_view name;                 // lower case, as stored and typed
  std::vector<std::string_view> labels;  // the model's labels (ssd_mobilenetv2_oidv4_labels.txt)
};

// Every known category, in the order help texts list them.
const std::vector<Category>& KnownCategories();

// The known categories' names, comma-separated ("mug, shoes, person, ...").
std::string KnownCategoryNames();

// INVALID_ARGUMENT for a word that is no known category (naming the known ones) or one named
// twice. An empty list is valid: the object has no category.
[[nodiscard]] Status ValidateCategories(const std::vector<std::string>& categories);

// The category whose labels hold `label`; empty when none does.
std::string_view CategoryOfLabel(std::string_view label);

// Whether `label` is one of the labels of the named categories.
bool LabelIn(std::string_view label, const std::vector<std::string>& categories);

}  // namespace seekd::vision
