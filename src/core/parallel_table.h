// The loop that fills a precomputed table (a coating's albedo rows, a portal's luminance
// cells) in parallel: oneTBB's parallel_for, isolated so that a thread waiting on it takes
// up no other work, since tables may be built lazily from inside a render's parallel loop.
// The ThreadSanitizer build (MUSA_STD_THREADS) runs it serially: TSan cannot see the
// synchronisation inside the uninstrumented TBB library and reports the table's entries,
// written by TBB's workers and read after the loop, as races (see render/parallel.h).
// Every entry is computed alone, so the table is the same either way.
#pragma once
#ifndef MUSA_STD_THREADS
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

namespace musa {

/// Calls body(i) for every i in [0, n).
template <class Body>
void parallelTable(int n, const Body &body) {
#ifdef MUSA_STD_THREADS
    for (int i = 0; i < n; ++i) body(i);
#else
    tbb::this_task_arena::isolate([&] { tbb::parallel_for(0, n, [&](int i) { body(i); }); });
#endif
}

}  // namespace musa
