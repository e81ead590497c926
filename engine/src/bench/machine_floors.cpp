#include "quadface/machine_floors.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

#include <immintrin.h>

namespace quadface {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

template <typename Work> double run_on_threads(unsigned threads, Work work) {
    std::vector<std::thread> pool;
    const auto start = Clock::now();
    for (unsigned t = 0; t < threads; ++t) {
        pool.emplace_back([&, t] { work(t); });
    }
    for (auto& thread : pool) {
        thread.join();
    }
    return seconds_since(start);
}

double measure_triad(std::size_t bytes_per_array, unsigned threads, int repeats) {
    const std::size_t n = std::max<std::size_t>(bytes_per_array / sizeof(double), 1024);
    std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
    const std::size_t chunk = (n + threads - 1) / threads;
    // First touch from the worker threads, as STREAM does, so pages land near their user.
    run_on_threads(threads, [&](unsigned t) {
        const std::size_t lo = std::min(n, t * chunk), hi = std::min(n, lo + chunk);
        for (std::size_t i = lo; i < hi; ++i) {
            a[i] = 0.0;
            b[i] = 1.0;
            c[i] = 2.0;
        }
    });
    const double scalar = 3.0;
    double best = 1e30;
    for (int r = 0; r < repeats; ++r) {
        const double s = run_on_threads(threads, [&](unsigned t) {
            const std::size_t lo = std::min(n, t * chunk), hi = std::min(n, lo + chunk);
            double* __restrict pa = a.get();
            const double* __restrict pb = b.get();
            const double* __restrict pc = c.get();
            for (std::size_t i = lo; i < hi; ++i) {
                pa[i] = pb[i] + scalar * pc[i];
            }
        });
        best = std::min(best, s);
    }
    // Keep the result observable so the loop is not removed.
    volatile double sink = a[n / 2];
    (void)sink;
    return 3.0 * static_cast<double>(n * sizeof(double)) / best / 1e9;
}

constexpr int fma_chains = 12;
constexpr long fma_iterations = 4'000'000;

// Independent chains hide the FMA latency (4 cycles, 2 pipes -> at least 8 chains in flight).
// Intrinsics, because -std=c++20 turns off floating-point contraction of a*b+c.
__attribute__((target("avx2,fma"))) float fma_avx2(float seed) {
    __m256 acc[fma_chains];
    for (int c = 0; c < fma_chains; ++c) {
        acc[c] = _mm256_set1_ps(seed + static_cast<float>(c));
    }
    const __m256 mul = _mm256_set1_ps(0.999999f), add = _mm256_set1_ps(1e-7f);
    for (long i = 0; i < fma_iterations; ++i) {
#pragma GCC unroll 12
        for (int c = 0; c < fma_chains; ++c) {
            acc[c] = _mm256_fmadd_ps(acc[c], mul, add);
        }
    }
    float sum = 0;
    for (int c = 0; c < fma_chains; ++c) {
        sum += _mm256_cvtss_f32(acc[c]);
    }
    return sum;
}

__attribute__((target("avx512f"))) float fma_avx512(float seed) {
    __m512 acc[fma_chains];
    for (int c = 0; c < fma_chains; ++c) {
        acc[c] = _mm512_set1_ps(seed + static_cast<float>(c));
    }
    const __m512 mul = _mm512_set1_ps(0.999999f), add = _mm512_set1_ps(1e-7f);
    for (long i = 0; i < fma_iterations; ++i) {
#pragma GCC unroll 12
        for (int c = 0; c < fma_chains; ++c) {
            acc[c] = _mm512_fmadd_ps(acc[c], mul, add);
        }
    }
    float sum = 0;
    for (int c = 0; c < fma_chains; ++c) {
        sum += _mm512_cvtss_f32(acc[c]);
    }
    return sum;
}

double measure_fma(unsigned threads, int repeats, int bits) {
    double best = 1e30;
    std::vector<float> sinks(threads);
    for (int r = 0; r < repeats; ++r) {
        const double s = run_on_threads(threads, [&](unsigned t) {
            sinks[t] = bits == 512 ? fma_avx512(static_cast<float>(t)) : fma_avx2(static_cast<float>(t));
        });
        best = std::min(best, s);
    }
    volatile float sink = sinks[0];
    (void)sink;
    const double lanes = bits / 32.0;
    const double flop = 2.0 * lanes * fma_chains * static_cast<double>(fma_iterations) * threads;
    return flop / best / 1e9;
}

} // namespace

MachineFloors measure_machine_floors(std::size_t triad_bytes_per_array, unsigned threads,
                                     int repeats) {
    MachineFloors floors;
    floors.threads = threads != 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
    repeats = std::max(1, repeats);
    floors.triad_gb_per_s = measure_triad(triad_bytes_per_array, floors.threads, repeats);
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f")) {
        floors.fma_vector_bits = 512;
    } else if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
        floors.fma_vector_bits = 256;
    }
    if (floors.fma_vector_bits != 0) {
        floors.fma_gflop_per_s = measure_fma(floors.threads, repeats, floors.fma_vector_bits);
    }
    return floors;
}

} // namespace quadface
