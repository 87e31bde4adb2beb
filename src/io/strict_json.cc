// The strict JSON reader (read_json_file and parse_json_text) and the typed, range-checked reads
// of the strict readers (io/strict_json.h).

#include "dtmpc/io/strict_json.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <utility>

namespace dtmpc {

JsonError::JsonError(std::string file_in, std::string path_in, std::string reason_in)
    : std::runtime_error(file_in + ": " + (path_in.empty() ? "" : path_in + ": ") + reason_in),
      file(std::move(file_in)),
      path(std::move(path_in)),
      reason(std::move(reason_in)) {}

namespace internal {
namespace {

// Levenshtein distance, for "did you mean" suggestions.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

// Invalid UTF-8 (an override or a file name from the command line) is shown as U+FFFD instead of
// making dump() throw while an error message is being built.
std::string json_quoted(std::string_view s) {
  return json(std::string(s)).dump(-1, ' ', false, json::error_handler_t::replace);
}

std::string pointer_child(const std::string& path, std::string_view key) {
  std::string out = path;
  out += '/';
  for (const char ch : key) {
    if (ch == '~') {
      out += "~0";
    } else if (ch == '/') {
      out += "~1";
    } else {
      out += ch;
    }
  }
  return out;
}

std::string pointer_child(const std::string& path, std::size_t index) {
  return path + "/" + std::to_string(index);
}

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == std::floor(v) && std::abs(v) < 1e15) {
    return std::to_string(static_cast<long long>(v));  // "3", not json's "3.0"
  }
  return json(v).dump();
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) {
    if (!out.empty()) out += ", ";
    out += item;
  }
  return out;
}

void fail(const std::string& file, const std::string& path, const std::string& reason) {
  throw JsonError(file, path, reason);
}

Check any_finite() {
  return [](double) { return std::string(); };
}

Check positive() {
  return [](double v) { return v > 0.0 ? std::string() : "must be > 0, got " + format_number(v); };
}

Check non_negative() {
  return
      [](double v) { return v >= 0.0 ? std::string() : "must be >= 0, got " + format_number(v); };
}

Check sigma() {
  return [](double v) {
    return v >= 0.0 ? std::string() : "negative sigma " + format_number(v) + " (must be >= 0)";
  };
}

Check probability() {
  return [](double v) {
    return v >= 0.0 && v <= 1.0 ? std::string()
                                : "must be a probability in [0, 1], got " + format_number(v);
  };
}

Check negative() {
  return [](double v) { return v < 0.0 ? std::string() : "must be < 0, got " + format_number(v); };
}

Check open_interval(double lo, double hi) {
  return [lo, hi](double v) {
    return v > lo && v < hi ? std::string()
                            : "must lie in (" + format_number(lo) + ", " + format_number(hi) +
                                  "), got " + format_number(v);
  };
}

Check at_least(double lo) {
  return [lo](double v) {
    return v >= lo ? std::string()
                   : "must be >= " + format_number(lo) + ", got " + format_number(v);
  };
}

Check closed_interval(double lo, double hi) {
  return [lo, hi](double v) {
    return v >= lo && v <= hi ? std::string()
                              : "must lie in [" + format_number(lo) + ", " + format_number(hi) +
                                    "], got " + format_number(v);
  };
}

Check limited_above(double hi, const char* reason) {
  return [hi, reason](double v) {
    return v <= hi ? std::string()
                   : "must be <= " + format_number(hi) + " (limit: " + reason + "), got " +
                         format_number(v);
  };
}

Check limited_below(double lo, const char* reason) {
  return [lo, reason](double v) {
    return v >= lo ? std::string()
                   : "must be >= " + format_number(lo) + " (limit: " + reason + "), got " +
                         format_number(v);
  };
}

Check both(Check a, Check b) {
  return [a = std::move(a), b = std::move(b)](double v) {
    std::string why = a(v);
    return why.empty() ? b(v) : why;
  };
}

double read_number(const json& j, const std::string& file, const std::string& path,
                   const Check& check) {
  if (!j.is_number()) fail(file, path, std::string("expected a number, got ") + j.type_name());
  const double v = j.get<double>();
  if (!std::isfinite(v)) fail(file, path, "must be finite, got " + format_number(v));
  if (std::string why = check(v); !why.empty()) fail(file, path, why);
  return v;
}

int read_int(const json& j, const std::string& file, const std::string& path, const Check& check) {
  if (j.is_number_float()) {
    fail(file, path, "expected an integer, got number " + j.dump());
  }
  if (!j.is_number_integer()) {
    fail(file, path, std::string("expected an integer, got ") + j.type_name());
  }
  constexpr auto kMin = std::numeric_limits<int>::min();
  constexpr auto kMax = std::numeric_limits<int>::max();
  const bool fits = j.is_number_unsigned()
                        ? j.get<std::uint64_t>() <= std::uint64_t{kMax}
                        : j.get<std::int64_t>() >= kMin && j.get<std::int64_t>() <= kMax;
  if (!fits) fail(file, path, "integer " + j.dump() + " is out of range");
  const int v = j.get<int>();
  if (std::string why = check(v); !why.empty()) fail(file, path, why);
  return v;
}

std::uint64_t read_uint64(const json& j, const std::string& file, const std::string& path) {
  if (j.is_number_float()) {
    fail(file, path, "expected an integer, got number " + j.dump());
  }
  if (!j.is_number_integer()) {
    fail(file, path, std::string("expected an integer, got ") + j.type_name());
  }
  if (!j.is_number_unsigned() && j.get<std::int64_t>() < 0) {
    fail(file, path, "must be >= 0, got " + j.dump());
  }
  return j.get<std::uint64_t>();
}

bool read_bool(const json& j, const std::string& file, const std::string& path) {
  if (!j.is_boolean()) fail(file, path, std::string("expected a boolean, got ") + j.type_name());
  return j.get<bool>();
}

std::string read_string(const json& j, const std::string& file, const std::string& path) {
  if (!j.is_string()) fail(file, path, std::string("expected a string, got ") + j.type_name());
  return j.get<std::string>();
}

std::string read_choice(const json& j, const std::string& file, const std::string& path,
                        const std::vector<std::string>& choices) {
  std::string value = read_string(j, file, path);
  if (std::find(choices.begin(), choices.end(), value) == choices.end()) {
    fail(file, path,
         "unknown value " + json_quoted(value) + " (expected one of: " + join(choices) + ")");
  }
  return value;
}

Eigen::Vector2d read_point(const json& j, const std::string& file, const std::string& path) {
  if (!j.is_array() || j.size() != 2) {
    fail(file, path,
         std::string("expected an [x, y] pair, got ") +
             (j.is_array() ? "an array of " + std::to_string(j.size()) : j.type_name()));
  }
  return {read_number(j[0], file, pointer_child(path, 0), any_finite()),
          read_number(j[1], file, pointer_child(path, 1), any_finite())};
}

std::vector<Eigen::Vector2d> read_points(const json& j, const std::string& file,
                                         const std::string& path, std::size_t min_size) {
  expect_array(j, file, path);
  if (j.size() < min_size) {
    fail(file, path,
         "needs at least " + std::to_string(min_size) + " [x, y] points, got " +
             std::to_string(j.size()));
  }
  std::vector<Eigen::Vector2d> points;
  points.reserve(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) {
    points.push_back(read_point(j[i], file, pointer_child(path, i)));
  }
  return points;
}

void expect_array(const json& j, const std::string& file, const std::string& path) {
  if (!j.is_array()) fail(file, path, std::string("expected an array, got ") + j.type_name());
}

void check_keys(const json& j, const std::string& file, const std::string& path,
                const std::vector<std::string>& accepted) {
  if (!j.is_object()) fail(file, path, std::string("expected an object, got ") + j.type_name());
  for (const auto& [key, value] : j.items()) {
    if (key == kCommentKey) continue;
    if (std::find(accepted.begin(), accepted.end(), key) != accepted.end()) continue;
    std::vector<std::string> sorted = accepted;
    std::sort(sorted.begin(), sorted.end());
    std::string reason = "unknown key " + json_quoted(key);
    std::size_t best = 3;  // suggest only close matches
    std::string suggestion;
    for (const std::string& candidate : sorted) {
      const std::size_t d = edit_distance(key, candidate);
      if (d < best && d < candidate.size()) {
        best = d;
        suggestion = candidate;
      }
    }
    if (!suggestion.empty()) reason += " (did you mean " + json_quoted(suggestion) + "?)";
    reason += "; accepted keys: " + join(sorted);
    fail(file, pointer_child(path, key), reason);
  }
}

ObjectReader::ObjectReader(const json& j, std::string file, std::string path,
                           std::initializer_list<const char*> keys)
    : j_(j), file_(std::move(file)), path_(std::move(path)), keys_(keys.begin(), keys.end()) {
  check_keys(j_, file_, path_, keys_);
}

ObjectReader::ObjectReader(const json& j, std::string file, std::string path,
                           std::vector<std::string> keys)
    : j_(j), file_(std::move(file)), path_(std::move(path)), keys_(std::move(keys)) {
  check_keys(j_, file_, path_, keys_);
}

void ObjectReader::check_declared(std::string_view key) const {
  if (std::find(keys_.begin(), keys_.end(), key) == keys_.end()) {
    throw std::logic_error("ObjectReader: key '" + std::string(key) + "' was not declared");
  }
}

const json* ObjectReader::find(std::string_view key) const {
  check_declared(key);
  const auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

const json& ObjectReader::require(std::string_view key) const {
  const json* value = find(key);
  if (value == nullptr) fail(file_, path_, "missing required key " + json_quoted(key));
  return *value;
}

const json* ObjectReader::find_optional(std::string_view key) const {
  const json* value = find(key);
  return value != nullptr && value->is_null() ? nullptr : value;
}

double ObjectReader::number(std::string_view key, double fallback, const Check& check) const {
  const json* value = find(key);
  return value ? read_number(*value, file_, path(key), check) : fallback;
}

double ObjectReader::required_number(std::string_view key, const Check& check) const {
  return read_number(require(key), file_, path(key), check);
}

std::string ObjectReader::string(std::string_view key, const std::string& fallback) const {
  const json* value = find(key);
  return value ? read_string(*value, file_, path(key)) : fallback;
}

std::string ObjectReader::required_string(std::string_view key) const {
  return read_string(require(key), file_, path(key));
}

bool ObjectReader::boolean(std::string_view key, bool fallback) const {
  const json* value = find(key);
  return value ? read_bool(*value, file_, path(key)) : fallback;
}

}  // namespace internal

namespace {

namespace fs = std::filesystem;
using internal::fail;
using internal::json;
using internal::json_quoted;
using internal::pointer_child;

constexpr int kMaxDepth = 64;

// ---------------------------------------------------------------------------
// Parsing with duplicate-key detection: nlohmann's DOM parser silently keeps
// the last of two equal keys, so the DOM is built here from SAX events.

class StrictDomBuilder final : public nlohmann::json_sax<json> {
 public:
  StrictDomBuilder(const std::string& file, const std::string& text) : file_(file), text_(text) {}

  bool null() override { return add(json(nullptr)); }
  bool boolean(bool v) override { return add(json(v)); }
  bool number_integer(number_integer_t v) override { return add(json(v)); }
  bool number_unsigned(number_unsigned_t v) override { return add(json(v)); }
  bool number_float(number_float_t v, const string_t&) override { return add(json(v)); }
  bool string(string_t& v) override { return add(json(std::move(v))); }
  bool binary(binary_t&) override { return false; }  // not produced by JSON text
  bool start_object(std::size_t) override { return open(json::object()); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_object() override { return close(); }
  bool end_array() override { return close(); }

  bool key(string_t& k) override {
    Frame& top = stack_.back();
    if (top.value->contains(k)) {
      error_ = JsonError(file_, pointer_child(top.path, k), "duplicate key " + json_quoted(k));
      return false;
    }
    top.key = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const json::exception& ex) override {
    if (ex.id == 406) {  // number overflow: the lexer read the whole token
      const std::size_t start = position >= last_token.size() ? position - last_token.size() : 0;
      error_ = JsonError(file_, next_path(),
                         "number " + last_token + " at " + line_column(start) +
                             " overflows a double (numbers must be finite)");
    } else {
      std::string message = ex.what();
      const std::size_t prefix = message.find("] ");
      if (prefix != std::string::npos) message.erase(0, prefix + 2);
      error_ = JsonError(file_, "", message);
    }
    return false;
  }

  json& result() { return root_; }
  const std::optional<JsonError>& error() const { return error_; }

 private:
  struct Frame {
    json* value;
    std::string path;
    std::string key;  // the current key of an object
  };

  // Path of the next value to be added.
  std::string next_path() const {
    if (stack_.empty()) return "";
    const Frame& top = stack_.back();
    return top.value->is_object() ? pointer_child(top.path, top.key)
                                  : pointer_child(top.path, top.value->size());
  }

  json* insert(json v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Frame& top = stack_.back();
    if (top.value->is_object()) return &((*top.value)[top.key] = std::move(v));
    top.value->push_back(std::move(v));
    return &top.value->back();
  }

  bool add(json v) {
    insert(std::move(v));
    return true;
  }

  bool open(json container) {
    std::string path = next_path();
    if (static_cast<int>(stack_.size()) >= kMaxDepth) {
      error_ =
          JsonError(file_, path, "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
      return false;
    }
    json* value = insert(std::move(container));
    stack_.push_back({value, std::move(path), {}});
    return true;
  }

  bool close() {
    stack_.pop_back();
    return true;
  }

  std::string line_column(std::size_t offset) const {
    offset = std::min(offset, text_.size());
    const std::size_t line = 1 + std::count(text_.begin(), text_.begin() + offset, '\n');
    const std::size_t last_newline = text_.rfind('\n', offset == 0 ? 0 : offset - 1);
    const std::size_t column =
        last_newline == std::string::npos || offset == 0 ? offset + 1 : offset - last_newline;
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
  }

  const std::string& file_;
  const std::string& text_;
  json root_;
  std::vector<Frame> stack_;
  std::optional<JsonError> error_;
};

}  // namespace

nlohmann::json read_json_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) fail(path, "", "no such file");
  if (fs::is_directory(status)) fail(path, "", "is a directory, not a file");
  const std::string limit = " (the limit is " + std::to_string(kMaxJsonFileBytes) + " bytes)";
  if (fs::is_regular_file(status)) {
    const std::uintmax_t size = fs::file_size(path, ec);
    if (!ec && size > kMaxJsonFileBytes) {
      fail(path, "", "oversized: " + std::to_string(size) + " bytes" + limit);
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::string text;
  char buffer[1 << 16];
  while (in) {
    in.read(buffer, sizeof buffer);
    text.append(buffer, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxJsonFileBytes) {
      fail(path, "",
           "oversized: more than " + std::to_string(kMaxJsonFileBytes) + " bytes" + limit);
    }
  }
  if (in.bad()) fail(path, "", std::string("read error: ") + std::strerror(errno));
  return parse_json_text(text, path);
}

nlohmann::json parse_json_text(const std::string& text, const std::string& label) {
  if (text.size() > kMaxJsonFileBytes) {
    fail(label, "",
         "oversized: " + std::to_string(text.size()) + " bytes (the limit is " +
             std::to_string(kMaxJsonFileBytes) + " bytes)");
  }
  // JSON text never holds a NUL byte, and nlohmann's lexer takes one for the
  // end of input ("unexpected end of input" at line 1, column 1 for a binary
  // file): name the text (a file or a request body) as not text instead.
  if (const std::size_t nul = text.find('\0'); nul != std::string::npos) {
    const std::size_t line = 1 + std::count(text.begin(), text.begin() + nul, '\n');
    const std::size_t newline = nul == 0 ? std::string::npos : text.rfind('\n', nul - 1);
    const std::size_t column = newline == std::string::npos ? nul + 1 : nul - newline;
    fail(label, "",
         "not a text file: NUL byte at line " + std::to_string(line) + ", column " +
             std::to_string(column) + " (byte " + std::to_string(nul) +
             "); a scenario is UTF-8 JSON text");
  }
  StrictDomBuilder builder(label, text);
  if (!json::sax_parse(text, &builder)) {
    if (builder.error()) throw *builder.error();
    fail(label, "", "invalid JSON");
  }
  return std::move(builder.result());
}

}  // namespace dtmpc
