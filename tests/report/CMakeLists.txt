# report: graspctl report / view / render. Unit tests of the C++ parts, and an end-to-end test
# that runs a small real campaign through a local graspd and opens its report in headless
# Chromium (playwright-core from the build's node_modules; no network at test time).
graspd_test(report_unit_test
  SOURCES hand_scene_test.cpp report_html_test.cpp report_data_test.cpp
  DEPS graspd_report graspd_hand graspd_sim)

if(TARGET graspctl AND TARGET graspd)
  add_test(NAME report.browser
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/report_browser_test.py
                   $<TARGET_FILE:graspctl> $<TARGET_FILE:graspd> ${GRASPD_REPORT_NODE_MODULES}
                   /usr/bin/chromium)
  set_tests_properties(report.browser PROPERTIES LABELS "report" TIMEOUT 180)
endif()
