#pragma once
// Small text helpers of the parsers (CSV headers, column names).
#include <optional>
#include <string>
#include <string_view>

namespace aerobpm {

// s without leading and trailing blanks and tabs.
std::string_view trim(std::string_view s);
// s in lower case (ASCII; other bytes unchanged).
std::string lower(std::string_view s);
// The number the whole of cell spells (strtod's syntax; inf and nan included), or nullopt: an empty cell, text,
// a number with anything after it, one beyond the range of a double.
std::optional<double> whole_number(const std::string& cell);

}  // namespace aerobpm
