# Which grasp types each ANSUR II percentile hand can do: the six percentile hands x a mixed object
# set x every grasp type that applies to each object (type: all) x 3 seeds. Per hand, summary.json
# gives types_achieved (distinct types over the object set, mean +- std over seeds) and which ones;
# figures/heatmap-types_achieved.png maps the count over HL x HB/HL.
#   fivehand design examples/design/percentile_types.yaml --out out/design-types
hands:
  percentiles: {sex: [female, male], p: [5, 50, 95]}
proportions: [paper]
objects:
  - {name: cyl60, type: cylinder, radius: 0.03, height: 0.14, mass: 0.2}     # 6 cm diameter
  - {name: cyl20, type: cylinder, radius: 0.01, height: 0.12, mass: 0.05}    # 2 cm diameter
  - {name: ball60, type: sphere, radius: 0.03, mass: 0.1}
  - {name: disk, type: cylinder, radius: 0.035, height: 0.015, mass: 0.05}   # 7 cm across, 1.5 cm thick
  - {name: cube50, type: box, size: [0.05, 0.05, 0.05], mass: 0.12}
mu: 0.8
seeds: 3
grasps: {type: all, count: 1, max_attempts: 60}
kinematics: {grid: 4}
pareto: [mass_kg, success_rate]
