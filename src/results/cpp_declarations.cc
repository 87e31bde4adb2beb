// The C++ declaration scanner of the equation map (cpp_declarations.h).

#include "cpp_declarations.h"

#include <algorithm>
#include <cctype>
#include <regex>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace dtmpc::results {
namespace {

bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

/// Removes template argument lists <...> (and their content) from `s`.
std::string strip_angles(const std::string& s) {
  std::string out;
  int depth = 0;
  for (char c : s) {
    if (c == '<') {
      ++depth;
    } else if (c == '>' && depth > 0) {
      --depth;
    } else if (depth == 0) {
      out += c;
    }
  }
  return out;
}

/// Splits `s` at top-level commas (outside (), <>, [], {}).
std::vector<std::string> split_top_level(const std::string& s) {
  std::vector<std::string> parts;
  std::string cur;
  int depth = 0;
  for (char c : s) {
    if (c == '(' || c == '<' || c == '[' || c == '{') ++depth;
    if (c == ')' || c == '>' || c == ']' || c == '}') depth = std::max(0, depth - 1);
    if (c == ',' && depth == 0) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

/// The last identifier in `s` (empty if none).
std::string last_identifier(const std::string& s) {
  size_t e = s.size();
  while (e > 0 && !is_ident_char(s[e - 1])) --e;
  size_t b = e;
  while (b > 0 && is_ident_char(s[b - 1])) --b;
  if (b == e || std::isdigit(static_cast<unsigned char>(s[b]))) return {};
  return s.substr(b, e - b);
}

/// Index of the first `c` outside (), <> and [] in `s`, or npos.
size_t find_top_level(const std::string& s, char c) {
  int paren = 0, angle = 0, bracket = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const char ch = s[i];
    if (paren == 0 && angle == 0 && bracket == 0 && ch == c) return i;
    if (ch == '(') ++paren;
    if (ch == ')') paren = std::max(0, paren - 1);
    if (ch == '[') ++bracket;
    if (ch == ']') bracket = std::max(0, bracket - 1);
    if (ch == '<') ++angle;
    if (ch == '>' && angle > 0) --angle;
  }
  return std::string::npos;
}

}  // namespace

std::string trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

std::vector<std::string> split_lines(std::string_view text) {
  std::vector<std::string> lines;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) {
      if (start < text.size()) lines.emplace_back(text.substr(start));
      break;
    }
    std::string line(text.substr(start, nl - start));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
    start = nl + 1;
  }
  return lines;
}

std::vector<LineScope> scan_scopes(const std::vector<std::string>& lines) {
  struct Scope {
    std::string name;  ///< empty: namespace or plain block
    bool is_enum = false;
  };
  static const std::regex kTypeHead(
      R"(\b(struct|class|union|enum)\s+(?:(?:class|struct)\s+)?([A-Za-z_]\w*))");
  std::vector<Scope> stack;
  std::vector<LineScope> out(lines.size());
  std::string stmt;  // code since the last ';', '{' or '}'
  enum class State { kCode, kBlockComment, kString, kChar } state = State::kCode;
  auto qualifier = [&] {
    std::string q;
    for (const Scope& s : stack) {
      if (s.name.empty()) continue;
      if (!q.empty()) q += "::";
      q += s.name;
    }
    return q;
  };
  for (size_t li = 0; li < lines.size(); ++li) {
    out[li].qualifier = qualifier();
    out[li].in_enum = !stack.empty() && stack.back().is_enum;
    const std::string& line = lines[li];
    for (size_t i = 0; i < line.size(); ++i) {
      const char c = line[i];
      const char next = i + 1 < line.size() ? line[i + 1] : '\0';
      switch (state) {
        case State::kBlockComment:
          if (c == '*' && next == '/') {
            state = State::kCode;
            ++i;
          }
          continue;
        case State::kString:
        case State::kChar:
          if (c == '\\') {
            ++i;
          } else if (c == (state == State::kString ? '"' : '\'')) {
            state = State::kCode;
          }
          continue;
        case State::kCode:
          break;
      }
      if (c == '/' && next == '/') break;  // rest of the line is a comment
      if (c == '/' && next == '*') {
        state = State::kBlockComment;
        ++i;
        continue;
      }
      if (c == '"') {
        state = State::kString;
        continue;
      }
      // A quote between digits is a digit separator (1'000), else a literal.
      if (c == '\'') {
        if (!(i > 0 && std::isxdigit(static_cast<unsigned char>(line[i - 1])) &&
              std::isxdigit(static_cast<unsigned char>(next)))) {
          state = State::kChar;
        }
        continue;
      }
      if (c == '{') {
        Scope s;
        const std::string head = strip_angles(stmt);
        std::smatch m;
        if (head.find('(') == std::string::npos && head.find('=') == std::string::npos &&
            std::regex_search(head, m, kTypeHead)) {
          s.name = m[2].str();
          s.is_enum = m[1].str() == "enum";
        }
        stack.push_back(s);
        stmt.clear();
      } else if (c == '}') {
        if (!stack.empty()) stack.pop_back();
        stmt.clear();
      } else if (c == ';') {
        stmt.clear();
      } else {
        stmt += c;
      }
    }
    // A preprocessor line is not part of any statement.
    if (starts_with(trim(line), "#")) stmt.clear();
    stmt += ' ';
  }
  return out;
}

std::string code_part(const std::string& line) {
  const size_t p = line.find("//");
  return p == std::string::npos ? line : line.substr(0, p);
}

bool parse_declaration(const std::string& text, bool in_enum, Declaration* d) {
  std::string t = trim(text);
  while (starts_with(t, "[[")) {  // attributes
    const size_t e = t.find("]]");
    if (e == std::string::npos) return false;
    t = trim(t.substr(e + 2));
  }
  if (t.empty()) return false;
  if (in_enum) {
    d->kind = EquationRef::Kind::kEnumerator;
    std::string head = t.substr(0, std::min(t.find('='), t.find(',')));
    d->name = last_identifier(head);
    return !d->name.empty();
  }
  static const std::regex kType(
      R"(^(?:(?:typedef|inline|export)\s+)*(struct|class|union|enum)\s+(?:(?:class|struct)\s+)?([A-Za-z_]\w*))");
  std::smatch m;
  if (std::regex_search(t, m, kType) && t.find('(') == std::string::npos) {
    d->kind = EquationRef::Kind::kType;
    d->name = m[2].str();
    return true;
  }
  static const std::regex kAlias(R"(^using\s+([A-Za-z_]\w*)\s*=)");
  if (std::regex_search(t, m, kAlias)) {
    d->kind = EquationRef::Kind::kAlias;
    d->name = m[1].str();
    return true;
  }
  // Cut at the body or the end of the declaration.
  const size_t brace = find_top_level(t, '{');
  const size_t semi = find_top_level(t, ';');
  std::string head = t.substr(0, std::min(brace, semi));
  const size_t paren = find_top_level(head, '(');
  size_t eq = find_top_level(head, '=');
  // operator==, operator= and friends are not initialisers.
  const size_t op = head.find("operator");
  if (op != std::string::npos && (eq == std::string::npos || op < eq)) eq = std::string::npos;
  if (paren != std::string::npos && (eq == std::string::npos || paren < eq)) {
    d->kind = EquationRef::Kind::kFunction;
    if (op != std::string::npos && op < paren + 2) {
      // operator<symbols>(...) or operator()(...).
      size_t args = head.find('(', op);
      if (head.compare(args, 2, "()") == 0 && head.find('(', args + 2) != std::string::npos) {
        args += 2;
      }
      std::string symbols = head.substr(op, args - op);
      symbols.erase(std::remove_if(symbols.begin(), symbols.end(),
                                   [](unsigned char c) { return std::isspace(c); }),
                    symbols.end());
      d->name = symbols;
      return true;
    }
    d->name = last_identifier(head.substr(0, paren));
    return !d->name.empty();
  }
  d->kind = EquationRef::Kind::kVariable;
  std::string names;
  for (std::string part : split_top_level(head)) {
    const size_t cut = std::min({part.find('='), part.find('['), part.find('{')});
    const std::string name = last_identifier(part.substr(0, cut));
    if (name.empty()) continue;
    if (!names.empty()) names += ", ";
    names += name;
  }
  d->name = names;
  return !d->name.empty();
}

bool declaration_at(const std::vector<std::string>& lines, const std::vector<LineScope>& scopes,
                    size_t first, Declaration* d) {
  auto skip_blank = [&](size_t i) {
    while (i < lines.size()) {
      const std::string t = trim(lines[i]);
      if (!t.empty() && !starts_with(t, "//")) break;
      ++i;
    }
    return i;
  };
  size_t head_line = skip_blank(first);
  if (head_line >= lines.size()) return false;
  std::string text = trim(code_part(lines[head_line]));
  if (starts_with(text, "template")) {
    // Skip the balanced <...> of the template header, possibly over lines.
    int depth = 0;
    bool closed = false;
    size_t j = head_line;
    size_t k = text.find('<');
    std::string cur = text;
    while (!closed) {
      for (; k < cur.size(); ++k) {
        if (cur[k] == '<') ++depth;
        if (cur[k] == '>' && --depth == 0) {
          closed = true;
          break;
        }
      }
      if (closed) break;
      if (++j >= lines.size()) return false;
      cur = code_part(lines[j]);
      k = 0;
    }
    text = trim(cur.substr(k + 1));
    head_line = j;
    if (text.empty()) {
      head_line = skip_blank(j + 1);
      if (head_line >= lines.size()) return false;
      text = trim(code_part(lines[head_line]));
    }
  }
  text += ' ';
  // Continue until the declaration's body or end is in sight.
  const bool in_enum = scopes[head_line].in_enum;
  size_t i = head_line + 1;
  for (int extra = 0; extra < 12 && i < lines.size(); ++extra, ++i) {
    if (find_top_level(text, '{') != std::string::npos ||
        find_top_level(text, ';') != std::string::npos ||
        (in_enum && find_top_level(text, ',') != std::string::npos)) {
      break;
    }
    text += code_part(lines[i]) + ' ';
  }
  d->line = static_cast<int>(head_line);
  return parse_declaration(text, in_enum, d);
}

std::string qualify(const std::string& scope, const std::string& name) {
  if (scope.empty()) return name;
  // Several declarators: qualify each.
  std::string out;
  for (const std::string& part : split_top_level(name)) {
    if (!out.empty()) out += ", ";
    out += scope + "::" + trim(part);
  }
  return out;
}

}  // namespace dtmpc::results
