# Test fixture (not a seed experiment): four Table 2-1 arms contained by two leaders under the
# containment law of Chapter 3, for the suites that hold every law to the same rules.
schema_version: 1
name: test_containment_arms
seed: 2
time: {duration: 4.0, dt: 0.001}
plant: {kind: two_link_arm}
agents:
  - {name: f1, params: {p1: 3.7, p2: 0.22, p3: 0.19, fd1: 5.3, fd2: 1.1}}
  - {name: f2, params: {p1: 3.5, p2: 0.20, p3: 0.25, fd1: 5.1, fd2: 1.3}}
  - {name: f3, params: {p1: 3.2, p2: 0.18, p3: 0.23, fd1: 5.2, fd2: 1.0}}
  - {name: f4, params: {p1: 3.0, p2: 0.17, p3: 0.21, fd1: 5.4, fd2: 1.2}}
leaders:
  - {name: L, trajectory: {expr: ["0.5*sin(t)", "0.3"]}}
  - {name: L2, trajectory: {expr: ["0.5*sin(t) + 0.4", "-0.3"]}}
network:
  edges: [[f1, f2], [f1, f3], [f2, f3], [f3, f4]]
  pins: {f1: {L: 1.0}, f4: {L2: 1.0}}
controller:
  type: containment
  gains: {k: [30, 10], chi: [2, 1], alpha1: 2, alpha2: 2}
