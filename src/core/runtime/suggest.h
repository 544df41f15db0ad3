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

// "0 shapes", "1 shape", "2 meshes" (plural: singular + "s" unless given).
std::string counted(long long n, const std::string& singular, const std::string& plural = "");
// "1 frame was", "3 frames were".
std::string countedWas(long long n, const std::string& singular, const std::string& plural = "");

}  // namespace pbrt
