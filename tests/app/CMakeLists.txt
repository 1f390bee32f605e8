# tests of app: the scene system (loading, validation, overrides, shipped scenes, generated docs)
silofill_add_test(scene_loader_test scene_loader_test.cpp scene_rules_preset_test.cpp LIBS silofill::app)
silofill_add_test(scene_rules_test scene_rules_test.cpp LIBS silofill::app)
silofill_add_test(scene_overrides_test scene_overrides_test.cpp LIBS silofill::app)
silofill_add_test(scene_files_test scene_files_test.cpp LIBS silofill::app)
silofill_add_test(scene_shipped_test scene_shipped_test.cpp LIBS silofill::app)
silofill_add_test(target_ensemble_test target_ensemble_test.cpp LIBS silofill::app)
target_include_directories(target_ensemble_test PRIVATE ${PROJECT_SOURCE_DIR}/study/src)  # the internal header under test
silofill_add_test(sweep_files_test sweep_files_test.cpp LIBS silofill::app)
target_include_directories(sweep_files_test PRIVATE ${PROJECT_SOURCE_DIR}/study/src)  # sweep_spec.hpp
silofill_add_test(pile_exchange_law_test pile_exchange_law_test.cpp LIBS silofill::app)
target_include_directories(pile_exchange_law_test PRIVATE ${PROJECT_SOURCE_DIR}/study/src)  # the internal header under test
