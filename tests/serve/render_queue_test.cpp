// The render queue of `quadface serve` on its own (issue 18): clients are served in turn, one
// frame per lane per round, and a full lane makes its client wait for room, not another client.
// No device: the jobs only record their order.
#include "serve.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace qs = quadface::serve;

TEST(RenderQueue, ServesClientsInTurnNotInArrivalOrder) {
    qs::RenderLimits limits;
    limits.max_pending = 8;
    limits.per_client = 4;
    qs::RenderQueue queue(limits);
    queue.pause();
    std::mutex m;
    std::vector<std::string> order;
    std::vector<std::thread> clients;
    auto send = [&](const std::string& client, const std::string& name) {
        const std::size_t before = queue.pending();
        clients.emplace_back([&, client, name] {
            EXPECT_EQ(queue.run(client, false,
                                [&] {
                                    std::lock_guard lock(m);
                                    order.push_back(name);
                                }),
                      qs::RenderQueue::Status::Done);
        });
        for (int i = 0; i < 500 && queue.pending() == before; ++i) {
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
    };
    // A sends three frames back to back before B asks for one: B's is second, not fourth.
    send("A", "a1");
    send("A", "a2");
    send("A", "a3");
    send("B", "b1");
    send("C", "c1");
    ASSERT_EQ(queue.pending(), 5u);
    queue.resume();
    for (auto& t : clients) {
        t.join();
    }
    EXPECT_EQ(order, (std::vector<std::string>{"a1", "b1", "c1", "a2", "a3"}));
}

TEST(RenderQueue, AClientWithoutASessionWaitsForRoomInItsOwnLane) {
    qs::RenderLimits limits;
    limits.max_pending = 8;
    limits.per_client = 1;
    limits.admit_wait = std::chrono::milliseconds(200);
    qs::RenderQueue queue(limits);
    queue.pause();
    std::thread first(
        [&] { EXPECT_EQ(queue.run("A", false, [] {}), qs::RenderQueue::Status::Done); });
    for (int i = 0; i < 500 && queue.pending() == 0; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    // A's lane is full (1): A's second waits and is refused; B, with room, is queued.
    EXPECT_EQ(queue.run("A", false, [] {}), qs::RenderQueue::Status::Busy);
    std::thread other(
        [&] { EXPECT_EQ(queue.run("B", false, [] {}), qs::RenderQueue::Status::Done); });
    for (int i = 0; i < 500 && queue.pending() < 2; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    EXPECT_EQ(queue.pending(), 2u);
    queue.resume();
    first.join();
    other.join();
}
