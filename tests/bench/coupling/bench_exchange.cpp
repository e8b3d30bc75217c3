// One coupled exchange (loads out, motion back) with 50-station messages: the Cyclone DDS transport
// against the in-memory transport, in one run. The DDS peer is a separate process (this program re-run
// with --echo), so the figure includes loopback UDP, serialisation and both processes' wake-ups.
//
// Counters: median_us and p99_us of the per-exchange round trip.
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <thread>

#include "rotor/coupling/dds_transport.hpp"
#include "rotor/coupling/memory_transport.hpp"

using namespace rotor::coupling;

namespace {

constexpr int kStations = 50;
constexpr Duration kWait(5000);

Subscriptions hub_subs() {
  Subscriptions s;
  s.motion = true;
  return s;
}
Subscriptions echo_subs() {
  Subscriptions s;
  s.loads = true;
  return s;
}

BladeLoads make_loads() {
  BladeLoads f;
  f.resize(kStations);
  for (int i = 0; i < kStations; ++i) f.r_m[i] = 0.26 + 2.2 * i / (kStations - 1);
  f.origin = "hub";
  return f;
}

/// The peer: answers every loads sample with a motion sample of the same size, until `count` done.
void echo(Transport& t, long count) {
  BladeLoads f;
  BladeMotion m;
  m.resize(kStations);
  m.origin = "echo";
  for (long i = 0; i < count; ++i) {
    if (!t.take(f, kWait)) return;
    m.run_id = t.run_id();
    m.step = f.step;
    m.w = f.fz;
    t.publish(m);
  }
}

void report(benchmark::State& state, std::vector<double>& us) {
  std::sort(us.begin(), us.end());
  state.counters["median_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[static_cast<std::size_t>(0.99 * (us.size() - 1))];
}

void exchange_loop(benchmark::State& state, Transport& hub) {
  BladeLoads f = make_loads();
  f.run_id = hub.run_id();
  BladeMotion back;
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    ++f.step;
    hub.publish(f);
    if (!hub.take(back, kWait) || back.step != f.step) {
      state.SkipWithError("exchange timed out");
      return;
    }
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  report(state, us);
}

constexpr long kExchanges = 20000;

void BM_ExchangeMemory(benchmark::State& state) {
  auto bus = std::make_shared<MemoryBus>();
  MemoryTransport hub(bus, "bench-memory", hub_subs());
  MemoryTransport peer(bus, "bench-memory", echo_subs());
  std::thread t([&] { echo(peer, kExchanges); });
  exchange_loop(state, hub);
  t.join();  // the echo ends after kExchanges answers, or after its wait timeout if the loop stopped early
}

std::string g_self;

void BM_ExchangeDds(benchmark::State& state) {
  const std::string run = "bench-dds-" + std::to_string(getpid());
  DdsTransport hub(run, hub_subs());
  const pid_t child = fork();
  if (child == 0) {
    execl(g_self.c_str(), g_self.c_str(), "--echo", run.c_str(), nullptr);
    _exit(127);
  }
  if (!wait_until([&] { return hub.matched_readers(Topic::kLoads) > 0; }, kWait)) {
    state.SkipWithError("echo process never matched");
  } else {
    // Warm-up exchanges settle discovery and the reliable protocol before timing.
    exchange_loop(state, hub);
  }
  kill(child, SIGTERM);
  waitpid(child, nullptr, 0);
}

}  // namespace

BENCHMARK(BM_ExchangeMemory)->Iterations(kExchanges)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ExchangeDds)->Iterations(kExchanges)->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--echo") == 0) {
    DdsTransport peer(argv[2], echo_subs());
    wait_until([&] { return peer.matched_readers(Topic::kMotion) > 0; }, kWait);
    echo(peer, 1L << 40);
    return 0;
  }
  g_self = std::string("/proc/self/exe");
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n > 0) g_self.assign(buf, n);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
