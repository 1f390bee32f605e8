# One warning policy for every target of the project.
add_library(silofill_warnings INTERFACE)
target_compile_options(silofill_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion-null
                                                   $<$<BOOL:${SILOFILL_WERROR}>:-Werror>)
