silofill_add_test(geometry_test geometry_test.cpp LIBS silofill::lattice)
