# Chapter 5, Sec. 5.6 read the other way (beyond the seed): ch5_reputation.yaml with the agents
# updating their edge weights on every turn of the round robin, agent p at 120 + (p + 4 l) tau_d
# s for l = 0, 1, ... to the end of the run (each agent every 9.6 s, the network every 2.4 s).
# The weights on the faulty agent keep falling with its reputation (to ~1e-4 by 180 s).
# Run:  mjsync run ch5_reputation_repeated
schema_version: 1
extends: ch5_reputation.yaml
name: ch5_reputation_repeated
description: >
  Sec. 5.6 with the weight updates (5-7) repeated round robin every tau_d = 2.4 s from 120 s to
  the end, not once per agent.
controller:
  type: reputation
  gains: {k: 60, lam: 20, s: 1.0, t_bar: 10.0, eta_zeta: 10.0, eta_sigma: 0.1,
          reputation: weighted, dwell_time: 2.4, first_update: 120.0}
