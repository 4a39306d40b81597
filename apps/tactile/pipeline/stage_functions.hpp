#pragma once
// The run functions of the registered stages (stage_*.cpp). Each writes into
// context.folder, throws InputError / Error on failure, and lists what it wrote.
#include "experiment_outputs.hpp"
#include "stage.hpp"

namespace tactile::cli::pipeline {

// `tactile experiment table-5.1` on the configured surfaces (stage_experiments.cpp).
StageOutputs run_table51_stage(const StageContext& context);
// `tactile experiment sensitivity` (stage_experiments.cpp).
StageOutputs run_sensitivity_stage(const StageContext& context);
StageOutputs run_table52_stage(const StageContext& context);
StageOutputs run_table53_stage(const StageContext& context);
// `tactile experiment table-5.4 --policy` with rl-pressure's policy (stage_experiments.cpp).
StageOutputs run_table54_stage(const StageContext& context);
// `tactile rl train --env reach` and `tactile rl eval` (stage_rl.cpp).
StageOutputs run_rl_reach_stage(const StageContext& context);
// `tactile rl train|eval|baselines --env pressure` (stage_rl.cpp): the policy in
// FOLDER/policy/ is what the table-5.4 and texture stages adjust waypoints with.
StageOutputs run_rl_pressure_stage(const StageContext& context);
// `tactile experiment section-5.5` (stage_texture.cpp): texture data, classifiers, table.
StageOutputs run_section55_stage(const StageContext& context);

// The stage's listing of what an experiment function says it wrote (stage_experiments.cpp).
StageOutputs listed_outputs(const ExperimentFiles& files);

}  // namespace tactile::cli::pipeline
