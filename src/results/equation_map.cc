// Paper equation labels in the code (equation_map.h): label syntax, the
// header scan, the paper's own labels and the Markdown map.

#include "dtmpc/results/equation_map.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "dtmpc/plot/table.h"

#include "cpp_declarations.h"
#include "markdown_cells.h"

namespace dtmpc {
namespace {

namespace fs = std::filesystem;
using plot::Table;
using results::code_part;
using results::Declaration;
using results::declaration_at;
using results::LineScope;
using results::md_code;
using results::parse_declaration;
using results::qualify;
using results::scan_scopes;
using results::split_lines;
using results::starts_with;
using results::trim;

/// Sort key of a label: eq:/equ: by name, lemmas after them by number.
std::pair<int, std::string> label_key(const std::string& label) {
  if (starts_with(label, "Lemma ")) {
    std::string num = label.substr(6);
    return {1, std::string(8 - std::min<size_t>(8, num.size()), '0') + num};
  }
  const size_t colon = label.find(':');
  return {0, colon == std::string::npos ? label : label.substr(colon + 1)};
}

/// eq:<name>, equ:<name>, or "Lemma N" with an optional range or second lemma.
const std::regex& label_regex() {
  static const std::regex kLabel(
      R"(\b(?:eq|equ):[A-Za-z0-9_]+|\bLemma\s+(\d+)(?:\s*(?:-|–|—|and)\s*(?:Lemma\s+)?(\d+))?)");
  return kLabel;
}

/// The labels one match of label_regex() stands for.
std::vector<std::string> labels_of_match(const std::smatch& m) {
  std::vector<std::string> found;
  if (m[1].matched) {
    const int a = std::stoi(m[1].str());
    const int b = m[2].matched ? std::stoi(m[2].str()) : a;
    for (int n = a; n <= std::max(a, std::min(b, a + 20)); ++n) {
      found.push_back("Lemma " + std::to_string(n));
    }
  } else {
    found.push_back(m[0].str());
  }
  return found;
}

/// The labels a comment opens with (empty if it does not start with a label).
std::vector<std::string> leading_labels(const std::string& comment) {
  std::smatch m;
  if (!std::regex_search(comment, m, label_regex(), std::regex_constants::match_continuous)) {
    return {};
  }
  return labels_of_match(m);
}

}  // namespace

std::string_view to_string(EquationRef::Kind kind) {
  switch (kind) {
    case EquationRef::Kind::kFunction:
      return "function";
    case EquationRef::Kind::kType:
      return "type";
    case EquationRef::Kind::kVariable:
      return "variable";
    case EquationRef::Kind::kEnumerator:
      return "enumerator";
    case EquationRef::Kind::kAlias:
      return "alias";
    case EquationRef::Kind::kHeaderComment:
      return "header comment";
  }
  return "?";
}

std::vector<std::string> equation_labels_in(std::string_view text) {
  std::vector<std::string> out;
  const std::string s(text);
  for (auto it = std::sregex_iterator(s.begin(), s.end(), label_regex());
       it != std::sregex_iterator(); ++it) {
    for (std::string& f : labels_of_match(*it)) {
      if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(std::move(f));
    }
  }
  return out;
}

std::vector<EquationRef> scan_header_equations(std::string_view text, const std::string& header) {
  const std::vector<std::string> lines = split_lines(text);
  const std::vector<LineScope> scopes = scan_scopes(lines);
  std::vector<EquationRef> out;
  auto add = [&](const std::vector<std::string>& labels, EquationRef::Kind kind,
                 const std::string& name, int line, const std::string& first_text) {
    const std::vector<std::string> leading = leading_labels(first_text);
    for (const std::string& label : labels) {
      EquationRef r;
      r.label = label;
      r.kind = kind;
      r.name = name;
      r.header = header;
      r.line = line;
      r.leading = std::find(leading.begin(), leading.end(), label) != leading.end();
      out.push_back(std::move(r));
    }
  };
  // The file's leading plain comment block.
  {
    size_t i = 0;
    while (i < lines.size()) {
      const std::string t = trim(lines[i]);
      if (t.empty() || starts_with(t, "#pragma")) {
        ++i;
        continue;
      }
      break;
    }
    for (; i < lines.size(); ++i) {
      const std::string t = trim(lines[i]);
      if (!starts_with(t, "//") || starts_with(t, "///")) break;
      for (const std::string& label : equation_labels_in(t)) {
        EquationRef r;
        r.label = label;
        r.kind = EquationRef::Kind::kHeaderComment;
        r.header = header;
        r.line = static_cast<int>(i) + 1;
        out.push_back(std::move(r));
      }
    }
  }
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string t = trim(lines[i]);
    // Trailing member documentation: "double x;  ///< ... eq:foo".
    const size_t trailing = lines[i].find("///<");
    if (trailing != std::string::npos && !trim(lines[i].substr(0, trailing)).empty()) {
      const std::vector<std::string> labels = equation_labels_in(lines[i].substr(trailing + 4));
      Declaration d;
      if (!labels.empty() && parse_declaration(code_part(lines[i]), scopes[i].in_enum, &d)) {
        const std::string comment = trim(lines[i].substr(trailing + 4));
        add(labels, d.kind, qualify(scopes[i].qualifier, d.name), static_cast<int>(i) + 1, comment);
      }
      continue;
    }
    if (!starts_with(t, "///") || starts_with(t, "///<")) continue;
    // A doc comment block.
    std::string block;
    std::string first_text;
    size_t j = i;
    for (; j < lines.size(); ++j) {
      const std::string lt = trim(lines[j]);
      if (!starts_with(lt, "///") || starts_with(lt, "///<")) break;
      const std::string body = trim(lt.substr(3));
      if (first_text.empty()) first_text = body;
      block += body + "\n";
    }
    const std::vector<std::string> labels = equation_labels_in(block);
    if (!labels.empty()) {
      Declaration d;
      if (declaration_at(lines, scopes, j, &d)) {
        add(labels, d.kind, qualify(scopes[d.line].qualifier, d.name), d.line + 1, first_text);
      }
    }
    i = j - 1;
  }
  return out;
}

std::vector<EquationRef> scan_equation_labels(const std::string& source_dir) {
  const fs::path root = fs::path(source_dir) / "include" / "dtmpc";
  std::error_code ec;
  if (!fs::is_directory(root, ec)) {
    throw std::runtime_error("equation scan: " + root.string() + " is not a directory");
  }
  std::vector<fs::path> headers;
  for (auto it = fs::recursive_directory_iterator(root, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->is_regular_file() && it->path().extension() == ".h") headers.push_back(it->path());
  }
  if (ec) throw std::runtime_error("equation scan: " + root.string() + ": " + ec.message());
  std::sort(headers.begin(), headers.end());
  std::vector<EquationRef> refs;
  for (const fs::path& h : headers) {
    std::ifstream in(h, std::ios::binary);
    if (!in) throw std::runtime_error("equation scan: cannot read " + h.string());
    std::ostringstream text;
    text << in.rdbuf();
    const std::string rel = h.lexically_relative(fs::path(source_dir)).generic_string();
    std::vector<EquationRef> found = scan_header_equations(text.str(), rel);
    refs.insert(refs.end(), found.begin(), found.end());
  }
  std::stable_sort(refs.begin(), refs.end(), [](const EquationRef& a, const EquationRef& b) {
    const auto ka = label_key(a.label), kb = label_key(b.label);
    if (ka != kb) return ka < kb;
    if (a.header != b.header) return a.header < b.header;
    return a.line < b.line;
  });
  return refs;
}

std::vector<std::string> paper_equation_labels(std::string_view tex) {
  static const std::regex kItem(R"(\\label\{((?:eq|equ):[^}]+)\}|\\begin\{lemma\})");
  std::vector<std::string> out;
  int lemma = 0;
  const std::string s(tex);
  for (auto it = std::sregex_iterator(s.begin(), s.end(), kItem); it != std::sregex_iterator();
       ++it) {
    std::string label = (*it)[1].matched ? (*it)[1].str() : "Lemma " + std::to_string(++lemma);
    if (std::find(out.begin(), out.end(), label) == out.end()) out.push_back(std::move(label));
  }
  return out;
}

std::string equation_map_markdown(const std::vector<EquationRef>& refs,
                                  const std::string& link_prefix,
                                  const std::vector<std::string>& paper_labels) {
  Table t({"paper label", "declaration", "kind", "header"});
  std::set<std::string> declared;
  std::map<std::string, std::vector<const EquationRef*>> header_only;
  std::vector<std::string> header_order;
  for (const EquationRef& r : refs) {
    if (r.kind == EquationRef::Kind::kHeaderComment) continue;
    declared.insert(r.label);
    const std::string where = r.header + ":" + std::to_string(r.line);
    const std::string name = r.leading ? "**" + md_code(r.name) + "**" : md_code(r.name);
    t.add_row({md_code(r.label), name, std::string(to_string(r.kind)),
               "[" + where + "](" + link_prefix + r.header + "#L" + std::to_string(r.line) + ")"});
  }
  for (const EquationRef& r : refs) {
    if (r.kind != EquationRef::Kind::kHeaderComment || declared.count(r.label)) continue;
    if (!header_only.count(r.label)) header_order.push_back(r.label);
    header_only[r.label].push_back(&r);
  }
  std::string md = t.to_markdown() + "\n";
  md +=
      "Bold: the doc comment opens with the label (the declaration implements it); the other "
      "rows cite it.\n\n";
  if (!header_order.empty()) {
    md += "Cited only in a header's leading comment (no declaration carries the label):\n\n";
    for (const std::string& label : header_order) {
      md += "- " + md_code(label) + ":";
      for (const EquationRef* r : header_only[label]) {
        md += " [" + r->header + ":" + std::to_string(r->line) + "](" + link_prefix + r->header +
              "#L" + std::to_string(r->line) + ")";
      }
      md += "\n";
    }
    md += "\n";
  }
  if (!paper_labels.empty()) {
    std::set<std::string> cited;
    for (const EquationRef& r : refs) cited.insert(r.label);
    std::vector<std::string> missing;
    for (const std::string& l : paper_labels) {
      if (!cited.count(l)) missing.push_back(md_code(l));
    }
    if (missing.empty()) {
      md += "Every equation label and lemma of the paper is cited in a header.\n\n";
    } else {
      md += "Paper labels that no header cites:";
      for (size_t i = 0; i < missing.size(); ++i) md += (i ? ", " : " ") + missing[i];
      md += ".\n\n";
    }
    std::vector<std::string> unknown;
    for (const std::string& l : cited) {
      if (std::find(paper_labels.begin(), paper_labels.end(), l) == paper_labels.end()) {
        unknown.push_back(md_code(l));
      }
    }
    if (!unknown.empty()) {
      md += "Labels cited in headers that the paper does not define:";
      for (size_t i = 0; i < unknown.size(); ++i) md += (i ? ", " : " ") + unknown[i];
      md += ".\n\n";
    }
  }
  return md;
}

}  // namespace dtmpc
