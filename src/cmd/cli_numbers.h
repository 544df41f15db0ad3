// Numbers on the tools' command lines (pbrt-vismap, pbrt-image, pbrt-prt): the whole argument
// must be the number, in range, or a CliUsageError names the option and the text given, which
// each tool reports as a usage error (exit status 2). std::stoll / std::stod take "12abc" as 12
// and fail on "abc" with the bare message "stoll" (exit 1); strtod takes "" as 0.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>

namespace pbrt {

struct CliUsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// An integer from min to max (inclusive), written in decimal with nothing else around it.
inline long long parseCliInteger(const std::string& text, const std::string& option, long long min,
                                 long long max) {
    long long value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    const bool whole = !text.empty() && ec == std::errc() && ptr == end;
    if (!whole || value < min || value > max) {
        std::string range =
            max == std::numeric_limits<long long>::max()
                ? "an integer >= " + std::to_string(min)
                : "an integer from " + std::to_string(min) + " to " + std::to_string(max);
        throw CliUsageError(option + " needs " + range + ", not '" + text + "'");
    }
    return value;
}

// A finite number from min to max (inclusive; minExclusive makes the lower bound exclusive).
inline double parseCliNumber(const std::string& text, const std::string& option,
                             double min = -std::numeric_limits<double>::max(),
                             double max = std::numeric_limits<double>::max(),
                             bool minExclusive = false) {
    double value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value, std::chars_format::general);
    const bool whole = !text.empty() && ec == std::errc() && ptr == end && std::isfinite(value);
    const bool inRange = minExclusive ? value > min : value >= min;
    if (!whole || !inRange || value > max) {
        std::string range = "a number";
        const bool bounded = max < std::numeric_limits<double>::max();
        auto shown = [](double v) {
            char buffer[32];
            std::snprintf(buffer, sizeof buffer, "%g", v);
            return std::string(buffer);
        };
        if (min > -std::numeric_limits<double>::max() && bounded)
            range += (minExclusive ? " above " + shown(min) + " and up to "
                                   : " from " + shown(min) + " to ") +
                     shown(max);
        else if (min > -std::numeric_limits<double>::max())
            range += (minExclusive ? " > " : " >= ") + shown(min);
        else if (bounded)
            range += " <= " + shown(max);
        throw CliUsageError(option + " needs " + range + ", not '" + text + "'");
    }
    return value;
}

}  // namespace pbrt
