add_library(silofill_lattice src/geometry.cpp)
add_library(silofill::lattice ALIAS silofill_lattice)
target_include_directories(silofill_lattice PUBLIC include)
target_link_libraries(silofill_lattice PRIVATE silofill_warnings)
