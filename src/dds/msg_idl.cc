#include "dtmpc/dds/msg_idl.h"

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <sstream>

namespace dtmpc::dds {
namespace {

/// .msg primitive -> IDL type (rosidl's mapping: byte is octet, char is uint8).
const std::map<std::string, std::string>& primitives() {
  static const std::map<std::string, std::string> m = {
      {"bool", "boolean"},   {"byte", "octet"},    {"char", "uint8"},     {"float32", "float"},
      {"float64", "double"}, {"int8", "int8"},     {"uint8", "uint8"},    {"int16", "int16"},
      {"uint16", "uint16"},  {"int32", "int32"},   {"uint32", "uint32"},  {"int64", "int64"},
      {"uint64", "uint64"},  {"string", "string"}, {"wstring", "wstring"}};
  return m;
}

/// IDL keywords (compared case-insensitively, as IDL does): a field with such a name gets a
/// trailing underscore, as rosidl_generator_dds_idl does. Names do not travel, so this is safe.
bool is_idl_keyword(std::string name) {
  static const std::set<std::string> kw = {
      "abstract",    "any",       "alias",     "attribute",  "bitfield",   "bitmask",   "bitset",
      "boolean",     "case",      "char",      "component",  "connector",  "const",     "consumes",
      "context",     "custom",    "default",   "double",     "emits",      "enum",      "eventtype",
      "exception",   "factory",   "false",     "finder",     "fixed",      "float",     "getraises",
      "getter",      "home",      "import",    "in",         "inout",      "interface", "local",
      "long",        "manages",   "map",       "mirrorport", "module",     "multiple",  "native",
      "object",      "octet",     "oneway",    "out",        "primarykey", "private",   "port",
      "porttype",    "provides",  "public",    "publishes",  "raises",     "readonly",  "setraises",
      "sequence",    "short",     "string",    "struct",     "supports",   "switch",    "true",
      "truncatable", "typedef",   "typeid",    "typename",   "typeprefix", "unsigned",  "union",
      "uses",        "valuebase", "valuetype", "void",       "wchar",      "wstring",   "int8",
      "uint8",       "int16",     "int32",     "int64",      "uint16",     "uint32",    "uint64"};
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return kw.count(name) > 0;
}

bool valid_identifier(const std::string& s, bool upper) {
  if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return false;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (!(std::isalnum(u) || c == '_')) return false;
    if (!upper && std::isupper(u)) return false;
  }
  return s.find("__") == std::string::npos && s.back() != '_';
}

bool valid_type_name(const std::string& s) {
  return !s.empty() && std::isupper(static_cast<unsigned char>(s[0])) &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isalnum(c); });
}

int parse_size(const std::string& text, const std::string& what, const auto& fail) {
  if (text.empty() ||
      !std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); })) {
    fail(what + " '" + text + "' is not a positive integer");
  }
  const long v = std::stol(text);
  if (v <= 0 || v > 1'000'000'000) fail(what + " '" + text + "' is out of range");
  return static_cast<int>(v);
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

/// The IDL spelling of a field's element type (without array decoration).
std::string idl_element_type(const MsgField& f) {
  if (const auto it = primitives().find(f.type); it != primitives().end()) {
    if (f.string_bound > 0) return it->second + "<" + std::to_string(f.string_bound) + ">";
    return it->second;
  }
  const size_t slash = f.type.find('/');
  return dds_type_name(f.type.substr(0, slash), f.type.substr(slash + 1));
}

std::string guard(const MsgSpec& spec) {
  std::string g = spec.package + "__MSG__" + spec.name + "_IDL";
  std::transform(g.begin(), g.end(), g.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return g;
}

}  // namespace

std::string dds_type_name(const std::string& package, const std::string& name) {
  return package + "::msg::dds_::" + name + "_";
}

MsgSpec parse_msg(const std::string& package, const std::string& name, const std::string& text) {
  MsgSpec spec{package, name, {}, {}};
  const std::string file = package + "/msg/" + name + ".msg";
  int line_no = 0;
  auto fail = [&](const std::string& reason) {
    throw MsgParseError(file + ":" + std::to_string(line_no) + ": " + reason);
  };
  if (!valid_identifier(package, false)) fail("package name '" + package + "' is not valid");
  if (!valid_type_name(name)) fail("message name '" + name + "' must be CamelCase alphanumeric");
  std::set<std::string> names;
  std::istringstream in(text);
  std::string raw;
  while (std::getline(in, raw)) {
    ++line_no;
    // A string constant's value may contain '#': cut comments only outside quotes.
    std::string line;
    char quote = 0;
    for (char c : raw) {
      if (quote) {
        if (c == quote) quote = 0;
      } else if (c == '"' || c == '\'') {
        quote = c;
      } else if (c == '#') {
        break;
      }
      line += c;
    }
    line = trim(line);
    if (line.empty()) continue;
    const size_t sp = line.find_first_of(" \t");
    if (sp == std::string::npos) fail("expected 'TYPE NAME', got '" + line + "'");
    std::string type = line.substr(0, sp);
    std::string rest = trim(line.substr(sp));

    MsgField f;
    // Array suffix.
    if (const size_t br = type.find('['); br != std::string::npos) {
      if (type.back() != ']') fail("malformed array type '" + type + "'");
      const std::string inner = type.substr(br + 1, type.size() - br - 2);
      type = type.substr(0, br);
      if (inner.empty()) {
        f.array = MsgField::Array::kUnbounded;
      } else if (inner.rfind("<=", 0) == 0) {
        f.array = MsgField::Array::kBounded;
        f.array_size = parse_size(inner.substr(2), "array bound", fail);
      } else {
        f.array = MsgField::Array::kFixed;
        f.array_size = parse_size(inner, "array size", fail);
      }
    }
    // Bounded string.
    if (const size_t le = type.find("<="); le != std::string::npos) {
      const std::string base = type.substr(0, le);
      if (base != "string" && base != "wstring")
        fail("only strings can be bounded, got '" + type + "'");
      f.string_bound = parse_size(type.substr(le + 2), "string bound", fail);
      type = base;
    }
    const bool primitive = primitives().count(type) > 0;
    if (!primitive) {
      std::string pkg = package, msg = type;
      if (const size_t slash = type.find('/'); slash != std::string::npos) {
        pkg = type.substr(0, slash);
        msg = type.substr(slash + 1);
        if (msg.rfind("msg/", 0) == 0) msg = msg.substr(4);
      }
      if (!valid_identifier(pkg, false) || !valid_type_name(msg)) {
        fail("unknown type '" + type + "' (a primitive, Name or pkg/Name)");
      }
      type = pkg + "/" + msg;
    }
    f.type = type;

    // Constant: NAME=VALUE.
    if (const size_t eq = rest.find('='); eq != std::string::npos) {
      const std::string cname = trim(rest.substr(0, eq));
      const std::string value = trim(rest.substr(eq + 1));
      if (!primitive || f.array != MsgField::Array::kNone) {
        fail("constant '" + cname + "' must have a primitive, non-array type");
      }
      if (!valid_identifier(cname, true) ||
          std::any_of(cname.begin(), cname.end(),
                      [](unsigned char c) { return std::islower(c); })) {
        fail("constant name '" + cname + "' must be UPPER_CASE");
      }
      if (value.empty()) fail("constant '" + cname + "' has no value");
      if (!names.insert(cname).second) fail("'" + cname + "' is defined twice");
      spec.constants.push_back({type, cname, value});
      continue;
    }
    const size_t sp2 = rest.find_first_of(" \t");
    f.name = rest.substr(0, sp2);  // anything after the name is a default value
    if (!valid_identifier(f.name, false)) {
      fail("field name '" + f.name + "' must be lower_case (letters, digits, single underscores)");
    }
    if (!names.insert(f.name).second) fail("'" + f.name + "' is defined twice");
    spec.fields.push_back(f);
  }
  return spec;
}

std::string msg_to_idl(const MsgSpec& spec) {
  std::ostringstream out;
  const std::string g = guard(spec);
  out << "// Generated by dtmpc_msg2idl from " << spec.package << "/msg/" << spec.name
      << ".msg; do not edit.\n"
      << "#ifndef " << g << "\n#define " << g << "\n\n";
  std::set<std::string> includes;
  for (const MsgField& f : spec.fields) {
    if (primitives().count(f.type) > 0) continue;
    const size_t slash = f.type.find('/');
    includes.insert(f.type.substr(0, slash) + "/msg/" + f.type.substr(slash + 1) + ".idl");
  }
  for (const std::string& inc : includes) out << "#include \"" << inc << "\"\n";
  if (!includes.empty()) out << "\n";
  out << "module " << spec.package << " {\n  module msg {\n    module dds_ {\n";
  if (!spec.constants.empty()) {
    out << "      module " << spec.name << "_Constants {\n";
    for (const MsgConstant& c : spec.constants) {
      std::string value = c.value;
      if (c.type == "bool") {
        const bool truth = value == "True" || value == "true" || value == "1";
        value = truth ? "TRUE" : "FALSE";
      } else if ((c.type == "string" || c.type == "wstring") && value.front() == '\'') {
        value = "\"" + value.substr(1, value.size() - 2) + "\"";
      }
      out << "        const " << primitives().at(c.type) << " " << c.name << " = " << value
          << ";\n";
    }
    out << "      };\n";
  }
  out << "      struct " << spec.name << "_ {\n";
  if (spec.fields.empty()) {
    // rosidl's placeholder for an empty message: IDL structs need a member.
    out << "        uint8 structure_needs_at_least_one_member;\n";
  }
  for (const MsgField& f : spec.fields) {
    const std::string element = idl_element_type(f);
    const std::string name = is_idl_keyword(f.name) ? f.name + "_" : f.name;
    out << "        ";
    switch (f.array) {
      case MsgField::Array::kNone:
        out << element << " " << name;
        break;
      case MsgField::Array::kUnbounded:
        out << "sequence<" << element << "> " << name;
        break;
      case MsgField::Array::kBounded:
        out << "sequence<" << element << ", " << f.array_size << "> " << name;
        break;
      case MsgField::Array::kFixed:
        out << element << " " << name << "[" << f.array_size << "]";
        break;
    }
    out << ";\n";
  }
  out << "      };\n    };\n  };\n};\n\n#endif  // " << g << "\n";
  return out.str();
}

}  // namespace dtmpc::dds
