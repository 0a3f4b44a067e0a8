# bad input: a check on a misspelled metric
# exit: 2
# error: {file}:6: checks[0].metric: unknown metric 'final_traking_error' (did you mean 'final_tracking_error'? known for two_link_arm: J, max_u_norm, max_abs_u, final_tracking_error, diverged_at, effort_rms, effort_tv, chattering)
extends: ../../scenarios/ch2_sync_rise.yaml
checks:
  - {metric: final_traking_error, max: 0.05}
