# sim: grasp trials in a Bullet physics world - the hand as a btMultiBody, the object as a rigid
# body, trial protocols and their outcomes. The only part of graspd that includes Bullet: its
# public headers expose graspd and Eigen types only, and Bullet is linked PRIVATE.
# Debian's double-precision build (bullet-float64.pc defines BT_USE_DOUBLE_PRECISION); HACD
# (libbullet-extras) has no pkg-config file of its own.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_library(GRASPD_HACD_LIBRARY NAMES HACD-float64 REQUIRED)

graspd_library(graspd_sim
  SOURCES
    hand_articulation.cpp
    power_grasp.cpp
    servo_approach.cpp
    servo_pose_source.cpp
    servo_world.cpp
    sim_object.cpp
    sim_settings.cpp
    trial.cpp
    trial_protocol.cpp
    detail/box_cylinder_collision.cpp
    detail/bullet_world.cpp
    detail/cylinder_cylinder_collision.cpp
    detail/hand_rig.cpp
    detail/joint_space_contacts.cpp
    detail/joint_space_joint_rows.cpp
    detail/joint_space_solver.cpp
    detail/narrow_phase_manifold.cpp
    detail/object_shape.cpp
    detail/phase_motion.cpp
    detail/trial_world.cpp
  PUBLIC_DEPS graspd_cga graspd_hand graspd_geometry graspd_metrics Eigen3::Eigen graspd_common
  PRIVATE_DEPS PkgConfig::BULLET ${GRASPD_HACD_LIBRARY})
# The joint-space solver is bit-identical to Bullet's only with Bullet's roundings: Debian builds
# it for plain x86-64, where no multiply-add is fused (detail/joint_space_solver.h).
set_source_files_properties(detail/joint_space_solver.cpp detail/joint_space_joint_rows.cpp
                            PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
