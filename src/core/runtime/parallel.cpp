#include "core/runtime/parallel.h"

#include <memory>
#include <thread>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace pbrt {

namespace {
int gThreads = 0;
std::unique_ptr<tbb::global_control> gControl;
}  // namespace

void setThreadCount(int threads) {
    gThreads = threads;
    gControl.reset();
    if (threads > 0)
        gControl = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism, static_cast<size_t>(threads));
}

int threadCount() {
    if (gThreads > 0) return gThreads;
    return static_cast<int>(tbb::this_task_arena::max_concurrency());
}

void parallelFor(int64_t count, const std::function<void(int64_t)>& body) {
    if (count <= 0) return;
    if (threadCount() == 1 || count == 1) {
        for (int64_t i = 0; i < count; ++i) body(i);
        return;
    }
    // Isolated: a thread waiting for this loop's tasks takes no unrelated outer task, so a
    // body that runs once per object under std::call_once (and loops in parallel inside it)
    // cannot be re-entered on the same thread while it waits.
    tbb::this_task_arena::isolate([&] {
        tbb::parallel_for(tbb::blocked_range<int64_t>(0, count, 1),
                          [&](const tbb::blocked_range<int64_t>& r) {
                              for (int64_t i = r.begin(); i != r.end(); ++i) body(i);
                          });
    });
}

}  // namespace pbrt
