// The usage of a tool with subcommands (pbrt-vismap, pbrt-image, pbrt-prt) is one text; a
// command's own usage is taken from it, so the two cannot disagree: its entry is the line that
// starts with two spaces and the command's name, and the lines indented deeper that follow.
#pragma once

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cmd/cli_numbers.h"

namespace pbrt {

// "usage: TOOL SYNOPSIS" and the entry's description below it, or "" when the usage has no
// entry for the command. The synopsis ends at the first two spaces of the entry's first line.
inline std::string commandUsage(const std::string& usage, const std::string& tool,
                                const std::string& command) {
    std::istringstream lines(usage);
    std::string line, synopsis, description;
    bool inside = false;
    auto addDescription = [&](const std::string& text) {
        const size_t start = text.find_first_not_of(' ');
        if (start != std::string::npos) description += "    " + text.substr(start) + "\n";
    };
    while (std::getline(lines, line)) {
        const size_t indent = line.find_first_not_of(' ');
        if (inside) {
            if (indent == std::string::npos || indent <= 2) break;
            addDescription(line);
            continue;
        }
        if (indent == 2 && line.compare(2, command.size(), command) == 0 &&
            (line.size() == 2 + command.size() || line[2 + command.size()] == ' ')) {
            inside = true;
            const size_t gap = line.find("  ", 2);
            synopsis = line.substr(2, gap == std::string::npos ? std::string::npos : gap - 2);
            if (gap != std::string::npos) addDescription(line.substr(gap));
        }
    }
    if (!inside) return "";
    return "usage: " + tool + " " + synopsis + "\n" + description;
}

// Whether the arguments after a command ask for its usage.
inline bool asksForHelp(const std::vector<std::string>& args) {
    for (const std::string& a : args)
        if (a == "--help" || a == "-h") return true;
    return false;
}

// `TOOL help COMMAND` and `TOOL COMMAND ... --help` print the command's own usage (true);
// a command the usage does not name is a usage error.
inline bool printedCommandHelp(const std::string& usage, const std::string& tool,
                               const std::string& cmd, const std::vector<std::string>& rest) {
    const bool helpCommand = (cmd == "help" || cmd == "--help" || cmd == "-h") && rest.size() == 1;
    if (!helpCommand && !asksForHelp(rest)) return false;
    const std::string& name = helpCommand ? rest[0] : cmd;
    const std::string text = commandUsage(usage, tool, name);
    if (text.empty()) throw CliUsageError("unknown command '" + name + "'");
    std::cout << text;
    return true;
}

}  // namespace pbrt
