silofill_add_test(cli_test cli_test.cpp LIBS)
add_dependencies(cli_test silofill)
