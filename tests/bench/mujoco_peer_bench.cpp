// BM_MuJoCoPeerTick: the MuJoCo loop doing a tick's work (mujoco_peer.hpp) in the setting of
// BM_ClosedLoopTick (tick_bench.cpp), restarted as often, so that one `make bench` run compares
// the two.

#include <benchmark/benchmark.h>

#include "bench_setting.hpp"
#include "mujoco_peer.hpp"

namespace {

using namespace nsq;

constexpr long kTicksPerRun = 1000;  // as BM_ClosedLoopTick

void BM_MuJoCoPeerTick(benchmark::State& state) {
  const app::Scenario scenario = bench::first_obstacles(static_cast<int>(state.range(0)));
  bench::MuJoCoPeer peer(scenario);
  long active = 0, ticks = 0, contacts = 0;
  for (auto _ : state) {
    if (peer.step() == kTicksPerRun) peer.restart();
    peer.tick();
    active += static_cast<long>(peer.proximities().size());
    contacts += peer.data().ncon;
    ++ticks;
  }
  state.counters["active_pairs"] = static_cast<double>(active) / static_cast<double>(ticks);
  state.counters["margin_contacts"] = static_cast<double>(contacts) / static_cast<double>(ticks);
}
BENCHMARK(BM_MuJoCoPeerTick)->Arg(3);

}  // namespace
