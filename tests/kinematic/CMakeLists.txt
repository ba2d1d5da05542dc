# Tests of server/kinematic. hand_links_test and sim_agreement_test link graspd_sim to compare
# the FCL links and the kinematic closure with the simulator's; the rest do not see Bullet.
graspd_test(kinematic_hand_links_test SOURCES hand_links_test.cpp DEPS graspd_kinematic graspd_sim)
graspd_test(kinematic_clearance_test SOURCES hand_clearance_test.cpp DEPS graspd_kinematic)
graspd_test(kinematic_closure_test SOURCES closure_test.cpp DEPS graspd_kinematic)
graspd_test(kinematic_sim_agreement_test SOURCES sim_agreement_test.cpp
            DEPS graspd_kinematic graspd_sim)
graspd_test(kinematic_plugin_approach_test SOURCES plugin_approach_test.cpp
            DEPS graspd_style_support)
