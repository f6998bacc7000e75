# Golden tests: an independent numpy ray caster written from docs/rendering-contract.md (the
# oracle) checks itself against analytic answers, then judges sw-render --renderer raycast.
# They need /usr/bin/python3 with numpy (Debian python3-numpy) and, for the agreement test,
# the sample volumes of libvolpack1-dev and mricron-data (missing volumes fail the test).

add_test(NAME contract_raycast_selftest
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/selftest_contract_raycast.py)
set_tests_properties(contract_raycast_selftest PROPERTIES LABELS golden TIMEOUT 300)

add_test(NAME contract_agreement
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_agreement.py
                 --sw-render $<TARGET_FILE:sw-render>
                 --work-dir ${CMAKE_CURRENT_BINARY_DIR}/agreement)
set_tests_properties(contract_agreement PROPERTIES LABELS golden TIMEOUT 900)
