#pragma once
// Strict JSON input, shared by every reader of dtmpc's JSON files (scenarios,
// run configurations, campaign specs, bench results):
//   - read_json_file() / parse_json_text(): parsing with a size limit,
//     duplicate-key, number-overflow and nesting-depth checks;
//   - the building blocks of the strict readers (namespace internal): JSON
//     pointers, typed and range-checked reads, and objects with a fixed key
//     set.
// Every failure throws JsonError naming the file (or label), the JSON pointer
// of the offending value and the reason.

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace dtmpc {

/// A JSON document (a scenario, configuration, campaign spec, ...) that
/// cannot be used. what() is "<file>: <path>: <reason>" ("<file>: <reason>"
/// when the path is empty).
struct JsonError : std::runtime_error {
  JsonError(std::string file, std::string path, std::string reason);

  std::string file;    ///< the file (or label) the document came from
  std::string path;    ///< JSON pointer of the offending value, "" for the whole document
  std::string reason;  ///< what is wrong, e.g. "expected a number, got string"
};

/// Largest file read_json_file() accepts [bytes] (4 MiB).
inline constexpr std::uintmax_t kMaxJsonFileBytes = 4u << 20;

/// Reads and parses a JSON file. Throws JsonError for a missing or
/// unreadable file, one larger than kMaxJsonFileBytes ("oversized"), a syntax
/// error (with line and column), a number that overflows a double (1e400,
/// with line and column), a key that appears twice in one object, and nesting
/// deeper than 64 levels.
nlohmann::json read_json_file(const std::string& path);

/// Parses JSON text with the checks of read_json_file() (size limit, syntax
/// error with line and column, overflowing numbers, duplicate keys, nesting
/// depth); `label` names the text in errors (e.g. "request body").
nlohmann::json parse_json_text(const std::string& text, const std::string& label);

}  // namespace dtmpc

namespace dtmpc::internal {

using nlohmann::json;

/// Key that documents a JSON object; allowed in every object and ignored.
inline constexpr std::string_view kCommentKey = "$comment";

/// JSON pointer of a member or element of the value at `path` (RFC 6901
/// escaping: '~' -> "~0", '/' -> "~1").
std::string pointer_child(const std::string& path, std::string_view key);
std::string pointer_child(const std::string& path, std::size_t index);

/// Shortest text that reads back as `v` ("0.1", "-3", "inf").
std::string format_number(double v);
/// "a, b, c".
std::string join(const std::vector<std::string>& items);
/// `s` as a JSON string literal, for messages: "\"key\"".
std::string json_quoted(std::string_view s);

[[noreturn]] void fail(const std::string& file, const std::string& path, const std::string& reason);

/// A range check: "" when `v` is acceptable, else the reason.
using Check = std::function<std::string(double)>;
Check any_finite();
Check positive();
Check non_negative();
Check sigma();        ///< >= 0, reported as "negative sigma"
Check probability();  ///< [0, 1]
Check negative();     ///< < 0
Check open_interval(double lo, double hi);
Check at_least(double lo);
Check closed_interval(double lo, double hi);
/// v <= hi ("must be <= hi (limit: <reason>), got v"): a limit of
/// dtmpc/scenario/limits.h, not a range of validity.
Check limited_above(double hi, const char* reason);
/// v >= lo, as limited_above.
Check limited_below(double lo, const char* reason);
/// a, then b: the first reason wins.
Check both(Check a, Check b);

/// Typed reads of the value `j` at `path`; they throw on a wrong type, a
/// non-finite number or a failed check.
double read_number(const json& j, const std::string& file, const std::string& path,
                   const Check& check);
int read_int(const json& j, const std::string& file, const std::string& path, const Check& check);
std::uint64_t read_uint64(const json& j, const std::string& file, const std::string& path);
bool read_bool(const json& j, const std::string& file, const std::string& path);
std::string read_string(const json& j, const std::string& file, const std::string& path);
/// One of `choices`; the error lists them.
std::string read_choice(const json& j, const std::string& file, const std::string& path,
                        const std::vector<std::string>& choices);
/// An [x, y] pair of finite numbers [m].
Eigen::Vector2d read_point(const json& j, const std::string& file, const std::string& path);
/// An array of at least `min_size` points.
std::vector<Eigen::Vector2d> read_points(const json& j, const std::string& file,
                                         const std::string& path, std::size_t min_size);
/// Throws unless `j` is an array.
void expect_array(const json& j, const std::string& file, const std::string& path);

/// Throws unless `j` is an object whose keys are all in `accepted` (or
/// "$comment"); the error names the first unknown key, suggests the closest
/// accepted key and lists them all ("accepted keys: a, b").
void check_keys(const json& j, const std::string& file, const std::string& path,
                const std::vector<std::string>& accepted);

/// An object with a fixed key set, checked on construction.
class ObjectReader {
 public:
  ObjectReader(const json& j, std::string file, std::string path,
               std::initializer_list<const char*> keys);
  ObjectReader(const json& j, std::string file, std::string path, std::vector<std::string> keys);

  /// The member `key` (which must be one of the declared keys), nullptr if
  /// absent.
  const json* find(std::string_view key) const;
  /// The member `key`; throws "missing required key" if absent.
  const json& require(std::string_view key) const;
  /// find(), with null counting as absent (optional values).
  const json* find_optional(std::string_view key) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string path(std::string_view key) const { return pointer_child(path_, key); }

  double number(std::string_view key, double fallback, const Check& check) const;
  double required_number(std::string_view key, const Check& check) const;
  std::string string(std::string_view key, const std::string& fallback) const;
  std::string required_string(std::string_view key) const;
  bool boolean(std::string_view key, bool fallback) const;

 private:
  void check_declared(std::string_view key) const;

  const json& j_;
  std::string file_;
  std::string path_;
  std::vector<std::string> keys_;
};

}  // namespace dtmpc::internal
