// The waiting room and the workers of `quadface serve` (connections.hpp).
#include "connections.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

namespace quadface::serve {

using SteadyClock = std::chrono::steady_clock;

struct Connection {
    int fd = -1;
    std::string buffer; ///< read, not yet consumed
    std::size_t consumed = 0;
    std::size_t requests = 0;
    SteadyClock::time_point idle_deadline;

    std::size_t buffered() const { return buffer.size() - consumed; }
};

namespace {

/// Short slices, so that stop() is never kept waiting by a silent client.
constexpr auto poll_slice = std::chrono::milliseconds(200);

int remaining_ms(SteadyClock::time_point deadline) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - SteadyClock::now());
    return static_cast<int>(std::clamp<std::int64_t>(left.count(), 0, poll_slice.count()));
}

void address_of(int fd, bool peer, std::string& ip, int& port) {
    sockaddr_storage addr{};
    socklen_t len = sizeof addr;
    auto* sa = reinterpret_cast<sockaddr*>(&addr);
    if ((peer ? getpeername(fd, sa, &len) : getsockname(fd, sa, &len)) != 0) {
        return;
    }
    char text[INET6_ADDRSTRLEN] = {};
    if (addr.ss_family == AF_INET) {
        const auto* in = reinterpret_cast<sockaddr_in*>(&addr);
        inet_ntop(AF_INET, &in->sin_addr, text, sizeof text);
        port = ntohs(in->sin_port);
    } else if (addr.ss_family == AF_INET6) {
        const auto* in6 = reinterpret_cast<sockaddr_in6*>(&addr);
        inet_ntop(AF_INET6, &in6->sin6_addr, text, sizeof text);
        port = ntohs(in6->sin6_port);
    }
    ip = text;
}

} // namespace

DeadlineStream::DeadlineStream(Connection& c, SteadyClock::time_point read_deadline,
                               std::chrono::milliseconds write_timeout,
                               const std::atomic<bool>& stopping)
    : c_(c), read_deadline_(read_deadline), write_timeout_(write_timeout), stopping_(stopping) {}

bool DeadlineStream::wait(short events, SteadyClock::time_point deadline) const {
    while (!stopping_.load()) {
        pollfd p{c_.fd, events, 0};
        const int n = ::poll(&p, 1, remaining_ms(deadline));
        if (n > 0) {
            return true; // readable, writable, or an error that the next call reports
        }
        if (n < 0 && errno != EINTR) {
            return false;
        }
        if (SteadyClock::now() >= deadline) {
            return false;
        }
    }
    return false;
}

bool DeadlineStream::fill() const {
    if (c_.consumed > 0 && c_.consumed == c_.buffer.size()) {
        c_.buffer.clear();
        c_.consumed = 0;
    }
    char chunk[4096];
    for (;;) {
        const ssize_t n = ::recv(c_.fd, chunk, sizeof chunk, MSG_DONTWAIT);
        if (n > 0) {
            c_.buffer.append(chunk, static_cast<std::size_t>(n));
            return true;
        }
        if (n == 0) {
            return false;
        }
        if (errno == EINTR) {
            continue;
        }
        if ((errno != EAGAIN && errno != EWOULDBLOCK) || !wait(POLLIN, read_deadline_)) {
            return false;
        }
    }
}

bool DeadlineStream::is_readable() const {
    return c_.buffered() > 0 || wait(POLLIN, read_deadline_);
}

bool DeadlineStream::is_writable() const {
    return wait(POLLOUT, SteadyClock::now() + write_timeout_);
}

ssize_t DeadlineStream::read(char* ptr, size_t size) {
    if (c_.buffered() == 0 && !fill()) {
        return -1;
    }
    const std::size_t n = std::min(size, c_.buffered());
    std::memcpy(ptr, c_.buffer.data() + c_.consumed, n);
    c_.consumed += n;
    return static_cast<ssize_t>(n);
}

ssize_t DeadlineStream::write(const char* ptr, size_t size) {
    const auto deadline = SteadyClock::now() + write_timeout_;
    std::size_t done = 0;
    while (done < size) {
        const ssize_t n = ::send(c_.fd, ptr + done, size - done, MSG_DONTWAIT | MSG_NOSIGNAL);
        if (n > 0) {
            done += static_cast<std::size_t>(n);
        } else if (n < 0 && errno == EINTR) {
            continue;
        } else if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            if (!wait(POLLOUT, deadline)) {
                return -1;
            }
        } else {
            return -1;
        }
    }
    return static_cast<ssize_t>(done);
}

void DeadlineStream::get_remote_ip_and_port(std::string& ip, int& port) const {
    address_of(c_.fd, true, ip, port);
}

void DeadlineStream::get_local_ip_and_port(std::string& ip, int& port) const {
    address_of(c_.fd, false, ip, port);
}

socket_t DeadlineStream::socket() const {
    return c_.fd;
}

std::optional<std::string> DeadlineStream::peek_request_line(std::size_t limit) {
    for (;;) {
        const std::string_view pending(c_.buffer.data() + c_.consumed, c_.buffered());
        if (const auto end = pending.find("\r\n"); end != std::string_view::npos) {
            return end <= limit ? std::optional<std::string>(pending.substr(0, end)) : std::nullopt;
        }
        if (pending.size() > limit || !fill()) {
            return std::nullopt;
        }
    }
}

void write_plain_response(int fd, int status, std::string_view reason, std::string_view body,
                          std::string_view extra_headers) {
    std::string text = "HTTP/1.1 " + std::to_string(status) + " " + std::string(reason) +
                       "\r\nContent-Type: text/plain; charset=utf-8\r\nContent-Length: " +
                       std::to_string(body.size()) +
                       "\r\nCache-Control: no-store\r\nConnection: close\r\n" +
                       std::string(extra_headers) + "\r\n" + std::string(body);
    // A fresh socket's send buffer takes a few hundred bytes at once; a client that does not
    // read is not waited for.
    const ssize_t sent = ::send(fd, text.data(), text.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
    static_cast<void>(sent);
}

ConnectionPool::ConnectionPool(ConnectionLimits limits, Serve serve)
    : limits_(limits), serve_(std::move(serve)) {
    if (::pipe2(wake_pipe_, O_NONBLOCK | O_CLOEXEC) != 0) {
        throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    }
    room_ = std::thread([this] { waiting_room(); });
    for (std::size_t i = 0; i < std::max<std::size_t>(1, limits_.workers); ++i) {
        workers_.emplace_back([this] { work(); });
    }
}

ConnectionPool::~ConnectionPool() {
    stop();
    ::close(wake_pipe_[0]);
    ::close(wake_pipe_[1]);
}

void ConnectionPool::wake() {
    const char byte = 1;
    const ssize_t n = ::write(wake_pipe_[1], &byte, 1); // full pipe: a wake-up is pending anyway
    static_cast<void>(n);
}

void ConnectionPool::reject(int fd) {
    write_plain_response(fd, 503, "Service Unavailable", "server busy: try again\n",
                         "Retry-After: 1\r\n");
    ::shutdown(fd, SHUT_RDWR);
    ::close(fd);
}

void ConnectionPool::admit(int fd) {
    if (stopping_.load() || open_.load() >= limits_.max_connections) {
        reject(fd);
        return;
    }
    ++open_;
    const int flags = ::fcntl(fd, F_GETFL);
    ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
    // httplib writes a reply's head and body separately; with Nagle the body waited for the
    // client's delayed ACK (~40 ms) on every kept-alive request.
    const int yes = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
    auto c = std::make_unique<Connection>();
    c->fd = fd;
    c->idle_deadline = SteadyClock::now() + limits_.idle_timeout;
    {
        std::lock_guard lock(room_mutex_);
        entering_.push_back(std::move(c));
    }
    wake();
}

void ConnectionPool::close_connection(std::unique_ptr<Connection> c) {
    ::shutdown(c->fd, SHUT_RDWR);
    ::close(c->fd);
    --open_;
}

void ConnectionPool::to_worker(std::unique_ptr<Connection> c) {
    {
        std::lock_guard lock(ready_mutex_);
        if (ready_.size() < limits_.max_queued) {
            ready_.push_back(std::move(c));
            ++with_workers_;
            ready_cv_.notify_one();
            return;
        }
    }
    reject(c->fd);
    c->fd = -1;
    --open_;
}

void ConnectionPool::back_to_room(std::unique_ptr<Connection> c) {
    c->idle_deadline = SteadyClock::now() + limits_.idle_timeout;
    {
        std::lock_guard lock(room_mutex_);
        entering_.push_back(std::move(c));
    }
    wake();
}

void ConnectionPool::waiting_room() {
    std::vector<std::unique_ptr<Connection>> idle;
    std::vector<pollfd> fds;
    while (!stopping_.load()) {
        {
            std::lock_guard lock(room_mutex_);
            for (auto& c : entering_) {
                idle.push_back(std::move(c));
            }
            entering_.clear();
        }
        fds.assign(1, pollfd{wake_pipe_[0], POLLIN, 0});
        auto next = SteadyClock::now() + poll_slice;
        for (const auto& c : idle) {
            fds.push_back(pollfd{c->fd, POLLIN, 0});
            next = std::min(next, c->idle_deadline);
        }
        const int n = ::poll(fds.data(), fds.size(), remaining_ms(next));
        if (n < 0 && errno != EINTR) {
            break;
        }
        if (fds[0].revents != 0) {
            char drain[256];
            while (::read(wake_pipe_[0], drain, sizeof drain) > 0) {
            }
        }
        const auto now = SteadyClock::now();
        std::vector<std::unique_ptr<Connection>> still;
        for (std::size_t i = 0; i < idle.size(); ++i) {
            if (fds[i + 1].revents != 0) {
                to_worker(std::move(idle[i])); // bytes, or a close that the worker sees
            } else if (now >= idle[i]->idle_deadline) {
                close_connection(std::move(idle[i]));
            } else {
                still.push_back(std::move(idle[i]));
            }
        }
        idle.swap(still);
    }
    for (auto& c : idle) {
        close_connection(std::move(c));
    }
}

void ConnectionPool::work() {
    for (;;) {
        std::unique_ptr<Connection> c;
        {
            std::unique_lock lock(ready_mutex_);
            ready_cv_.wait(lock, [&] { return stopping_.load() || !ready_.empty(); });
            if (stopping_.load()) {
                return;
            }
            c = std::move(ready_.front());
            ready_.pop_front();
        }
        bool keep = true;
        do {
            DeadlineStream stream(*c, SteadyClock::now() + limits_.request_timeout,
                                  limits_.write_timeout, stopping_);
            bool closed = false;
            const bool last = c->requests + 1 >= limits_.keep_alive_max;
            keep = serve_(stream, last, closed) && !closed && !last && !stopping_.load();
            ++c->requests;
        } while (keep && c->buffered() > 0); // pipelined: the next request is already here
        --with_workers_;
        if (keep) {
            back_to_room(std::move(c));
        } else {
            close_connection(std::move(c));
        }
    }
}

void ConnectionPool::stop() {
    if (stopping_.exchange(true)) {
        return;
    }
    wake();
    ready_cv_.notify_all();
    if (room_.joinable()) {
        room_.join();
    }
    for (auto& w : workers_) {
        if (w.joinable()) {
            w.join();
        }
    }
    std::lock_guard lock(ready_mutex_);
    for (auto& c : ready_) {
        close_connection(std::move(c));
    }
    ready_.clear();
    std::lock_guard room_lock(room_mutex_);
    for (auto& c : entering_) {
        close_connection(std::move(c));
    }
    entering_.clear();
}

} // namespace quadface::serve
