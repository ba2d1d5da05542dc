# The report test's campaign: two objects x two styles, one candidate each, with trajectories,
# so the report has a heat map, every chart and a 3D scene per trial. About a second of work.
campaign: report_test
seed: 7
mode: physics
objects:
  - {name: ball, sphere: {radius_m: 0.035}, mass_kg: 0.2}
  - {name: block, box: {size_m: [0.05, 0.07, 0.09]}, mass_kg: 0.3}
poses: {count: 1}
styles:
  - {plugin: graspd.style.three_point, max_candidates: 1, options: {compute_gws_volume: true}}
  - {plugin: graspd.style.base_plane, max_candidates: 1, options: {compute_gws_volume: true}}
friction: [0.8]
protocol:
  lift: {lift_height_m: 0.05, hold_s: 0.3}
trajectory: {rate_hz: 30, max_samples: 400}
