#pragma once
// A small scanner of C++ header text, enough to tie a doc comment to the
// declaration it documents (equation_map.cc): the enclosing class scopes of
// every line (a brace scan that skips comments, string and character
// literals) and the kind and name of the declaration starting at a line
// (functions, operators, types, enumerators, aliases, variables with several
// declarators; attributes and template headers skipped). It is not a C++
// parser: declarations that carry doc comments are assumed to hold no string
// literals, and a declaration head is read over at most 12 lines.

#include <string>
#include <string_view>
#include <vector>

#include "dtmpc/results/equation_map.h"

namespace dtmpc::results {

/// `s` without leading and trailing white space.
std::string trim(std::string_view s);
bool starts_with(std::string_view s, std::string_view prefix);
/// The lines of `text` (no '\n', a trailing '\r' removed).
std::vector<std::string> split_lines(std::string_view text);

/// The enclosing class scopes at the start of every line, found by a brace
/// scan that skips comments and literals.
struct LineScope {
  std::string qualifier;  ///< "Outer::Inner" (classes only, no namespaces)
  bool in_enum = false;   ///< innermost scope is an enum body
};

/// One LineScope per line of `lines`.
std::vector<LineScope> scan_scopes(const std::vector<std::string>& lines);

/// Code of a line without its // comment (string literals are not expected in
/// declarations that carry doc comments).
std::string code_part(const std::string& line);

struct Declaration {
  EquationRef::Kind kind = EquationRef::Kind::kVariable;
  std::string name;
  int line = 0;  ///< 0-based index of the line the declaration's head is on
};

/// Parses a declaration from code `text` (comments removed, no template
/// header). Returns false when no name can be found.
bool parse_declaration(const std::string& text, bool in_enum, Declaration* d);

/// Parses the declaration starting at line `first` (skipping blank and
/// comment-only lines and a template header).
bool declaration_at(const std::vector<std::string>& lines, const std::vector<LineScope>& scopes,
                    size_t first, Declaration* d);

/// `name` qualified by `scope` ("Outer::Inner"); several declarators
/// ("a, b") are qualified each.
std::string qualify(const std::string& scope, const std::string& name);

}  // namespace dtmpc::results
