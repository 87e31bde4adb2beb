#include "dtmpc/dds/type_hash.h"

#include <cstdio>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

#include <openssl/evp.h>

namespace dtmpc::dds {
namespace {

/// type_description_interfaces/msg/FieldType: the ids of the element types. char is rosidl's
/// uint8 (rosidl_adapter maps the .msg char to the IDL uint8 before the hash is taken).
int element_type_id(const MsgField& f) {
  static const std::map<std::string, int> ids = {
      {"int8", 2},     {"uint8", 3},  {"char", 3},  {"int16", 4},   {"uint16", 5},
      {"int32", 6},    {"uint32", 7}, {"int64", 8}, {"uint64", 9},  {"float32", 10},
      {"float64", 11}, {"bool", 15},  {"byte", 16}, {"string", 17}, {"wstring", 18}};
  if (f.type == "string" && f.string_bound > 0) return 21;   // FIELD_TYPE_BOUNDED_STRING
  if (f.type == "wstring" && f.string_bound > 0) return 22;  // FIELD_TYPE_BOUNDED_WSTRING
  const auto it = ids.find(f.type);
  return it == ids.end() ? 1 : it->second;  // 1: FIELD_TYPE_NESTED_TYPE
}

int type_id(const MsgField& f) {
  const int id = element_type_id(f);
  switch (f.array) {
    case MsgField::Array::kNone:
      return id;
    case MsgField::Array::kFixed:
      return id + 48;  // *_ARRAY
    case MsgField::Array::kBounded:
      return id + 96;  // *_BOUNDED_SEQUENCE
    case MsgField::Array::kUnbounded:
      return id + 144;  // *_UNBOUNDED_SEQUENCE
  }
  return id;
}

bool is_message(const MsgField& f) { return f.type.find('/') != std::string::npos; }

/// "pkg/Name" -> "pkg/msg/Name".
std::string ros_type_name(const std::string& type) {
  const size_t slash = type.find('/');
  return type.substr(0, slash) + "/msg/" + type.substr(slash + 1);
}

/// A JSON string literal as json.dumps(ensure_ascii=True) writes it.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

const MsgSpec& spec_of(const std::string& type, const MsgSpecs& specs) {
  const auto it = specs.find(type);
  if (it == specs.end()) {
    throw std::invalid_argument("type hash: no definition of " + type + " among the .msg files");
  }
  return it->second;
}

/// D(T) of the header comment.
std::string individual_description(const MsgSpec& spec) {
  std::vector<MsgField> fields = spec.fields;
  if (fields.empty()) {
    MsgField placeholder;
    placeholder.type = "uint8";
    placeholder.name = "structure_needs_at_least_one_member";
    fields.push_back(placeholder);
  }
  std::string out =
      "{\"type_name\": " + quoted(spec.package + "/msg/" + spec.name) + ", \"fields\": [";
  for (size_t i = 0; i < fields.size(); ++i) {
    const MsgField& f = fields[i];
    const bool bounded = f.array == MsgField::Array::kFixed || f.array == MsgField::Array::kBounded;
    out += (i > 0 ? ", " : "") + std::string("{\"name\": ") + quoted(f.name) +
           ", \"type\": {\"type_id\": " + std::to_string(type_id(f)) +
           ", \"capacity\": " + std::to_string(bounded ? f.array_size : 0) +
           ", \"string_capacity\": " + std::to_string(f.string_bound) +
           ", \"nested_type_name\": " + quoted(is_message(f) ? ros_type_name(f.type) : "") + "}}";
  }
  return out + "]}";
}

}  // namespace

std::string type_description_json(const std::string& type, const MsgSpecs& specs) {
  const MsgSpec& top = spec_of(type, specs);
  // Every message type reachable from `type`, by its "pkg/msg/Name" (the order of the list).
  std::map<std::string, const MsgSpec*> referenced;
  std::vector<const MsgSpec*> queue = {&top};
  while (!queue.empty()) {
    const MsgSpec* s = queue.back();
    queue.pop_back();
    for (const MsgField& f : s->fields) {
      if (!is_message(f)) continue;
      const MsgSpec& nested = spec_of(f.type, specs);
      if (referenced.emplace(ros_type_name(f.type), &nested).second) queue.push_back(&nested);
    }
  }
  std::string out = "{\"type_description\": " + individual_description(top) +
                    ", \"referenced_type_descriptions\": [";
  bool first = true;
  for (const auto& [name, spec] : referenced) {
    out += (first ? "" : ", ") + individual_description(*spec);
    first = false;
  }
  return out + "]}";
}

std::string rihs01_type_hash(const std::string& type, const MsgSpecs& specs) {
  const std::string json = type_description_json(type, specs);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  if (EVP_Digest(json.data(), json.size(), digest, &size, EVP_sha256(), nullptr) != 1 ||
      size != 32) {
    throw std::runtime_error("type hash: SHA-256 of " + type + " failed (OpenSSL EVP_Digest)");
  }
  std::string out = "RIHS01_";
  for (unsigned int i = 0; i < size; ++i) {
    char buf[3];
    std::snprintf(buf, sizeof buf, "%02x", digest[i]);
    out += buf;
  }
  return out;
}

}  // namespace dtmpc::dds
