surfaces: {names: "3", resolution_mm: 3}
evaluation: {points: 1000}
reconstruction: {compare_method: none}
sensitivity: {surfaces: "3", spacings_mm: "25,30", tilts_deg: "0,4"}
rl: {iterations: 1, n_steps: 128, eval_episodes: 1}
pressure: {iterations: 2, eval_episodes: 5}
texture: {runs: 2, val_runs: 1, epochs: 2, patience: 1}
