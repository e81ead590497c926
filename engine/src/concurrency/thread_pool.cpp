#include "concurrency/thread_pool.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>

namespace quadface {

ThreadPool::ThreadPool(unsigned workers) {
    workers_.reserve(workers);
    for (unsigned i = 0; i < workers; ++i) {
        workers_.emplace_back([this] { work(); });
    }
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    has_work_.notify_all();
    for (auto& worker : workers_) {
        worker.join();
    }
}

ThreadPool& ThreadPool::shared() {
    // Never destroyed: a static pool joined at exit would race with other statics' destructors
    // that still post work, and the OS reclaims the threads anyway.
    static ThreadPool* pool = [] {
        const unsigned hw = std::thread::hardware_concurrency();
        return new ThreadPool(hw > 1 ? hw - 1 : 1);
    }();
    return *pool;
}

void ThreadPool::post(std::function<void()> task) {
    {
        std::lock_guard lock(mutex_);
        tasks_.push_back(std::move(task));
    }
    has_work_.notify_one();
}

void ThreadPool::work() {
    for (;;) {
        std::function<void()> task;
        {
            std::unique_lock lock(mutex_);
            has_work_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
            if (tasks_.empty()) {
                return;
            }
            task = std::move(tasks_.front());
            tasks_.pop_front();
        }
        task();
    }
}

namespace {

/// One parallel_for: ranges are claimed from a counter by the caller and by helper tasks. A
/// helper that starts after the last range was claimed finds nothing and leaves, so the batch
/// lives in a shared_ptr that outlasts the call; `fn` is only called while ranges remain, i.e.
/// while the caller is still waiting.
struct Batch {
    const std::function<void(std::size_t, std::size_t)>* fn = nullptr;
    std::size_t count = 0;
    std::size_t step = 1;
    std::size_t ranges = 0;
    std::atomic<std::size_t> next{0};
    std::mutex mutex;
    std::condition_variable done_cv;
    std::size_t done = 0;
    std::exception_ptr failure;
    /// Set with `failure`, read without the lock: the loop has failed, the rest is not worth doing.
    std::atomic<bool> failed{false};

    void run_ranges() {
        for (;;) {
            const std::size_t r = next.fetch_add(1);
            if (r >= ranges) {
                return;
            }
            std::exception_ptr error;
            if (!failed.load(std::memory_order_relaxed)) {
                try {
                    const std::size_t begin = r * step;
                    (*fn)(begin, std::min(count, begin + step));
                } catch (...) {
                    error = std::current_exception();
                }
            }
            std::lock_guard lock(mutex);
            if (error && !failure) {
                failure = error;
                failed.store(true, std::memory_order_relaxed);
            }
            if (++done == ranges) {
                done_cv.notify_all();
            }
        }
    }
};

} // namespace

void ThreadPool::parallel_for(std::size_t count, unsigned max_tasks, std::size_t min_per_task,
                              const std::function<void(std::size_t, std::size_t)>& fn) {
    if (count == 0) {
        return;
    }
    // More ranges than threads would only queue helpers that find nothing left to do.
    const std::size_t available = worker_count() + 1;
    const std::size_t threads =
        max_tasks == 0 ? available : std::min<std::size_t>(max_tasks, available);
    const std::size_t useful = std::max<std::size_t>(1, count / std::max<std::size_t>(1, min_per_task));
    const std::size_t tasks = std::min(threads, useful);
    if (tasks <= 1) {
        fn(0, count);
        return;
    }
    auto batch = std::make_shared<Batch>();
    batch->fn = &fn;
    batch->count = count;
    batch->step = (count + tasks - 1) / tasks;
    batch->ranges = (count + batch->step - 1) / batch->step;
    for (std::size_t t = 1; t < batch->ranges; ++t) {
        post([batch] { batch->run_ranges(); });
    }
    batch->run_ranges();
    std::unique_lock lock(batch->mutex);
    batch->done_cv.wait(lock, [&] { return batch->done == batch->ranges; });
    if (batch->failure) {
        std::rethrow_exception(batch->failure);
    }
}

} // namespace quadface
