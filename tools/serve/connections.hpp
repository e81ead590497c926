#pragma once
// The connection layer of `quadface serve` (issue 18). cpp-httplib 0.11 gives each connection a
// thread for its whole life and times out each read separately, so idle and trickling clients
// held every thread. Here a waiting room (one poll() thread) holds the open connections that
// have nothing to say, and a fixed set of workers parse only connections with bytes waiting;
// every request must arrive whole within a deadline, keep-alive is bounded in requests and idle
// time, and when the room or the queue is full a new connection gets a 503 at once.
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace quadface::serve {

struct ConnectionLimits {
    std::size_t workers = 16;          ///< threads that parse and answer requests
    std::size_t max_queued = 64;       ///< connections with bytes waiting for a worker
    std::size_t max_connections = 512; ///< open connections, idle ones included
    std::chrono::milliseconds request_timeout{5000}; ///< request line and headers, whole
    std::chrono::milliseconds idle_timeout{5000};    ///< silence before (and between) requests
    std::chrono::milliseconds write_timeout{10000};
    std::size_t keep_alive_max = 100; ///< requests per connection
    std::size_t max_request_line = 8192;
};

struct Connection;

/// httplib::Stream over a non-blocking socket with a read deadline for the whole request. Bytes
/// read past the request stay in the connection's buffer for the next (pipelined) request.
class DeadlineStream final : public httplib::Stream {
public:
    DeadlineStream(Connection& c, std::chrono::steady_clock::time_point read_deadline,
                   std::chrono::milliseconds write_timeout, const std::atomic<bool>& stopping);
    bool is_readable() const override;
    bool is_writable() const override;
    ssize_t read(char* ptr, size_t size) override;
    ssize_t write(const char* ptr, size_t size) override;
    void get_remote_ip_and_port(std::string& ip, int& port) const override;
    void get_local_ip_and_port(std::string& ip, int& port) const override;
    socket_t socket() const override;
    /// The request line (without CRLF), read within the deadline without consuming it; nullopt
    /// on timeout, close, or a line longer than `limit`.
    std::optional<std::string> peek_request_line(std::size_t limit);

private:
    bool fill() const;
    bool wait(short events, std::chrono::steady_clock::time_point deadline) const;

    Connection& c_;
    std::chrono::steady_clock::time_point read_deadline_;
    std::chrono::milliseconds write_timeout_;
    const std::atomic<bool>& stopping_;
};

/// Writes a complete small response and closes nothing (the caller does).
void write_plain_response(int fd, int status, std::string_view reason, std::string_view body,
                          std::string_view extra_headers = {});

class ConnectionPool {
public:
    /// Answers one request on `stream`; false or `closed` ends the connection. `last` asks for
    /// "Connection: close" (the keep-alive count is spent).
    using Serve = std::function<bool(DeadlineStream& stream, bool last, bool& closed)>;

    ConnectionPool(ConnectionLimits limits, Serve serve);
    ~ConnectionPool();
    ConnectionPool(const ConnectionPool&) = delete;
    ConnectionPool& operator=(const ConnectionPool&) = delete;

    /// Takes an accepted socket: into the waiting room, or a 503 and closed when full.
    void admit(int fd);
    void stop();
    std::size_t open_connections() const { return open_.load(); }
    /// Connections a worker is answering or that wait in the queue for one: once this reaches
    /// workers + max_queued, every new connection with bytes to say gets a 503.
    std::size_t with_workers() const { return with_workers_.load(); }

private:
    void waiting_room();
    void work();
    void to_worker(std::unique_ptr<Connection> c);
    void reject(int fd);
    void close_connection(std::unique_ptr<Connection> c);
    void back_to_room(std::unique_ptr<Connection> c);
    void wake();

    ConnectionLimits limits_;
    Serve serve_;
    std::atomic<bool> stopping_{false};
    std::atomic<std::size_t> open_{0};
    std::atomic<std::size_t> with_workers_{0};
    int wake_pipe_[2] = {-1, -1};

    std::mutex room_mutex_;
    std::vector<std::unique_ptr<Connection>> entering_; ///< handed over, not yet polled

    std::mutex ready_mutex_;
    std::condition_variable ready_cv_;
    std::deque<std::unique_ptr<Connection>> ready_;

    std::thread room_;
    std::vector<std::thread> workers_;
};

} // namespace quadface::serve
