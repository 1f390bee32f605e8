include(GoogleTest)

# silofill_add_test(NAME source... LIBS lib...): one GoogleTest executable per tested header.
function(silofill_add_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main silofill_warnings)
  target_compile_definitions(${name} PRIVATE
    SILOFILL_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SILOFILL_BINARY="$<TARGET_FILE:silofill>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

add_subdirectory(lattice)

# Under the sanitizers (the preset "asan") the other tests' own code is compiled without optimisation:
# still instrumented, and what runs long is the library code they call, which keeps the preset's -O1. UBSan
# at -O1 doubles the compile time of a test file (tests/cli/run_cli_test.cpp: 29 s at -O1, 14 s at -O0, on
# 2026-12-21), and the test files are most of the ASan build in CI. The lattice tests keep -O1: they run
# the rule tables over every state through header templates instantiated in the test itself
# (Erosion.TwoSpeciesObstacleRuleOverEveryStateAndVariant took 44 s at -O0).
if(SILOFILL_SANITIZE)
  add_compile_options(-O0)
endif()
add_subdirectory(continuum)
add_subdirectory(compare)
add_subdirectory(app)
add_subdirectory(cli)
add_subdirectory(fuzz)

add_test(NAME layout_dependencies COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/check-layout")
# The install rules and the installed program's data lookup (issue 20); CI runs the whole check-install.
add_test(NAME install_quick COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/check-install" --quick "${PROJECT_BINARY_DIR}")
