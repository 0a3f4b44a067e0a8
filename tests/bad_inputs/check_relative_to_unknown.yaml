# bad input: a ratio check against a metric that does not exist
# exit: 2
# error: {file}:6: checks[0].relative_to: unknown metric 'J_40_6' (did you mean 'J_40_60'? known for unit_coriolis: J, max_u_norm, max_abs_u, final_tracking_error, diverged_at, effort_rms, effort_tv, chattering, ... (11 in all))
extends: ../../scenarios/ch5_reputation.yaml
checks:
  - {metric: J_100_120, relative_to: J_40_6, min: 1.5}
