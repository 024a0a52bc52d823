// host/core_round_trip: the time one cache line takes to go from one core to another and
// back [ns], between two threads pinned to the first two CPUs this process may use. The
// threaded step pays it for every line the threads share (the particles next to the split),
// and on a virtual machine it changes with where the host puts the vCPUs (110 to 560 ns in
// one hour here), so it belongs beside every two-thread figure.
#include <benchmark/benchmark.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace jamlab::bench {
namespace {

std::vector<int> allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) cpus.push_back(c);
  return cpus;
}

bool pin(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

void core_round_trip(benchmark::State& state) {
  const std::vector<int> cpus = allowed_cpus();
  if (cpus.size() < 2) {
    state.SkipWithError("needs two CPUs");
    return;
  }
  // The calling thread is pinned while it plays, then given its old CPUs back: threads it
  // starts later (OpenMP's) inherit its mask.
  cpu_set_t old_mask;
  sched_getaffinity(0, sizeof old_mask, &old_mask);
  constexpr long kTrips = 100000;
  alignas(64) std::atomic<long> ball{0};  // odd: with the partner; even: back
  double ns = 0;
  for (auto _ : state) {
    ball.store(0);
    std::thread partner([&] {
      pin(cpus[1]);
      for (long t = 0; t < kTrips; ++t) {
        while (ball.load(std::memory_order_acquire) != 2 * t + 1) {
        }
        ball.store(2 * t + 2, std::memory_order_release);
      }
    });
    pin(cpus[0]);
    const auto start = std::chrono::steady_clock::now();
    for (long t = 0; t < kTrips; ++t) {
      ball.store(2 * t + 1, std::memory_order_release);
      while (ball.load(std::memory_order_acquire) != 2 * t + 2) {
      }
    }
    ns =
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count() /
        kTrips;
    partner.join();
    pthread_setaffinity_np(pthread_self(), sizeof old_mask, &old_mask);
  }
  state.counters["round_trip_ns"] = ns;
}

BENCHMARK(core_round_trip)
    ->Name("host/core_round_trip")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace jamlab::bench
