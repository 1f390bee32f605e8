silofill_add_test(cli_test cli_test.cpp LIBS)
add_dependencies(cli_test silofill)
silofill_add_test(lattice_cli_test lattice_cli_test.cpp LIBS)
add_dependencies(lattice_cli_test silofill)
