#include "pressure_controller_cli.hpp"

#include "tactile/geom/error.hpp"

namespace tactile::cli {

void add_controller_options(CLI::App& app, ControllerSettings& s) {
  app.add_option("--policy", s.policy,
                 "trained policy directory (tactile rl train --env pressure)");
  app.add_option("--controller", s.controller,
                 "a hand-made controller instead: proportional or integral (tuned baselines)")
      ->check(CLI::IsMember({"proportional", "integral"}));
  app.add_option("--bias", s.bias, "proportional: a0 (action at the target level)")
      ->capture_default_str();
  app.add_option("--gain", s.gain,
                 "proportional: gain per 100 counts of barometer error (default 0.05); "
                 "integral: per 100 counts and step (default 0.15)")
      ->each([&s](const std::string&) { s.gain_set = true; });
  app.add_option("--settle", s.adjustment.settle_readings,
                 "consecutive readings in [150, 250] that end an adjustment")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-steps", s.adjustment.max_steps, "control steps before giving up")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

LoadedController load_controller(const ControllerSettings& s,
                                 std::shared_ptr<const rl::PressureSurface> surface) {
  if (s.policy.empty() == s.controller.empty()) {
    throw InputError("--policy", "give either a policy directory or --controller proportional");
  }
  LoadedController out;
  out.adjustment = s.adjustment;
  if (s.controller == "integral") {
    rl::IntegralPressureController c;
    c.gain = s.gain_set ? s.gain : c.gain;
    out.act = c;
    out.description = {{"kind", "integral"}, {"gain", c.gain}, {"target", c.target}};
    return out;
  }
  if (!s.controller.empty()) {
    rl::ProportionalPressureController p;
    p.bias = s.bias;
    p.gain = s.gain;
    out.act = p;
    out.description = {
        {"kind", "proportional"}, {"bias", s.bias}, {"gain", s.gain}, {"target", p.target}};
    return out;
  }
  out.policy = std::make_shared<const rl::SavedPolicy>(rl::SavedPolicy::load(s.policy));
  rl::read_trained_env_variant(s.policy, out.adjustment.env);
  const rl::PressureControlEnv env(std::move(surface), out.adjustment.env);
  if (out.policy->observation_size() != env.observation_space().size() ||
      out.policy->action_size() != env.action_space().size()) {
    throw InputError(s.policy, "policy for observations of size " +
                                   std::to_string(out.policy->observation_size()) +
                                   ", the pressure env has " +
                                   std::to_string(env.observation_space().size()));
  }
  std::shared_ptr<const rl::SavedPolicy> policy = out.policy;
  out.act = [policy](const rl::Obs& obs) { return policy->act(obs); };
  out.description = {
      {"kind", "policy"}, {"policy", s.policy}, {"incremental", out.adjustment.env.incremental}};
  return out;
}

}  // namespace tactile::cli
