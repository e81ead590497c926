#pragma once
// One set of worker threads for all CPU work of a process: the CPU deformation kernels' loops
// and the image writers of a sequence (issue 16 item 7, issue 17 item 3). Threads start once,
// on first use, instead of on every call (a start costs 20-50 µs, a 64-head deform ~1 ms).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace quadface {

class ThreadPool {
public:
    /// `workers` threads besides the callers (0 is allowed: every loop then runs on its caller).
    explicit ThreadPool(unsigned workers);
    ~ThreadPool(); ///< runs the tasks already posted, then joins
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    /// The process's pool: hardware threads - 1 workers, so a loop on the calling thread plus
    /// the workers uses every core once.
    static ThreadPool& shared();

    unsigned worker_count() const { return static_cast<unsigned>(workers_.size()); }

    /// Queues `task` for a worker. A task must not throw (an escaping exception terminates, as
    /// from a std::thread); it may post more tasks or run parallel_for.
    void post(std::function<void()> task);

    /// Runs fn(begin, end) over [0, count) in contiguous ranges on up to `max_tasks` threads (0,
    /// or more than there are: worker_count() + 1), never splitting below `min_per_task` items,
    /// the caller working too.
    /// Returns when every range is done; the first exception a range threw is rethrown then.
    /// Safe to call from a worker (the caller's own share never waits for a free worker).
    void parallel_for(std::size_t count, unsigned max_tasks, std::size_t min_per_task,
                      const std::function<void(std::size_t, std::size_t)>& fn);

private:
    void work();

    std::mutex mutex_;
    std::condition_variable has_work_;
    std::deque<std::function<void()>> tasks_;
    bool stopping_ = false;
    std::vector<std::thread> workers_;
};

} // namespace quadface
