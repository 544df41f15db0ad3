#include "core/runtime/memory.h"

#include <unistd.h>

#include <cstdio>

namespace pbrt {

uint64_t physicalMemoryBytes() {
    const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || pageSize <= 0) return 0;
    return static_cast<uint64_t>(pages) * static_cast<uint64_t>(pageSize);
}

std::string formatBytes(uint64_t bytes) {
    const char* units[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    if (bytes < 1024) return std::to_string(bytes) + " bytes";
    double v = static_cast<double>(bytes) / 1024;
    int u = 0;
    while (v >= 1024 && u < 5) v /= 1024, ++u;
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g %s", v, units[u]);
    return buffer;
}

std::string memoryProblem(const std::string& what, uint64_t bytes, uint64_t available) {
    if (available == 0 || bytes <= available) return "";
    return what + " needs " + formatBytes(bytes) + ", more than the " + formatBytes(available) +
           " of physical memory of this machine";
}

std::string memoryProblem(const std::string& what, uint64_t bytes) {
    return memoryProblem(what, bytes, physicalMemoryBytes());
}

}  // namespace pbrt
