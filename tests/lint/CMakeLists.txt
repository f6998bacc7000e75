# Source rules checked by scripts rather than by the compiler.
# function_lengths: no function in src/ or tools/ runs over 80 lines unless the line above its signature
# says why (a `// Long: <reason>` line in the comment above its signature), so long functions stay split along their stages.
add_test(NAME function_lengths
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/lint/function_lengths.py --check
                 ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tools)
set_tests_properties(function_lengths PROPERTIES LABELS lint)
