#pragma once
// A small command-line parser for the dtmpc subcommands: --name VALUE and
// --name=VALUE options, boolean flags, positionals and generated --help text.
// Unknown options, missing values and surplus positionals are usage errors
// (exit code 2 in main).

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dtmpc::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class ArgParser {
 public:
  ArgParser(std::string command, std::string summary);

  ArgParser& flag(const std::string& name, const std::string& help);
  ArgParser& option(const std::string& name, const std::string& metavar, const std::string& help,
                    std::optional<std::string> default_value = std::nullopt);
  /// An option that may be given several times (e.g. --set key=value).
  ArgParser& repeated(const std::string& name, const std::string& metavar, const std::string& help);
  ArgParser& positional(const std::string& name, const std::string& help, bool required);
  /// The last positional, taking every remaining argument (at least one when
  /// `required`); all(name) returns them.
  ArgParser& positionals(const std::string& name, const std::string& help, bool required);

  /// Parses argv[first..argc). Returns false when --help was requested (the
  /// help text has been printed). Throws UsageError on bad input.
  bool parse(int argc, char** argv, int first);

  bool has(const std::string& name) const;
  std::string get(const std::string& name) const;  ///< option or positional value
  std::optional<std::string> maybe(const std::string& name) const;
  std::vector<std::string> all(const std::string& name) const;
  double get_double(const std::string& name) const;
  int get_int(const std::string& name) const;
  std::string help() const;

 private:
  struct Spec {
    std::string name, metavar, help;
    bool is_flag = false;
    bool is_repeated = false;
    std::optional<std::string> default_value;
  };
  struct Positional {
    std::string name, help;
    bool required;
    bool many = false;
  };
  std::string command_, summary_;
  std::vector<Spec> specs_;
  std::vector<Positional> positionals_;
  std::map<std::string, std::vector<std::string>> values_;
  const Spec* find(const std::string& name) const;
};

}  // namespace dtmpc::cli
