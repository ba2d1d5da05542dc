# Checks on the repository itself: formatting and the README's promises.
add_test(NAME repo.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
add_test(NAME repo.readme_commands
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/readme_commands_test.py
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(repo.clang_format repo.readme_commands PROPERTIES LABELS "repo")
