# The grasp-type benchmark's object set (bench/bench_types.py): every grasp type that applies to
# each object, for the default hand, mu 0.8.
objects:
  - {name: cyl20, type: cylinder, radius: 0.01, height: 0.12, mass: 0.05}    # 2 cm diameter
  - {name: cyl60, type: cylinder, radius: 0.03, height: 0.14, mass: 0.2}     # 6 cm diameter
  - {name: ball60, type: sphere, radius: 0.03, mass: 0.1}
  - {name: disk, type: cylinder, radius: 0.035, height: 0.015, mass: 0.05}   # 7 cm across, 1.5 cm thick
  - {name: coin, type: cylinder, radius: 0.0075, height: 0.003, mass: 0.005} # 1.5 cm across, 3 mm thick
  - {name: cube50, type: box, size: [0.05, 0.05, 0.05], mass: 0.12}
  - {name: pen, type: cylinder, radius: 0.005, height: 0.14, mass: 0.02}     # pen-sized rod
  - {name: mug, type: mesh, path: meshes/cup.stl, mass: 0.08}                # open cup, 3 cm x 8 cm
hands:
  - {hl: 0.19, hb: 0.09}
mu: 0.8
grasps: {type: all, count: 3, max_attempts: 150}
seed: 0
