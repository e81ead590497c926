#include "concurrency/thread_pool.hpp"
#include "quadface/error.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <set>
#include <thread>
#include <vector>

using quadface::ThreadPool;

namespace {

TEST(ThreadPool, EveryIndexOnceInContiguousRanges) {
    ThreadPool pool(3);
    std::vector<std::atomic<int>> hits(10007);
    std::atomic<int> ranges{0};
    pool.parallel_for(hits.size(), 0, 1, [&](std::size_t begin, std::size_t end) {
        ASSERT_LT(begin, end);
        ++ranges;
        for (std::size_t i = begin; i < end; ++i) {
            ++hits[i];
        }
    });
    for (std::size_t i = 0; i < hits.size(); ++i) {
        ASSERT_EQ(hits[i].load(), 1) << "index " << i;
    }
    EXPECT_EQ(ranges.load(), 4); // the caller and three workers
}

TEST(ThreadPool, SmallLoopsStayOnTheCaller) {
    ThreadPool pool(2);
    std::set<std::thread::id> threads;
    pool.parallel_for(100, 0, 2048, [&](std::size_t begin, std::size_t end) {
        EXPECT_EQ(begin, 0u);
        EXPECT_EQ(end, 100u);
        threads.insert(std::this_thread::get_id());
    });
    EXPECT_EQ(threads, std::set{std::this_thread::get_id()});
}

TEST(ThreadPool, WorkRunsOnTheWorkersToo) {
    ThreadPool pool(1);
    std::mutex mutex;
    std::set<std::thread::id> threads;
    // Each range waits for the other, so both must run at once: one on the caller, one on the
    // worker.
    std::atomic<int> arrived{0};
    pool.parallel_for(2, 2, 1, [&](std::size_t, std::size_t) {
        ++arrived;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        while (arrived.load() < 2 && std::chrono::steady_clock::now() < deadline) {
            std::this_thread::yield();
        }
        std::lock_guard lock(mutex);
        threads.insert(std::this_thread::get_id());
    });
    EXPECT_EQ(arrived.load(), 2);
    EXPECT_EQ(threads.size(), 2u);
}

TEST(ThreadPool, TheFirstFailureReachesTheCaller) {
    ThreadPool pool(2);
    std::atomic<int> calls{0};
    EXPECT_THROW(pool.parallel_for(3000, 0, 1,
                                   [&](std::size_t begin, std::size_t) {
                                       ++calls;
                                       if (begin == 0) {
                                           quadface::throw_input("range 0 failed");
                                       }
                                   }),
                 quadface::Error);
    EXPECT_GE(calls.load(), 1);
    // The pool still works afterwards.
    std::atomic<std::size_t> sum{0};
    pool.parallel_for(1000, 0, 1, [&](std::size_t begin, std::size_t end) { sum += end - begin; });
    EXPECT_EQ(sum.load(), 1000u);
}

TEST(ThreadPool, LoopsInsideTasksDoNotDeadlock) {
    // One worker, busy with a task that itself runs a parallel loop: the loop's helper task
    // queues behind it, so the loop must finish on its own caller.
    ThreadPool pool(1);
    std::promise<std::size_t> result;
    auto done = result.get_future();
    pool.post([&] {
        std::atomic<std::size_t> sum{0};
        pool.parallel_for(10000, 0, 1,
                          [&](std::size_t begin, std::size_t end) { sum += end - begin; });
        result.set_value(sum.load());
    });
    ASSERT_EQ(done.wait_for(std::chrono::seconds(60)), std::future_status::ready);
    EXPECT_EQ(done.get(), 10000u);
}

TEST(ThreadPool, NoWorkersRunsOnTheCaller) {
    ThreadPool pool(0);
    std::size_t covered = 0;
    pool.parallel_for(5000, 4, 1, [&](std::size_t begin, std::size_t end) { covered += end - begin; });
    EXPECT_EQ(covered, 5000u);
}

TEST(ThreadPool, TheSharedPoolUsesEveryCore) {
    const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
    EXPECT_EQ(ThreadPool::shared().worker_count(), hw > 1 ? hw - 1 : 1);
    EXPECT_EQ(&ThreadPool::shared(), &ThreadPool::shared());
}

} // namespace
