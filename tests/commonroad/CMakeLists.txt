# CommonRoad import, judges and solution file, on the real samples in
# scenarios/commonroad/ (from CommonRoad/commonroad-io, BSD-3) and on small
# documents written in the tests.
dtmpc_test(commonroad_test document_test.cc import_test.cc judge_test.cc solution_test.cc)
target_compile_definitions(commonroad_test
                           PRIVATE DTMPC_COMMONROAD_DIR="${PROJECT_SOURCE_DIR}/scenarios/commonroad")
