# A small batch: four primitives (one too wide for the hand) x two hand sizes x two
# friction coefficients, best 3 grasps of any kind each. 16 jobs, a few seconds on 2 cores:
#   fivehand synthesize examples/jobs/primitives.yaml --out out/synthesis
# Format: fivehand/synthesis/batch/jobfile.py (lengths in metres, masses in kg).
objects:
  - {name: ball, type: sphere, radius: 0.03, mass: 0.1}
  - {name: block, type: box, size: [0.05, 0.04, 0.06], mass: 0.15}
  - {name: can, type: cylinder, radius: 0.025, height: 0.1, mass: 0.2}
  - {name: crate, type: box, size: [0.3, 0.3, 0.3], mass: 0.5}   # wider than the pad gap: no grasps, and why
hands:
  - {hl: 0.19, hb: 0.09}      # typical adult male
  - {hl: 0.17, hb: 0.08}      # smaller hand
mu: [0.5, 1.0]
grasps: {kind: any, count: 3, max_attempts: 150}
seed: 0
gravity: [0, 0, -9.81]        # wrist frame, m/s^2
