#include "render/parallel.h"
#include <atomic>
#include <memory>
#include <thread>
#include <vector>
#ifndef MUSA_STD_THREADS
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace musa {

int workerCount(int threads) {
    if (threads > 0) return threads;
#ifdef MUSA_STD_THREADS
    return int(std::max(1u, std::thread::hardware_concurrency()));
#else
    return tbb::this_task_arena::max_concurrency();
#endif
}

void parallelFor(size_t n, int threads, const std::function<void(size_t, void *)> &body,
                 const std::function<std::shared_ptr<void>()> &init) {
    int workers = workerCount(threads);
#ifdef MUSA_STD_THREADS
    std::atomic<size_t> next{0};
    auto work = [&] {
        std::shared_ptr<void> state = init();
        for (size_t i; (i = next.fetch_add(1)) < n;) body(i, state.get());
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < workers; ++t) pool.emplace_back(work);
    work();
    for (auto &t : pool) t.join();
#else
    tbb::enumerable_thread_specific<std::shared_ptr<void>> states(init);
    tbb::task_arena arena(workers);
    arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1), [&](const tbb::blocked_range<size_t> &r) {
            void *s = states.local().get();
            for (size_t i = r.begin(); i != r.end(); ++i) body(i, s);
        });
    });
#endif
}

}  // namespace musa
