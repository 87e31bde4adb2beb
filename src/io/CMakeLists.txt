# io: atomic file writes and strict JSON input (every reader of dtmpc's JSON files).
dtmpc_area_library(io atomic_file.cc strict_json.cc)
target_link_libraries(dtmpc_io PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
