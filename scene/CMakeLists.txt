# The scene format (issue 19 item 2): the schema, the loader and its --set overrides, the lattice's own
# checks, the generated reference (docs/scenes.md) and the built-in default scene. Below the study layer
# and app/; above compare (its bounded file reads), lattice and continuum (the parameters a scene fills).
file(READ "${PROJECT_SOURCE_DIR}/data/scenes/default.toml" SILOFILL_DEFAULT_SCENE_TEXT)
configure_file(src/default_scene.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/data/scenes/default.toml")

add_library(silofill_scene STATIC
  "${CMAKE_CURRENT_BINARY_DIR}/default_scene.cpp"
  src/schema.cpp
  src/key_use.cpp
  src/loader.cpp
  src/overrides.cpp
  src/reference.cpp
  src/diagnostic.cpp
  src/lattice_checks.cpp
  src/shipped.cpp
)
add_library(silofill::scene ALIAS silofill_scene)
target_include_directories(silofill_scene PUBLIC include PRIVATE src)
target_link_libraries(silofill_scene
  PUBLIC silofill::compare silofill::lattice silofill::continuum tomlplusplus::tomlplusplus
  PRIVATE silofill_warnings fmt::fmt)
