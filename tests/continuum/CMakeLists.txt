silofill_add_test(log_equation_test log_equation_test.cpp LIBS silofill::continuum)
silofill_add_test(mixture_test mixture_test.cpp LIBS silofill::continuum)
silofill_add_test(rt_branch_ode_test rt_branch_ode_test.cpp LIBS silofill::continuum)
