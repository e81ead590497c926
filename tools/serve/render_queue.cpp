// The render worker of `quadface serve` (serve.hpp): one lane per client, served in turn.
#include "serve.hpp"

#include <algorithm>

namespace quadface::serve {

struct RenderQueue::Job {
    Work work;
    bool done = false;
    bool superseded = false;
    std::exception_ptr failure;
    std::condition_variable finished;
};

RenderQueue::RenderQueue(RenderLimits limits) : limits_(limits) {
    limits_.max_pending = std::max<std::size_t>(1, limits_.max_pending);
    limits_.per_client = std::max<std::size_t>(1, limits_.per_client);
    worker_ = std::thread([this] { loop(); });
}

RenderQueue::~RenderQueue() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
        // Waiting requests are answered as superseded: the server is going away.
        for (auto& [client, lane] : lanes_) {
            for (auto& job : lane.jobs) {
                job->superseded = true;
                job->finished.notify_all();
            }
        }
        lanes_.clear();
        turns_.clear();
        pending_ = 0;
    }
    wake_.notify_all();
    room_.notify_all();
    worker_.join();
}

bool RenderQueue::has_room(const std::string& client) const {
    if (pending_ >= limits_.max_pending) {
        return false;
    }
    const auto it = lanes_.find(client);
    return it == lanes_.end() || it->second.jobs.size() < limits_.per_client;
}

RenderQueue::Status RenderQueue::run(const std::string& client, bool coalesce, Work work) {
    auto job = std::make_shared<Job>();
    job->work = std::move(work);
    std::unique_lock lock(mutex_);
    if (stopping_) {
        return Status::Busy;
    }
    Lane* lane = nullptr;
    if (auto it = lanes_.find(client); coalesce && it != lanes_.end() && !it->second.jobs.empty()) {
        // The newest parameters of a session replace its waiting ones, in the same place of the
        // round: the older request is answered at once, and the worker never renders a frame
        // that nobody will look at. The queue does not grow, so no room is needed.
        lane = &it->second;
        for (auto& old : lane->jobs) {
            old->superseded = true;
            old->finished.notify_all();
        }
        pending_ -= lane->jobs.size();
        lane->jobs.clear();
    } else {
        if (!has_room(client)) {
            // A slot frees with every frame; waiting a little for it beats sending the client
            // away, but only a bounded number of requests wait, and only so long.
            if (admitting_ >= limits_.max_admitting) {
                return Status::Busy;
            }
            ++admitting_;
            const bool room = room_.wait_for(lock, limits_.admit_wait,
                                             [&] { return stopping_ || has_room(client); });
            --admitting_;
            if (!room || stopping_) {
                return Status::Busy;
            }
            // A session's own newer request may have come in meanwhile: this one is older.
            if (auto now = lanes_.find(client);
                coalesce && now != lanes_.end() && !now->second.jobs.empty()) {
                return Status::Superseded;
            }
        }
        lane = &lanes_[client];
        if (lane->jobs.empty()) {
            turns_.push_back(client); // a lane that comes back waits for a whole round
        }
    }
    lane->jobs.push_back(job);
    ++pending_;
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
    return pending_;
}

std::size_t RenderQueue::admitting() const {
    std::lock_guard lock(mutex_);
    return admitting_;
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
        wake_.wait(lock, [&] { return stopping_ || (!paused_ && pending_ > 0); });
        if (stopping_) {
            return;
        }
        // One job of the lane whose turn it is; the lane goes to the back of the round if it
        // has more, and is forgotten when empty (so an idle client costs nothing).
        std::shared_ptr<Job> job;
        while (!job && !turns_.empty()) {
            const std::string client = turns_.front();
            turns_.pop_front();
            auto it = lanes_.find(client);
            if (it == lanes_.end() || it->second.jobs.empty()) {
                continue;
            }
            job = it->second.jobs.front();
            it->second.jobs.pop_front();
            if (it->second.jobs.empty()) {
                lanes_.erase(it);
            } else {
                turns_.push_back(client);
            }
        }
        if (!job) {
            pending_ = 0; // every lane is empty: nothing waits, whatever the count said
            continue;
        }
        --pending_;
        room_.notify_all();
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
