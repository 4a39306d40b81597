// PPO on the reach task and on the default pressure-control env (issue 6): environment
// steps per second including the updates (target >= 5,000 on 2 cores), and the latency of
// one action of a saved policy (target <= 50 us). LibTorch runs on one intra-op thread (PpoOptions'
// default).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "tactile/rl/policy.hpp"
#include "tactile/rl/ppo.hpp"
#include "tactile/rl/pressure_control_env.hpp"
#include "tactile/rl/reach_env.hpp"
#include "tactile/rl/time_limit.hpp"

namespace {

using namespace tactile::rl;

SyncVectorEnv reach_envs(int n) {
  return SyncVectorEnv::make(
      n, [](int) { return std::make_unique<TimeLimit>(std::make_unique<ReachEnv>(), 50); });
}

// One iteration = one rollout of n_steps x envs steps + 10 epochs of 64-sample
// minibatches over it (SB3's defaults). Arg: number of copies; n_steps = 2048 / copies so
// that every iteration has the same 2048 samples.
void BM_PpoReach_StepsPerSecondWithUpdates(benchmark::State& state) {
  const int copies = static_cast<int>(state.range(0));
  SyncVectorEnv envs = reach_envs(copies);
  PpoOptions options;
  options.n_steps = 2048 / copies;
  PpoTrainer trainer(envs, options);
  std::int64_t steps = 0;
  for (auto _ : state) {
    const UpdateLog log = trainer.iterate();
    benchmark::DoNotOptimize(log.policy_loss);
    steps += static_cast<std::int64_t>(options.n_steps) * copies;
  }
  state.counters["env_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PpoReach_StepsPerSecondWithUpdates)
    ->Arg(1)
    ->Arg(8)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

// The same on the default pressure env (surface 3's reconstruction, computed once before
// the timing, as `tactile rl train` does): what training the thesis' task costs.
void BM_PpoPressure_StepsPerSecondWithUpdates(benchmark::State& state) {
  static const auto surface = PressureSurface::reference("3", PressureSurfaceOptions::defaults());
  SyncVectorEnv envs = SyncVectorEnv::make(1, [](int) { return make_pressure_env(surface); });
  PpoOptions options;
  options.log_std_init = -1.0;
  PpoTrainer trainer(envs, options);
  std::int64_t steps = 0;
  for (auto _ : state) {
    const UpdateLog log = trainer.iterate();
    benchmark::DoNotOptimize(log.policy_loss);
    steps += options.n_steps;
  }
  state.counters["env_steps_per_s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PpoPressure_StepsPerSecondWithUpdates)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);

// Environment steps alone (no learner): the floor of the toy env + vector env + TimeLimit.
void BM_PpoReach_EnvStepsOnly(benchmark::State& state) {
  SyncVectorEnv envs = reach_envs(1);
  envs.reset(0);
  const std::vector<Action> action{(Action(1) << 0.3).finished()};
  for (auto _ : state) benchmark::DoNotOptimize(envs.step(action).rewards(0));
}
BENCHMARK(BM_PpoReach_EnvStepsOnly);

std::string saved_reach_policy() {
  const std::string dir =
      (std::filesystem::temp_directory_path() / "tactile_bench_ppo_policy").string();
  SyncVectorEnv envs = reach_envs(1);
  PpoOptions options;
  options.n_steps = 256;
  PpoTrainer trainer(envs, options);
  trainer.iterate();
  trainer.save(dir);
  return dir;
}

// SavedPolicy::act: normalise + 64-64 tanh MLP (Eigen, float) + clamp.
void BM_SavedPolicy_ActLatency(benchmark::State& state) {
  const SavedPolicy policy = SavedPolicy::load(saved_reach_policy());
  Obs obs = (Obs(2) << 0.1, -0.4).finished();
  for (auto _ : state) {
    obs(0) = -obs(0);
    benchmark::DoNotOptimize(policy.act(obs)(0));
  }
}
BENCHMARK(BM_SavedPolicy_ActLatency)->Unit(benchmark::kMicrosecond);

// The same action through the TorchScript module (what Python / torch::jit::load run).
void BM_SavedPolicy_ActTorchScriptLatency(benchmark::State& state) {
  const SavedPolicy policy = SavedPolicy::load(saved_reach_policy());
  Obs obs = (Obs(2) << 0.1, -0.4).finished();
  for (auto _ : state) {
    obs(0) = -obs(0);
    benchmark::DoNotOptimize(policy.act_torchscript(obs)(0));
  }
}
BENCHMARK(BM_SavedPolicy_ActTorchScriptLatency)->Unit(benchmark::kMicrosecond);

}  // namespace
