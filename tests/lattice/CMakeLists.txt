silofill_add_test(geometry_test geometry_test.cpp LIBS silofill::lattice)
silofill_add_test(collision_table_test collision_table_test.cpp LIBS silofill::lattice)
silofill_add_test(node_rules_test node_rules_test.cpp LIBS silofill::lattice)
silofill_add_test(silo_test silo_test.cpp LIBS silofill::lattice)
