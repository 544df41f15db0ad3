// Parallel loops on oneTBB, limited to the thread count chosen on the command line.
#pragma once

#include <cstdint>
#include <functional>

namespace pbrt {

// 0 = all cores. Call before rendering.
void setThreadCount(int threads);
int threadCount();

// Calls body(i) for i in [0, count), in parallel, one index per task (coarse work items:
// blocks, frames). Exceptions thrown by body are rethrown on the calling thread.
void parallelFor(int64_t count, const std::function<void(int64_t)>& body);

}  // namespace pbrt
