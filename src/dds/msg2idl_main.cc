// dtmpc_msg2idl — the build step that turns ROS 2 .msg files into DDS IDL for idlc
// (include/dtmpc/dds/msg_idl.h).
//
//   dtmpc_msg2idl OUT_DIR FILE.msg...
//
// Each FILE must end in <package>/msg/<Name>.msg; it becomes OUT_DIR/<package>/msg/<Name>.idl
//. Every message
// type a file uses must be among the FILEs. Exit status 0 on success, 1 with a message naming the
// file and line otherwise.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "dtmpc/dds/msg_idl.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: dtmpc_msg2idl OUT_DIR FILE.msg...\n";
    return 1;
  }
  const fs::path out_dir = argv[1];
  try {
    std::vector<dtmpc::dds::MsgSpec> specs;
    std::set<std::string> known;
    for (int i = 2; i < argc; ++i) {
      const fs::path file = argv[i];
      const fs::path msg_dir = file.parent_path();
      if (file.extension() != ".msg" || msg_dir.filename() != "msg") {
        std::cerr << "dtmpc_msg2idl: " << file << " is not <package>/msg/<Name>.msg\n";
        return 1;
      }
      std::ifstream in(file);
      if (!in) {
        std::cerr << "dtmpc_msg2idl: cannot read " << file << "\n";
        return 1;
      }
      std::ostringstream text;
      text << in.rdbuf();
      specs.push_back(dtmpc::dds::parse_msg(msg_dir.parent_path().filename().string(),
                                            file.stem().string(), text.str()));
      known.insert(specs.back().package + "/" + specs.back().name);
    }
    for (const auto& spec : specs) {
      for (const auto& f : spec.fields) {
        if (f.type.find('/') != std::string::npos && known.count(f.type) == 0) {
          std::cerr << "dtmpc_msg2idl: " << spec.package << "/msg/" << spec.name << ".msg: field '"
                    << f.name << "' uses " << f.type << ", which is not among the inputs\n";
          return 1;
        }
      }
    }
    for (const auto& spec : specs) {
      const fs::path target = out_dir / spec.package / "msg" / (spec.name + ".idl");
      const std::string idl = dtmpc::dds::msg_to_idl(spec);
      fs::create_directories(target.parent_path());
      const fs::path tmp = target.string() + ".tmp";
      {
        std::ofstream out(tmp);
        out << idl;
        if (!out) {
          std::cerr << "dtmpc_msg2idl: cannot write " << tmp << "\n";
          return 1;
        }
      }
      fs::rename(tmp, target);
    }
  } catch (const std::exception& e) {
    std::cerr << "dtmpc_msg2idl: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
