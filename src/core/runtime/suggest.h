// "Did you mean" suggestions for misspelled names (directives, plugins, parameters).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pbrt {

// Levenshtein distance.
size_t editDistance(std::string_view a, std::string_view b);
// Candidates within a distance that scales with the name's length, closest first (at most max).
std::vector<std::string> closestNames(std::string_view name,
                                      const std::vector<std::string>& candidates, size_t max = 3);
// "'a', 'b' or 'c'".
std::string quotedList(const std::vector<std::string>& names, const char* lastSeparator = " or ");

}  // namespace pbrt
