# Tests of server/sim. The campaign test reads the YCB meshes of ../shared/datasets.
graspd_test(sim_articulation_test SOURCES hand_articulation_test.cpp DEPS graspd_sim)
graspd_test(sim_object_test SOURCES sim_object_test.cpp DEPS graspd_sim LABELS dataset)
graspd_test(sim_campaign_test SOURCES campaign_test.cpp DEPS graspd_sim LABELS dataset)
graspd_test(sim_trial_physics_test SOURCES trial_physics_test.cpp DEPS graspd_sim)
graspd_test(sim_trial_robustness_test SOURCES trial_robustness_test.cpp DEPS graspd_sim)
graspd_test(sim_trial_protocol_test SOURCES trial_protocol_test.cpp DEPS graspd_sim)
