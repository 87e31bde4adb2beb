dtmpc_test(route_route_test route_test.cc)
dtmpc_test(route_mpcc_test mpcc_test.cc)
