# Run by the build (target silofill_build_info, every time): writes build_info.cpp with the version and the
# commit the sources are at now, so that a build tree configured at one commit and rebuilt at another records
# the commit it was built from. The file is replaced only when its text changes, so an unchanged commit
# recompiles nothing. Inputs: SOURCE_DIR, INPUT, OUTPUT, PROJECT_VERSION.
execute_process(COMMAND git describe --always --dirty --tags
                WORKING_DIRECTORY "${SOURCE_DIR}"
                OUTPUT_VARIABLE SILOFILL_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT SILOFILL_GIT_DESCRIBE)
  set(SILOFILL_GIT_DESCRIBE "unknown")
endif()
configure_file("${INPUT}" "${OUTPUT}.new" @ONLY)
file(COPY_FILE "${OUTPUT}.new" "${OUTPUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUTPUT}.new")
