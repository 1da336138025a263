#pragma once
// Small text helpers of the parsers (CSV headers, column names).
#include <string>
#include <string_view>

namespace aerobpm {

// s without leading and trailing blanks and tabs.
std::string_view trim(std::string_view s);
// s in lower case (ASCII; other bytes unchanged).
std::string lower(std::string_view s);

}  // namespace aerobpm
