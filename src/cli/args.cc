#include "args.h"

#include <cmath>
#include <iostream>
#include <sstream>

namespace dtmpc::cli {

ArgParser::ArgParser(std::string command, std::string summary)
    : command_(std::move(command)), summary_(std::move(summary)) {}

ArgParser& ArgParser::flag(const std::string& name, const std::string& help) {
  specs_.push_back({name, "", help, true, false, std::nullopt});
  return *this;
}
ArgParser& ArgParser::option(const std::string& name, const std::string& metavar,
                             const std::string& help, std::optional<std::string> default_value) {
  specs_.push_back({name, metavar, help, false, false, std::move(default_value)});
  return *this;
}
ArgParser& ArgParser::repeated(const std::string& name, const std::string& metavar,
                               const std::string& help) {
  specs_.push_back({name, metavar, help, false, true, std::nullopt});
  return *this;
}
ArgParser& ArgParser::positional(const std::string& name, const std::string& help, bool required) {
  positionals_.push_back({name, help, required});
  return *this;
}
ArgParser& ArgParser::positionals(const std::string& name, const std::string& help, bool required) {
  positionals_.push_back({name, help, required, true});
  return *this;
}

const ArgParser::Spec* ArgParser::find(const std::string& name) const {
  for (const Spec& s : specs_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

bool ArgParser::parse(int argc, char** argv, int first) {
  size_t next_positional = 0;
  for (int i = first; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << help();
      return false;
    }
    if (arg.rfind("--", 0) == 0 && arg.size() > 2) {
      std::string name = arg.substr(2);
      std::optional<std::string> inline_value;
      if (const auto eq = name.find('='); eq != std::string::npos) {
        inline_value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      const Spec* spec = find(name);
      if (!spec)
        throw UsageError("unknown option --" + name + " (see dtmpc " + command_ + " --help)");
      if (spec->is_flag) {
        if (inline_value) throw UsageError("option --" + name + " takes no value");
        values_[name].push_back("1");
        continue;
      }
      std::string value;
      if (inline_value) {
        value = *inline_value;
      } else {
        if (i + 1 >= argc) throw UsageError("option --" + name + " needs a value " + spec->metavar);
        value = argv[++i];
      }
      if (!spec->is_repeated && values_.count(name)) {
        throw UsageError("option --" + name + " given twice");
      }
      values_[name].push_back(value);
      continue;
    }
    if (next_positional >= positionals_.size()) {
      throw UsageError("unexpected argument '" + arg + "' (see dtmpc " + command_ + " --help)");
    }
    values_[positionals_[next_positional].name].push_back(arg);
    if (!positionals_[next_positional].many) ++next_positional;
  }
  for (size_t p = next_positional; p < positionals_.size(); ++p) {
    if (positionals_[p].required && !values_.count(positionals_[p].name))
      throw UsageError("missing argument " + positionals_[p].name);
  }
  return true;
}

bool ArgParser::has(const std::string& name) const { return values_.count(name) > 0; }

std::optional<std::string> ArgParser::maybe(const std::string& name) const {
  if (auto it = values_.find(name); it != values_.end()) return it->second.back();
  if (const Spec* s = find(name); s && s->default_value) return s->default_value;
  return std::nullopt;
}

std::string ArgParser::get(const std::string& name) const {
  if (auto v = maybe(name)) return *v;
  throw UsageError("missing value for " + name);
}

std::vector<std::string> ArgParser::all(const std::string& name) const {
  if (auto it = values_.find(name); it != values_.end()) return it->second;
  return {};
}

double ArgParser::get_double(const std::string& name) const {
  const std::string v = get(name);
  try {
    size_t used = 0;
    const double d = std::stod(v, &used);
    if (used != v.size() || !std::isfinite(d)) throw std::invalid_argument(v);
    return d;
  } catch (const std::exception&) {
    throw UsageError("--" + name + " expects a finite number, got '" + v + "'");
  }
}

int ArgParser::get_int(const std::string& name) const {
  const std::string v = get(name);
  try {
    size_t used = 0;
    const int d = std::stoi(v, &used);
    if (used != v.size()) throw std::invalid_argument(v);
    return d;
  } catch (const std::exception&) {
    throw UsageError("--" + name + " expects an integer, got '" + v + "'");
  }
}

std::string ArgParser::help() const {
  std::ostringstream out;
  out << "usage: dtmpc " << command_;
  if (!specs_.empty()) out << " [options]";
  for (const Positional& p : positionals_)
    out << (p.required ? " " : " [") << p.name << (p.many ? "..." : "") << (p.required ? "" : "]");
  out << "\n\n" << summary_ << "\n";
  if (!positionals_.empty()) {
    out << "\narguments:\n";
    for (const Positional& p : positionals_) out << "  " << p.name << "\n      " << p.help << "\n";
  }
  out << "\noptions:\n";
  for (const Spec& s : specs_) {
    out << "  --" << s.name;
    if (!s.is_flag) out << " " << s.metavar;
    out << "\n      " << s.help;
    if (s.default_value) out << " (default: " << *s.default_value << ")";
    if (s.is_repeated) out << " (repeatable)";
    out << "\n";
  }
  out << "  --help\n      show this help and exit\n";
  return out.str();
}

}  // namespace dtmpc::cli
