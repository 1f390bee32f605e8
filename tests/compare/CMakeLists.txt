silofill_add_test(linear_fit_test linear_fit_test.cpp LIBS silofill::compare)
silofill_add_test(atomic_file_test atomic_file_test.cpp LIBS silofill::compare)
silofill_add_test(plot_profiles_test plot_profiles_test.cpp LIBS silofill::compare)
