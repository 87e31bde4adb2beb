# CommonRoad import, judges and solution file, on the real samples in
# scenarios/commonroad/ (from CommonRoad/commonroad-io, BSD-3) and on small
# documents written in the tests.
dtmpc_test(commonroad_test document_test.cc format_test.cc import_test.cc judge_test.cc
           judge_rules_test.cc solution_test.cc)
target_compile_definitions(commonroad_test
                           PRIVATE DTMPC_COMMONROAD_DIR="${PROJECT_SOURCE_DIR}/scenarios/commonroad"
                                   DTMPC_COMMONROAD_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

# dtmpc run FILE.xml --commonroad-solution (KS and ST): the file validates with
# xmllint against CommonRoad's schema and commonroad_solution_strict.xsd (the
# part of the format dtmpc writes), and that schema refuses broken solutions.
add_test(NAME commonroad_solution_schema_test
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/solution_schema_test.sh $<TARGET_FILE:dtmpc>)
set_tests_properties(commonroad_solution_schema_test PROPERTIES TIMEOUT 300)
