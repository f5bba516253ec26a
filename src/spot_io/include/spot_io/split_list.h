#pragma once
/// @file
/// Separated lists in option values ("field,narrow,wide").

#include <string>
#include <string_view>
#include <vector>

namespace spot_io {

/// The non-empty items of a separated list: "a,b,,c" -> {"a", "b", "c"}; "" -> {}.
[[nodiscard]] std::vector<std::string> SplitList(std::string_view text, char separator = ',');

}  // namespace spot_io
