# Writes the manual page silofill(1) from the program itself (`silofill man-page`, app/src/man_page.cpp),
# gzip'ed as Debian installs man pages (-n: no name or time stamp, so the same program gives the same
# bytes). Inputs: PROGRAM, OUTPUT (.../silofill.1.gz). Written beside OUTPUT first, then renamed.
get_filename_component(dir "${OUTPUT}" DIRECTORY)
file(MAKE_DIRECTORY "${dir}")
execute_process(COMMAND "${PROGRAM}" man-page OUTPUT_FILE "${OUTPUT}.roff" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "`${PROGRAM} man-page` failed (${rc})")
endif()
execute_process(COMMAND gzip -9 -n -c "${OUTPUT}.roff" OUTPUT_FILE "${OUTPUT}.tmp" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "gzip of the manual page failed (${rc})")
endif()
file(REMOVE "${OUTPUT}.roff")
file(RENAME "${OUTPUT}.tmp" "${OUTPUT}")
