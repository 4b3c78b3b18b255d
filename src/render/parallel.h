// The parallel loop of the renderer: items 0..n-1 handed out one at a time to `threads`
// workers, each with its own state (a sampler clone). oneTBB does the work stealing;
// the ThreadSanitizer build (MUSA_STD_THREADS) uses plain std::threads instead, because
// TSan cannot see the synchronisation inside the uninstrumented TBB library and would
// report its task hand-offs as races in our code.
#pragma once
#include <cstddef>
#include <functional>
#include <memory>

namespace musa {

/// Worker threads that `threads` (0 = all hardware threads) stands for.
int workerCount(int threads);

template <class State>
using WorkerInit = std::function<State()>;

/// Calls body(i, state) for every i in [0, n), in parallel; `state` is made by `init`
/// once per worker thread and lives for this call.
void parallelFor(size_t n, int threads, const std::function<void(size_t, void *)> &body,
                 const std::function<std::shared_ptr<void>()> &init);

template <class State>
void parallelFor(size_t n, int threads, const WorkerInit<std::shared_ptr<State>> &init,
                 const std::function<void(size_t, State &)> &body) {
    parallelFor(
        n, threads, [&](size_t i, void *s) { body(i, *static_cast<State *>(s)); },
        [&]() -> std::shared_ptr<void> { return init(); });
}

}  // namespace musa
