# Fuzzing (issue 8). The bodies are a library of every build; the regression test runs the corpus and the
# regressions through them. The libFuzzer executables exist only in the clang preset "fuzz"
# (SILOFILL_FUZZ=ON); scripts/fuzz-ci builds and runs them.
add_library(silofill_fuzz_bodies STATIC fuzz_bodies.cpp)
target_include_directories(silofill_fuzz_bodies PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(silofill_fuzz_bodies PUBLIC silofill_study_files silofill::compare PRIVATE silofill_warnings)
# The command line as a whole links every command (and so the lattice and the continuum): a library of its own,
# so that the other targets build without them.
add_library(silofill_fuzz_command_line STATIC fuzz_command_line_body.cpp)
target_include_directories(silofill_fuzz_command_line PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(silofill_fuzz_command_line PUBLIC silofill::app PRIVATE silofill_warnings)

if(SILOFILL_FUZZ)
  foreach(target scene_loader csv_reader resume_file member_checkpoint continuum_checkpoint checkpoint_directory
                 command_line)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE silofill_fuzz_bodies silofill_warnings)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
  target_link_libraries(fuzz_command_line PRIVATE silofill_fuzz_command_line)
endif()

if(SILOFILL_BUILD_TESTS)
  silofill_add_test(fuzz_regressions_test fuzz_regressions_test.cpp LIBS silofill_fuzz_bodies
                    silofill_fuzz_command_line)
endif()
