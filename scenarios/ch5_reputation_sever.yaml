# Chapter 5, beyond the seed (Remark 5.1): ch5_reputation.yaml with severing. At its weight
# updates an agent sets a_ij = 0 for a neighbour whose trust sigma_ij is below sigma_T = 0.01
# and normalizes over the others. The threshold sits below every trust the agents' accurate
# but imperfect estimates give before the fault (the lowest, f2's of f1, is exp(-2 sqrt 2) =
# 0.059) and far above the faulty agent's (exp(-127)). The run reports where the severed graph
# fails Assumption 5.1 (metrics.json, "graph_checks").
# Run:  mjsync run ch5_reputation_sever
schema_version: 1
extends: ch5_reputation.yaml
name: ch5_reputation_sever
description: >
  Remark 5.1 (beyond the seed): severing neighbours whose trust is below sigma_T = 0.01 at the
  weight updates of (5-7).
controller:
  type: reputation
  gains: {k: 60, lam: 20, s: 1.0, t_bar: 10.0, eta_zeta: 10.0, eta_sigma: 0.1,
          reputation: weighted, dwell_time: 2.4, first_update: 120.0, sever_below: 0.01,
          rounds: 1}
