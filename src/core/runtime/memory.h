// Memory checks before large allocations: a film, a weight table or an image whose size follows
// from a resolution in the scene is refused, with the resolution and the memory it needs, when
// it would not fit in the machine's physical memory (instead of being killed part-way, or
// thrashing). Physical memory is sysconf(_SC_PHYS_PAGES) * sysconf(_SC_PAGESIZE); a container's
// own limit, if lower, is not seen.
#pragma once

#include <cstdint>
#include <string>

namespace pbrt {

// Physical memory of this machine in bytes; 0 when the system does not say.
uint64_t physicalMemoryBytes();

// "3.38 GiB", "512 MiB", "12.0 KiB", "100 bytes".
std::string formatBytes(uint64_t bytes);

// "" when `bytes` fit in `available` bytes (or `available` is 0: unknown); otherwise
// "<what> needs <bytes>, more than the <available> of physical memory of this machine".
std::string memoryProblem(const std::string& what, uint64_t bytes, uint64_t available);
// The same against physicalMemoryBytes().
std::string memoryProblem(const std::string& what, uint64_t bytes);

}  // namespace pbrt
