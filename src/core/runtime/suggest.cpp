#include "core/runtime/suggest.h"

#include <algorithm>
#include <numeric>

namespace pbrt {

size_t editDistance(std::string_view a, std::string_view b) {
    std::vector<size_t> row(b.size() + 1);
    std::iota(row.begin(), row.end(), size_t{0});
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diagonal = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t up = row[j];
            size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
            diagonal = up;
        }
    }
    return row[b.size()];
}

std::vector<std::string> closestNames(std::string_view name,
                                      const std::vector<std::string>& candidates, size_t max) {
    size_t limit = std::max<size_t>(2, name.size() / 3);
    std::vector<std::pair<size_t, std::string>> scored;
    for (const std::string& c : candidates) {
        size_t d = editDistance(name, c);
        bool prefix =
            c.size() > name.size() && name.size() >= 3 && c.compare(0, name.size(), name) == 0;
        if (d <= limit || prefix) scored.emplace_back(prefix ? std::min(d, limit) : d, c);
    }
    std::stable_sort(scored.begin(), scored.end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    std::vector<std::string> out;
    for (const auto& s : scored) {
        if (out.size() >= max) break;
        if (std::find(out.begin(), out.end(), s.second) == out.end()) out.push_back(s.second);
    }
    return out;
}

std::string quotedList(const std::vector<std::string>& names, const char* lastSeparator) {
    std::string out;
    for (size_t i = 0; i < names.size(); ++i) {
        if (i > 0) out += (i + 1 == names.size()) ? lastSeparator : ", ";
        out += "'" + names[i] + "'";
    }
    return out;
}

std::string counted(long long n, const std::string& singular, const std::string& plural) {
    return std::to_string(n) + " " + (n == 1 ? singular : plural.empty() ? singular + "s" : plural);
}

std::string countedWas(long long n, const std::string& singular, const std::string& plural) {
    return counted(n, singular, plural) + (n == 1 ? " was" : " were");
}

}  // namespace pbrt
