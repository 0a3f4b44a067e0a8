# Gain tuning of the decentralized RISE law (2-13), (2-14) on the Sec. 2.4 experiment
# (../ch2_sync_rise.yaml) by the seed's protocol (Klotz 2015, Sec. 2.4): 10,000 random gain
# samples inside hand-chosen ranges; a sample is rejected unless |u| <= [500, 150] N m entry-wise
# for t in [0.2, 10] s; the result is the feasible sample of least J, the (2-37) cost over
# [2, 10] s. Both windows are the base scenario's `metrics:` section.
#   mjsync sweep scenarios/sweeps/ch2_rise.yaml --budget 20    # a first look
#   mjsync sweep scenarios/sweeps/ch2_rise.yaml --resume       # all 10,000, resumable
# A feasible sample simulates 10 s (about 0.4 s of one core of the 2-core development machine
# in batches of lanes); an infeasible one usually stops within its first second.
schema_version: 1
name: ch2_rise
description: >
  Seed Sec. 2.4 gain tuning of the RISE controller of ch2_sync_rise: random search over
  k, alpha1, alpha2, chi; cost J on [2, 10] s; effort bound |u| <= [500, 150] N m on [0.2, 10] s.
base: ../ch2_sync_rise.yaml
seed: 2015
sampler: random
budget: 10000
gains:
  # k of (2-13), uniform. Top: the law is explicit at the 1 ms control step, and the velocity
  # feedback (k + 1)(L_F + B) against the arms' smallest inertia makes k above about 55
  # oscillate (README, reproduction notes): at k = 55, 5 of the 8 corners of the alpha1, alpha2,
  # chi box below break the bound at t = 0.2 s already. Bottom: at k = 5 every corner that meets
  # the bound has J >= 0.9 (the hand-tuned point has 0.058), so lower k is not worth samples.
  # The first sweep's best had k = 51.5, near that top, so the top is now 70: what oscillates
  # breaks the bound or diverges within a few control steps, which the protocol rejects cheaply.
  k: {low: 5, high: 70, scale: linear}
  # alpha1 of (2-6) and alpha2 of (2-14), log-uniform (their effect is multiplicative). (2-28)
  # asks alpha > 1/2, hence the bottom 0.6. Large alpha1 and alpha2 together with small k
  # destabilize the weakly connected network mode (f4 diverged at t ~ 5.5 s with k = 30,
  # alpha1 = alpha2 = 15; with both at 15 and k = 5 or 30 |u1| passes 500 N m near t = 1 s);
  # such samples are left for the protocol to reject. The first sweep (alpha2 and chi up to
  # 15 and 400; reports/sweeps/ch2_rise_first/) found its best, #2931 (alpha1 = 4.0,
  # alpha2 = 14.3, chi = 392), against those two tops, and a grid past them
  # (sweeps/ch2_rise_edges.yaml) lowered J from 0.0256 to 0.0178 at alpha2 = 70, chi = 600:
  # alpha2 now reaches 300 (a grid at k = 55, alpha1 = 4, chi = 600 gave J = 0.0139 at
  # alpha2 = 150, and every alpha2 = 300 broke the effort bound) and chi 2000. alpha1's best
  # lay inside its range.
  alpha1: {low: 0.6, high: 15, scale: log}
  alpha2: {low: 0.6, high: 300, scale: log}
  # chi of (2-14), uniform: the robust sgn term. (2-29) bounds it below by the disturbance
  # bounds of Table 2-1 (1-5 N m) times network factors; 0 (no sgn term) is included to show
  # what the term buys: chi = 0 corners have J of 1 to 10, chi = 400 corners down to 0.3.
  chi: {low: 0, high: 2000, scale: linear}
  # The hand-tuned point k = 50, alpha1 = 6, alpha2 = 10, chi = 200 of the base scenario
  # (J = 0.058, max |u| = [163, 19] N m) lies inside every range.
cost: J
constraints:
  - {metric: max_abs_u, max: [500, 150]}    # entry-wise, all agents, t in [0.2, 10] s
