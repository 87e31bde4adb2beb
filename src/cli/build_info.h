#pragma once
// What `dtmpc version`, `bench --json` and `compare --json` report about the
// build: the planner library's build_info() and the transport libraries the
// program links (Cyclone DDS).

#include <string>

namespace dtmpc::cli {

std::string program_build_info();

}  // namespace dtmpc::cli
