add_library(silofill_lattice
  src/geometry.cpp
  src/grid.cpp
  src/variants.cpp
  src/collision_table.cpp
  src/rules.cpp
  src/silo.cpp
  src/erosion.cpp
  src/silo_step.cpp
  src/injection.cpp
  src/support.cpp
  src/connectivity.cpp
  src/streaming.cpp
  src/observables.cpp
  src/snapshot.cpp
  src/ensemble.cpp
  src/member_io.cpp
  src/species_profiles.cpp
)
add_library(silofill::lattice ALIAS silofill_lattice)
target_include_directories(silofill_lattice PUBLIC include)
target_include_directories(silofill_lattice SYSTEM PUBLIC ${RANDOM123_INCLUDE_DIR})
target_link_libraries(silofill_lattice PRIVATE silofill_warnings)
