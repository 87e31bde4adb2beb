dtmpc_test(uncertainty_braking_test braking_test.cc)
dtmpc_test(uncertainty_quantile_test quantile_test.cc)
dtmpc_test(uncertainty_projection_test projection_test.cc)

# Self-test of the shared test helper (header-only, tests/test_util). It is
# registered here because tests/CMakeLists.txt only adds the model areas.
dtmpc_test(test_util_finite_difference_test ../test_util/finite_difference_test.cc)
