graspd_test(cga_multivector_test SOURCES multivector_test.cpp DEPS graspd_cga)
graspd_test(cga_entities_test SOURCES entities_test.cpp DEPS graspd_cga)
graspd_test(cga_motor_test SOURCES motor_test.cpp DEPS graspd_cga)
graspd_test(cga_oracle_test SOURCES oracle_test.cpp DEPS graspd_cga LABELS oracle)
