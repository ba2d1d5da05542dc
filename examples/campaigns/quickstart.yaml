# The quickstart campaign: three primitives and the paper's Table 1 surfaces, each grasped with
# the three grasp styles of the paper, one friction value, a lift trial per candidate.
#   graspctl campaign examples/campaigns/quickstart.yaml
# 6 objects x 1 pose x 3 styles x 1 friction = 18 work items, at most 2 candidates each.
# Units are SI (metres, kilograms, seconds, radians).
campaign: quickstart
seed: 20240601
mode: physics

objects:
  - name: ball
    sphere: {radius_m: 0.035}
    mass_kg: 0.2
  - name: block
    box: {size_m: [0.05, 0.07, 0.09]}
    mass_kg: 0.3
  - name: can
    cylinder: {radius_m: 0.033, height_m: 0.12}
    mass_kg: 0.35
  # The paper's Table 1 (read in metres): a particle, an arc of a cylinder, a plane. The hand
  # cannot close on all of them; what each style makes of them is part of the result.
  - name: table1_particle
    surface: paper_table1_particle
  - name: table1_cylinder
    surface: paper_table1_cylinder
  - name: table1_plane
    surface: paper_table1_plane

# One pose: the object at the world origin. For more, e.g.:
#   poses: {count: 4, x_m: [-0.01, 0.01], y_m: [-0.01, 0.01], yaw_rad: [0, 6.283185307179586]}
poses: {count: 1}

styles:
  - {plugin: graspd.style.three_point, max_candidates: 2}
  - {plugin: graspd.style.base_plane, max_candidates: 2}
  - {plugin: graspd.style.parallel, max_candidates: 2}

friction: [0.8]

protocol:
  lift: {lift_height_m: 0.1, hold_s: 1.0}

# Trajectories at 30 Hz, so the report written beside the database can replay every trial.
trajectory: {rate_hz: 30, max_samples: 400}
