#include "serve.hpp"

namespace quadface::serve {

struct RenderQueue::Job {
    std::string session;
    Work work;
    bool done = false;
    bool superseded = false;
    std::exception_ptr failure;
    std::condition_variable finished;
};

RenderQueue::RenderQueue(std::size_t max_pending)
    : max_pending_(max_pending == 0 ? 1 : max_pending), worker_([this] { loop(); }) {}

RenderQueue::~RenderQueue() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
        // Waiting requests are answered as superseded: the server is going away.
        for (auto& job : queue_) {
            job->superseded = true;
            job->finished.notify_all();
        }
        queue_.clear();
    }
    wake_.notify_all();
    worker_.join();
}

RenderQueue::Status RenderQueue::run(const std::string& session, Work work) {
    auto job = std::make_shared<Job>();
    job->session = session;
    job->work = std::move(work);
    std::unique_lock lock(mutex_);
    if (stopping_) {
        return Status::Busy;
    }
    if (!session.empty()) {
        // The newest parameters of a session replace its waiting ones: the older request is
        // answered at once, and the worker never renders a frame that nobody will look at.
        for (auto it = queue_.begin(); it != queue_.end();) {
            if ((*it)->session == session) {
                (*it)->superseded = true;
                (*it)->finished.notify_all();
                it = queue_.erase(it);
            } else {
                ++it;
            }
        }
    }
    if (queue_.size() >= max_pending_) {
        return Status::Busy;
    }
    queue_.push_back(job);
    wake_.notify_all();
    job->finished.wait(lock, [&] { return job->done || job->superseded; });
    if (job->superseded) {
        return Status::Superseded;
    }
    if (job->failure) {
        std::rethrow_exception(job->failure);
    }
    return Status::Done;
}

std::size_t RenderQueue::pending() const {
    std::lock_guard lock(mutex_);
    return queue_.size();
}

void RenderQueue::pause() {
    std::lock_guard lock(mutex_);
    paused_ = true;
}

void RenderQueue::resume() {
    {
        std::lock_guard lock(mutex_);
        paused_ = false;
    }
    wake_.notify_all();
}

void RenderQueue::loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
        wake_.wait(lock, [&] { return stopping_ || (!paused_ && !queue_.empty()); });
        if (stopping_) {
            return;
        }
        auto job = queue_.front();
        queue_.pop_front();
        lock.unlock();
        try {
            job->work();
        } catch (...) {
            job->failure = std::current_exception();
        }
        lock.lock();
        job->done = true;
        job->finished.notify_all();
    }
}

} // namespace quadface::serve
