#pragma once
// Splitting a loop over the 2+ cores of the CPU deformers with plain std::thread (no OpenMP in
// this project): fn(begin, end) over [0, count), one contiguous range per worker.
#include <algorithm>
#include <cstddef>
#include <thread>
#include <vector>

namespace quadface::detail {

/// Runs fn(begin, end) over [0, count) on up to `threads` threads (0 = hardware concurrency),
/// but never more than one per `min_per_worker` items: a thread start (~20-50 µs) is not worth
/// less work than that.
template <typename Fn>
void parallel_ranges(std::size_t count, unsigned threads, std::size_t min_per_worker, Fn fn) {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t max_useful = std::max<std::size_t>(1, count / std::max<std::size_t>(
                                                                1, min_per_worker));
    const std::size_t workers = std::min<std::size_t>(threads, max_useful);
    if (workers <= 1) {
        fn(std::size_t{0}, count);
        return;
    }
    std::vector<std::thread> pool;
    pool.reserve(workers - 1);
    const std::size_t step = (count + workers - 1) / workers;
    for (std::size_t w = 1; w < workers; ++w) {
        const std::size_t begin = std::min(count, w * step);
        const std::size_t end = std::min(count, begin + step);
        pool.emplace_back([=] { fn(begin, end); });
    }
    fn(std::size_t{0}, std::min(count, step));
    for (auto& t : pool) t.join();
}

} // namespace quadface::detail
