#include "dtmpc/results/generate_report.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "dtmpc/io/atomic_file.h"
#include "dtmpc/plot/figure.h"
#include "dtmpc/plot/format.h"
#include "dtmpc/plot/palette.h"
#include "dtmpc/plot/table.h"
#include "dtmpc/scenario/scenario_loader.h"
#include "dtmpc/sim/closed_loop.h"
#include "dtmpc/sim/geometry.h"
#include "dtmpc/version.h"

namespace dtmpc {
namespace {

namespace fs = std::filesystem;
using plot::Figure;
using plot::format_fixed;
using plot::Point;
using plot::Series;
using plot::ShapeStyle;
using plot::Table;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ===========================================================================
// Equation scanner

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

bool is_ident_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

/// The enclosing class scopes at the start of every line, found by a brace
/// scan that skips comments and literals.
struct LineScope {
  std::string qualifier;  ///< "Outer::Inner" (classes only, no namespaces)
  bool in_enum = false;   ///< innermost scope is an enum body
};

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
          if (c == '\\') {
            ++i;
          } else if (c == '"') {
            state = State::kCode;
          }
          continue;
        case State::kChar:
          if (c == '\\') {
            ++i;
          } else if (c == '\'') {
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

/// Code of a line without its // comment (string literals are not expected in
/// declarations that carry doc comments).
std::string code_part(const std::string& line) {
  const size_t p = line.find("//");
  return p == std::string::npos ? line : line.substr(0, p);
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

struct Declaration {
  EquationRef::Kind kind = EquationRef::Kind::kVariable;
  std::string name;
  int line = 0;  ///< 0-based index of the line the declaration's head is on
};

/// Parses a declaration from code `text` (comments removed, no template
/// header). Returns false when no name can be found.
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

/// Parses the declaration starting at line `first` (skipping blank and
/// comment-only lines and a template header).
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

// ===========================================================================
// Formatting helpers

std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "—";
  return format_fixed(v, decimals);
}

std::string percent(double share) { return fixed(100.0 * share, 1); }

std::string md_code(const std::string& s) { return "`" + s + "`"; }

// ===========================================================================
// Runs

/// One closed-loop run of the report, by scenario name and --set overrides.
struct RunSpec {
  std::string scenario;
  std::vector<std::string> overrides;  ///< "key=value" (plain strings need no quotes)
};

struct RunRecord {
  RunSpec spec;
  std::string command;  ///< the equivalent `dtmpc run ...`
  Scenario scenario;
  RunResult result;
  double wall_time_s = 0.0;
  /// The scenario's own solver.time_budget_s (before the report's override)
  /// and the replans that took longer than it.
  double realtime_budget_s = 0.0;
  int over_realtime_budget = 0;
};

class Runner {
 public:
  Runner(const ReportOptions& options, const ReportProgress& progress, int total)
      : options_(options), progress_(progress), total_(total) {}

  /// Loads the scenario of `spec` with the report's overrides (quick
  /// duration, time budget).
  RunRecord prepare(const RunSpec& spec) const {
    RunRecord r;
    r.spec = spec;
    r.scenario = load_scenario(spec.scenario, spec.overrides);
    r.realtime_budget_s = r.scenario.config.solver.time_budget_s;
    if (options_.quick && r.scenario.config.loop.duration_s > ReportOptions::kQuickDuration) {
      r.spec.overrides.push_back("loop.duration_s=" +
                                 plot::format_number(ReportOptions::kQuickDuration, 6));
    }
    if (options_.time_budget_s > 0.0 && options_.time_budget_s != r.realtime_budget_s) {
      r.spec.overrides.push_back("solver.time_budget_s=" +
                                 plot::format_number(options_.time_budget_s, 6));
    }
    if (r.spec.overrides.size() != spec.overrides.size()) {
      r.scenario = load_scenario(spec.scenario, r.spec.overrides);
    }
    r.command = "dtmpc run " + spec.scenario;
    for (const std::string& o : r.spec.overrides) r.command += " --set " + o;
    return r;
  }

  /// Runs a prepared record in closed loop.
  void execute(RunRecord& r) {
    ++index_;
    if (progress_) {
      progress_("[" + std::to_string(index_) + "/" + std::to_string(total_) + "] " +
                r.command.substr(std::string("dtmpc run ").size()) + " (" +
                plot::format_number(r.scenario.config.loop.duration_s, 4) + " s simulated) ...");
    }
    const auto t0 = std::chrono::steady_clock::now();
    r.result = run_closed_loop(r.scenario);
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // The first solve is made before the ego engages and has its own budget
    // (loop.initial_time_budget_s); only the replans count against t_pin.
    for (size_t i = 1; i < r.result.steps.size(); ++i) {
      const PlannerStep& p = r.result.steps[i];
      if (p.summary.wall_time_s + 1e-3 * p.setup_ms > r.realtime_budget_s) ++r.over_realtime_budget;
    }
    if (progress_) {
      const RunSummary& s = r.result.summary;
      std::ostringstream o;
      o << "      done in " << format_fixed(r.wall_time_s, 1) << " s: " << s.replans
        << " replans (median " << format_fixed(s.solve_ms_median, 1) << " ms), " << s.collisions
        << " collisions, " << s.solver_failures << " solver failures";
      progress_(o.str());
    }
  }

 private:
  const ReportOptions& options_;
  const ReportProgress& progress_;
  int total_ = 0;
  int index_ = 0;
};

bool is_conventional(const RunRecord& r) {
  return r.result.config.loop.planner == PlannerKind::kConventional;
}

std::string planner_label(const RunRecord& r) {
  return is_conventional(r) ? "conventional" : "DT-MPC";
}

std::string planner_color(const RunRecord& r) {
  return std::string(is_conventional(r) ? plot::okabe_ito::kBlue : plot::okabe_ito::kVermillion);
}

/// Executed speed over time, starting with the initial state at t = 0.
void speed_over_time(const RunRecord& r, std::vector<double>* t, std::vector<double>* v) {
  t->assign(1, 0.0);
  v->assign(1, r.scenario.ego.speed_mps);
  for (const Tick& k : r.result.ticks) {
    t->push_back(k.time_s);
    v->push_back(k.ego[StateIndex::kV]);
  }
}

double max_speed(const RunRecord& r) {
  double m = r.scenario.ego.speed_mps;
  for (const Tick& k : r.result.ticks) m = std::max(m, k.ego[StateIndex::kV]);
  return m;
}

double duration_of(const RunRecord& r) { return r.result.config.loop.duration_s; }

// ===========================================================================
// Figures and the document

struct FigureFile {
  std::string name;  ///< file name inside figures/
  std::string svg;
};

class Document {
 public:
  explicit Document(bool quick) : quick_(quick) {}
  std::string& md() { return md_; }
  std::vector<FigureFile>& figures() { return figures_; }

  /// Adds an image paragraph and its caption.
  void figure(const std::string& name, const Figure& fig, const std::string& alt,
              const std::string& caption, int width = 720, int height = 420) {
    figures_.push_back({name, fig.to_svg(width, height)});
    md_ += "![" + alt + "](figures/" + name + ")\n\n";
    md_ += "*Figure " + std::to_string(++number_) + ".* " + caption + "\n\n";
  }

  /// A finding about the runs' health (collisions, failed replans).
  void note(const std::string& text) { notes_.push_back(text); }
  /// A comparison with the paper's qualitative claims; skipped in a quick
  /// report, whose shortened runs cannot show them.
  void claim(const std::string& text) {
    if (!quick_) notes_.push_back(text);
  }
  const std::vector<std::string>& notes() const { return notes_; }

 private:
  std::string md_;
  std::vector<FigureFile> figures_;
  std::vector<std::string> notes_;
  int number_ = 0;
  bool quick_ = false;
};

std::string run_list(const std::vector<const RunRecord*>& runs) {
  std::string s;
  for (size_t i = 0; i < runs.size(); ++i) {
    if (i > 0) s += i + 1 == runs.size() ? " and " : ", ";
    s += md_code(runs[i]->command);
  }
  return s;
}

// ---------------------------------------------------------------------------
// 1. Phantom detection

void phantom_section(Document& doc, const RunRecord& dt_cleared, const RunRecord& cv_cleared,
                     const RunRecord& dt_persistent, const RunRecord& cv_persistent) {
  std::string& md = doc.md();
  md += "## 1. Chance-constrained contingency planning: the phantom detection\n\n";
  md +=
      "Paper Sec. VII-C, Fig. 7. A detection with existence probability 0.5 appears 15 m "
      "ahead in a corridor too narrow to swerve (k = 4). DT-MPC weights the braking and the "
      "driving-on branch by the existence probability; the conventional planner commits to "
      "the defensive branch (the phantom is real).\n\n";
  auto speed_figure = [&](const RunRecord& dt, const RunRecord& cv, const std::string& title,
                          std::optional<double> cleared_at) {
    Figure fig;
    fig.set_title(title)
        .set_x_label("t", "s")
        .set_y_label("v", "m/s")
        .set_legend(plot::LegendPosition::kBottomLeft)
        .set_x_range(0.0, std::max(duration_of(dt), duration_of(cv)));
    for (const RunRecord* r : {&dt, &cv}) {
      Series s;
      speed_over_time(*r, &s.x, &s.y);
      s.label = planner_label(*r);
      s.color = planner_color(*r);
      s.width = 2.0;
      s.dashed = is_conventional(*r);
      fig.add_line(std::move(s));
    }
    if (cleared_at) fig.add_vertical_line(*cleared_at, "phantom cleared");
    return fig;
  };
  std::optional<double> resolved;
  for (const AgentSpec& a : dt_cleared.scenario.agents) {
    if (a.resolved_at_s) resolved = *a.resolved_at_s;
  }
  doc.figure(
      "phantom_cleared_speed.svg",
      speed_figure(dt_cleared, cv_cleared, "phantom_cleared: executed speed", resolved),
      "phantom_cleared speed profiles",
      "Executed speed of DT-MPC and the conventional planner, phantom resolved as not "
      "real" +
          std::string(resolved ? " at t = " + plot::format_number(*resolved, 3) + " s" : "") +
          " (paper Fig. 7a). Scenario `phantom_cleared`; produced by `dtmpc report` "
          "from " +
          run_list({&dt_cleared, &cv_cleared}) + ".");
  doc.figure("phantom_persistent_speed.svg",
             speed_figure(dt_persistent, cv_persistent, "phantom_persistent: executed speed", {}),
             "phantom_persistent speed profiles",
             "Executed speed when the detection's existence is never resolved (paper Fig. 7b). "
             "Scenario `phantom_persistent`; produced by `dtmpc report` from " +
                 run_list({&dt_persistent, &cv_persistent}) + ".");
  Table t({"scenario", "planner", "max decel [m/s²]", "min speed [m/s]", "max |jerk| [m/s³]",
           "final speed [m/s]", "collisions"});
  for (const RunRecord* r : {&dt_cleared, &cv_cleared, &dt_persistent, &cv_persistent}) {
    const RunSummary& s = r->result.summary;
    t.add_row({r->scenario.name, planner_label(*r), fixed(s.max_decel_mps2, 2),
               fixed(s.min_speed_mps, 2), fixed(s.max_abs_jerk_mps3, 1),
               fixed(s.final_speed_mps, 2), std::to_string(s.collisions)});
  }
  md += t.to_markdown() + "\n";
  // The paper's claim (Fig. 7a and 7b): DT-MPC reacts more comfortably than
  // the conventional planner, i.e. brakes less and keeps more speed.
  auto check = [&doc](const RunRecord& dt, const RunRecord& cv, const char* figure) {
    const RunSummary& d = dt.result.summary;
    const RunSummary& c = cv.result.summary;
    if (!(d.max_decel_mps2 < c.max_decel_mps2)) {
      doc.claim(dt.scenario.name + ": DT-MPC's max deceleration (" + fixed(d.max_decel_mps2, 2) +
                " m/s²) is not below the conventional planner's (" + fixed(c.max_decel_mps2, 2) +
                " m/s²); the paper's " + figure + " shows DT-MPC braking less.");
    }
    if (!(d.min_speed_mps > c.min_speed_mps)) {
      doc.claim(dt.scenario.name + ": DT-MPC's minimum speed (" + fixed(d.min_speed_mps, 2) +
                " m/s) is not above the conventional planner's (" + fixed(c.min_speed_mps, 2) +
                " m/s); the paper's " + figure + " shows DT-MPC keeping more speed.");
    }
  };
  check(dt_cleared, cv_cleared, "Fig. 7a");
  check(dt_persistent, cv_persistent, "Fig. 7b");
}

// ---------------------------------------------------------------------------
// 2. Two obstacle groups: maps with plan branches

/// Colours of the hypothesis groups (sorted by name) and of the branches.
class GroupColors {
 public:
  explicit GroupColors(const Scenario& sc) {
    std::set<std::string> groups;
    for (const AgentSpec& a : sc.agents) groups.insert(a.group.empty() ? a.id : a.group);
    size_t i = 0;
    for (const std::string& g : groups) colors_[g] = std::string(plot::palette_color(i++));
  }
  std::string group(const std::string& g) const {
    auto it = colors_.find(g);
    return it == colors_.end() ? "#555555" : it->second;
  }
  /// A branch named after a group gets its colour; "no_<g>" a grey, others black.
  std::string branch(const std::string& name) const {
    auto it = colors_.find(name);
    if (it != colors_.end()) return it->second;
    if (starts_with(name, "no_")) return "#888888";
    return std::string(plot::okabe_ito::kBlack);
  }

 private:
  std::map<std::string, std::string> colors_;
};

std::vector<Point> box_polygon(const OrientedBox& box) {
  std::vector<Point> p;
  for (const Eigen::Vector2d& c : box.corners()) p.push_back({c.x(), c.y()});
  return p;
}

OrientedBox agent_box(const Scenario& sc, const AgentSpec& a) {
  const Route& route = *sc.route(a.route).route;
  const Eigen::Vector2d c = route.frenet_to_cartesian(a.s_m, a.d_m);
  return {c, route.heading(a.s_m), a.length_m, a.width_m};
}

/// An axis-aligned bounding box of map points.
struct Extent {
  double xmin = std::numeric_limits<double>::infinity();
  double xmax = -std::numeric_limits<double>::infinity();
  double ymin = std::numeric_limits<double>::infinity();
  double ymax = -std::numeric_limits<double>::infinity();
  void add(double x, double y) {
    xmin = std::min(xmin, x);
    xmax = std::max(xmax, x);
    ymin = std::min(ymin, y);
    ymax = std::max(ymax, y);
  }
};

/// Pixel height of an equal-aspect map `width` pixels wide showing `e`, so
/// that little of the figure is empty (the axes' margins are about 120 px
/// across and 90 px down).
int map_height(const Extent& e, int width = 720) {
  const double w = std::max(1e-6, e.xmax - e.xmin), h = std::max(1e-6, e.ymax - e.ymin);
  const double px = 90.0 + (width - 120.0) * h / w;
  return static_cast<int>(std::clamp(px, 260.0, 760.0));
}

/// The corner of `view` whose legend-sized box (42 % x 38 % of the view)
/// covers the fewest of `occupied` (ties: top left, top right, bottom right,
/// bottom left).
plot::LegendPosition emptiest_corner(const std::vector<Point>& occupied, const Extent& view) {
  using plot::LegendPosition;
  const double w = 0.42 * (view.xmax - view.xmin), h = 0.38 * (view.ymax - view.ymin);
  struct Candidate {
    LegendPosition position;
    double x0, y0;
  };
  const Candidate corners[] = {{LegendPosition::kTopLeft, view.xmin, view.ymax - h},
                               {LegendPosition::kTopRight, view.xmax - w, view.ymax - h},
                               {LegendPosition::kBottomRight, view.xmax - w, view.ymin},
                               {LegendPosition::kBottomLeft, view.xmin, view.ymin}};
  LegendPosition best = LegendPosition::kTopLeft;
  int best_count = std::numeric_limits<int>::max();
  for (const Candidate& c : corners) {
    int count = 0;
    for (const Point& p : occupied) {
      if (p.x >= c.x0 && p.x <= c.x0 + w && p.y >= c.y0 && p.y <= c.y0 + h) ++count;
    }
    if (count < best_count) {
      best_count = count;
      best = c.position;
    }
  }
  return best;
}

/// Puts the legend of `fig` (rendered at width x height) into the corner of
/// its axes where it hides the fewest `occupied` points.
void place_legend(Figure& fig, const std::vector<Point>& occupied, int width, int height) {
  const plot::PlotLayout layout = fig.layout(width, height);
  Extent view;
  view.add(layout.x.min, layout.y.min);
  view.add(layout.x.max, layout.y.max);
  fig.set_legend(emptiest_corner(occupied, view));
}

/// Road (corridor band and centreline) of the ego route and the obstacles
/// (labelled with their ids); returns the extent of the corridor and adds
/// points covering the corridor and the obstacles to `occupied`.
Extent draw_road_and_obstacles(Figure& fig, const Scenario& sc, const RunConfig& cfg,
                               const GroupColors& colors, bool legend,
                               std::vector<Point>* occupied) {
  const Route& route = *sc.route(sc.ego.route).route;
  const double w = cfg.ocp.corridor_half_width_m;
  std::vector<Point> band;
  std::vector<double> cx, cy;
  const double len = route.length();
  const int n = std::max(2, static_cast<int>(std::ceil(len / 0.5)));
  for (int i = 0; i <= n; ++i) {
    const double s = len * i / n;
    const Eigen::Vector2d p = route.frenet_to_cartesian(s, 0.0);
    cx.push_back(p.x());
    cy.push_back(p.y());
    const Eigen::Vector2d l = route.frenet_to_cartesian(s, w);
    band.push_back({l.x(), l.y()});
  }
  for (int i = n; i >= 0; --i) {
    const Eigen::Vector2d r = route.frenet_to_cartesian(len * i / n, -w);
    band.push_back({r.x(), r.y()});
  }
  Extent extent;
  for (const Point& p : band) extent.add(p.x, p.y);
  for (double sv = 0.0; sv <= len; sv += 1.0) {
    for (double d = -w; d <= w + 1e-9; d += 1.0) {
      const Eigen::Vector2d q = route.frenet_to_cartesian(sv, d);
      occupied->push_back({q.x(), q.y()});
    }
  }
  fig.add_polygon(band, {.fill = "#EEEEEE",
                         .stroke = "#BBBBBB",
                         .label = legend ? "corridor (±" + plot::format_number(w, 3) + " m)" : ""});
  fig.add_line({.label = legend ? "centreline" : "",
                .x = cx,
                .y = cy,
                .color = "#C8C8C8",
                .width = 1.0,
                .dashed = true});
  std::set<std::string> in_legend;
  for (const AgentSpec& a : sc.agents) {
    const std::string g = a.group.empty() ? a.id : a.group;
    const std::string color = colors.group(g);
    const std::string key = g + (a.real ? "+" : "-");
    const bool first = legend && in_legend.insert(key).second;
    fig.add_polygon(box_polygon(agent_box(sc, a)),
                    {.fill = color,
                     .stroke = color,
                     .opacity = a.real ? 0.85 : 0.15,
                     .stroke_width = 1.5,
                     .dashed = !a.real,
                     .label = first ? g + (a.real ? " (real)" : " (not real)") : ""});
    const OrientedBox box = agent_box(sc, a);
    occupied->push_back({box.centre.x(), box.centre.y()});
    fig.add_text(box.centre.x(), box.centre.y(), a.id,
                 {.color = "#444444", .size_px = 10.0, .dx_px = 6.0, .dy_px = -6.0});
  }
  return extent;
}

/// The executed ego positions from t = 0 up to `until_s`.
void executed_path(const RunRecord& r, std::vector<double>* x, std::vector<double>* y,
                   double until_s = std::numeric_limits<double>::infinity()) {
  const Route& route = *r.scenario.route(r.scenario.ego.route).route;
  const Eigen::Vector2d p0 = route.frenet_to_cartesian(r.scenario.ego.s_m, r.scenario.ego.d_m);
  x->assign(1, p0.x());
  y->assign(1, p0.y());
  for (const Tick& k : r.result.ticks) {
    if (k.time_s > until_s + 1e-9) break;
    x->push_back(k.ego[StateIndex::kX]);
    y->push_back(k.ego[StateIndex::kY]);
  }
}

/// Index of the solved step nearest to `t` among those with the most branches
/// (so the snapshot shows diverging branches when there are any).
std::optional<size_t> snapshot_step(const RunResult& run, double t) {
  int most = 0;
  for (const PlannerStep& p : run.steps) {
    if (p.solved) most = std::max(most, p.plan.num_branches());
  }
  std::optional<size_t> best;
  for (size_t i = 0; i < run.steps.size(); ++i) {
    const PlannerStep& p = run.steps[i];
    if (!p.solved || p.plan.num_branches() != most) continue;
    if (!best || std::abs(p.time_s - t) < std::abs(run.steps[*best].time_s - t)) best = i;
  }
  return best;
}

void obstacle_section(Document& doc, const RunRecord& r, const std::string& paper_ref) {
  const Scenario& sc = r.scenario;
  const RunConfig& cfg = r.result.config;
  const GroupColors colors(sc);
  const int k = cfg.ocp.pinned_steps;
  std::string& md = doc.md();
  md += "### " + sc.name + "\n\n";
  std::vector<double> px, py;
  executed_path(r, &px, &py);
  {
    Figure fig;
    fig.set_title(sc.name + ": executed path")
        .set_x_label("x", "m")
        .set_y_label("y", "m")
        .set_equal_aspect(true);
    std::vector<Point> occupied;
    const Extent extent = draw_road_and_obstacles(fig, sc, cfg, colors, true, &occupied);
    fig.add_line({.label = "executed path (" + planner_label(r) + ")",
                  .x = px,
                  .y = py,
                  .color = std::string(plot::okabe_ito::kBlack),
                  .width = 1.5});
    place_legend(fig, occupied, 720, map_height(extent));
    doc.figure(sc.name + "_map.svg", fig, sc.name + " map",
               "Scenario `" + sc.name + "` (" + paper_ref +
                   "): corridor, obstacles in their group colours (filled: real, dashed "
                   "outline: not real; the perception reports every obstacle with existence "
                   "0.5) and the executed path over " +
                   plot::format_number(duration_of(r), 4) + " s. Produced by `dtmpc report` from " +
                   md_code(r.command) + ".",
               720, map_height(extent));
  }
  // Three replan instants: early, middle, late in the run.
  const double D = duration_of(r);
  const std::vector<std::pair<const char*, double>> instants = {
      {"early", 0.1 * D}, {"middle", 0.35 * D}, {"late", 0.6 * D}};
  int panel = 0;
  double largest_gap = 0.0;
  std::set<size_t> used;
  for (const auto& [when, t_target] : instants) {
    const std::optional<size_t> idx = snapshot_step(r.result, t_target);
    if (!idx || !used.insert(*idx).second) continue;
    const PlannerStep& step = r.result.steps[*idx];
    const Plan& plan = step.plan;
    const int N = plan.layout.num_steps;
    const int prefix_end = std::min(2 * k, N);
    Figure fig;
    fig.set_title(sc.name + ": plan at t = " + format_fixed(step.time_s, 1) + " s (" + when + ")")
        .set_x_label("x", "m")
        .set_y_label("y", "m")
        .set_equal_aspect(true);
    std::vector<Point> occupied;
    Extent e;
    for (int m = 0; m < plan.num_branches(); ++m) {
      for (int i = 0; i <= N; ++i)
        e.add(plan.state(m, i)[StateIndex::kX], plan.state(m, i)[StateIndex::kY]);
    }
    const double pad = 6.0;
    e.add(e.xmin - pad, e.ymin - pad);
    e.add(e.xmax + pad, e.ymax + pad);
    fig.set_x_range(e.xmin, e.xmax).set_y_range(e.ymin, e.ymax);
    draw_road_and_obstacles(fig, sc, cfg, colors, false, &occupied);
    const double* x0 = plan.state(0, 0);
    fig.add_polygon(box_polygon({{x0[StateIndex::kX], x0[StateIndex::kY]},
                                 x0[StateIndex::kPsi],
                                 cfg.ocp.vehicle.length_m,
                                 cfg.ocp.vehicle.width_m}),
                    {.fill = "none", .stroke = "#000000", .stroke_width = 1.5, .label = "ego"});
    std::vector<double> past_x, past_y;
    executed_path(r, &past_x, &past_y, step.time_s);
    fig.add_line(
        {.label = "executed so far", .x = past_x, .y = past_y, .color = "#777777", .width = 1.0});
    std::ostringstream weights;
    std::vector<Eigen::Vector2d> ends;
    for (int m = 0; m < plan.num_branches(); ++m) {
      const std::string name =
          m < static_cast<int>(plan.maneuver_names.size()) ? plan.maneuver_names[m] : "branch";
      const double w = m < static_cast<int>(plan.weights.size()) ? plan.weights[m] : kNaN;
      Series s{.label = "branch " + name + " (w = " + format_fixed(w, 2) + ")",
               .color = colors.branch(name),
               .width = 2.0};
      for (int i = prefix_end; i <= N; ++i) {
        s.x.push_back(plan.state(m, i)[StateIndex::kX]);
        s.y.push_back(plan.state(m, i)[StateIndex::kY]);
      }
      ends.emplace_back(s.x.back(), s.y.back());
      for (size_t i = 0; i < s.x.size(); ++i) occupied.push_back({s.x[i], s.y[i]});
      fig.add_line(std::move(s));
      weights << (m > 0 ? ", " : "") << name << " " << format_fixed(w, 2);
    }
    Series prefix{.label = "shared prefix 0..2k",
                  .color = std::string(plot::okabe_ito::kBlack),
                  .width = 3.5,
                  .markers = true};
    for (int i = 0; i <= prefix_end; ++i) {
      prefix.x.push_back(plan.state(0, i)[StateIndex::kX]);
      prefix.y.push_back(plan.state(0, i)[StateIndex::kY]);
    }
    fig.add_line(std::move(prefix));
    // Z-plan: full braking from support point 2k.
    if (!step.z_plan.path.empty()) {
      Series z{.label = "Z-plan (full braking from 2k)",
               .color = std::string(plot::okabe_ito::kReddishPurple),
               .width = 2.5};
      for (const Eigen::Vector2d& p : step.z_plan.path) {
        z.x.push_back(p.x());
        z.y.push_back(p.y());
      }
      fig.add_line(std::move(z));
    }
    double spread = 0.0;
    for (size_t a = 0; a < ends.size(); ++a) {
      for (size_t b = a + 1; b < ends.size(); ++b)
        spread = std::max(spread, (ends[a] - ends[b]).norm());
    }
    // Largest branch divergence over the horizon, and where the plan leaves the shared prefix.
    double max_gap = 0.0;
    for (int i = 0; i <= N; ++i) {
      for (int a = 0; a < plan.num_branches(); ++a) {
        for (int b = a + 1; b < plan.num_branches(); ++b) {
          const double dx = plan.state(a, i)[StateIndex::kX] - plan.state(b, i)[StateIndex::kX];
          const double dy = plan.state(a, i)[StateIndex::kY] - plan.state(b, i)[StateIndex::kY];
          max_gap = std::max(max_gap, std::hypot(dx, dy));
        }
      }
    }
    ++panel;
    place_legend(fig, occupied, 720, map_height(e));
    doc.figure(sc.name + "_plan_" + std::to_string(panel) + ".svg", fig,
               sc.name + " plan at t = " + format_fixed(step.time_s, 1) + " s",
               "Scenario `" + sc.name + "`, replan at t = " + format_fixed(step.time_s, 1) +
                   " s (" + when +
                   "): the shared prefix (support points 0..2k, k = " + std::to_string(k) +
                   ", thick black with markers) and the " + std::to_string(plan.num_branches()) +
                   " maneuver branches in the colour of the group they consider (weights " +
                   weights.str() + "); branch end points " + fixed(spread, 1) +
                   " m apart, largest gap between branches " + fixed(max_gap, 1) +
                   " m. Purple: the Z-plan (full braking) from support point 2k; grey: the path "
                   "executed so far. Produced by `dtmpc report` from " +
                   md_code(r.command) + ".",
               720, map_height(e));
    if (plan.num_branches() < 2) {
      doc.claim(sc.name + ": the plan at t = " + format_fixed(step.time_s, 1) +
                " s has a single branch (expected one per obstacle group).");
    }
    largest_gap = std::max(largest_gap, max_gap);
  }
  if (panel == 0) doc.note(sc.name + ": no solved replan to show.");
  if (panel > 0 && largest_gap < 0.05) {
    doc.claim(sc.name +
              ": the plan branches do not diverge at any of the shown instants "
              "(largest gap " +
              fixed(largest_gap, 2) +
              " m); the paper's appendix figures show "
              "them diverging after the shared prefix.");
  }
}

// ---------------------------------------------------------------------------
// 3. Limited field of view

void fov_section(Document& doc, const std::vector<const RunRecord*>& runs,
                 const std::vector<double>& ranges) {
  std::string& md = doc.md();
  md += "## 3. Limited field of view at a yield intersection\n\n";
  md +=
      "Paper Sec. VII-A, Fig. 8. The ego learns of the intersection when its merge point comes "
      "into sensor range and must then be able to stop before it while the crossing road is "
      "hidden by the buildings. The path axis is the position along the ego route relative to "
      "the merge point (the intersection centre is 0).\n\n";
  const Scenario& sc = runs.front()->scenario;
  double merge = 0.0;
  for (const IntersectionSpec& x : sc.intersections) {
    if (x.kind == IntersectionSpec::Kind::kYield) {
      merge = x.ego_merge_s_m;
      break;
    }
  }
  Figure speed;
  speed.set_title(sc.name + ": speed over path position")
      .set_x_label("s − s_MP", "m")
      .set_y_label("v", "m/s")
      .set_legend(plot::LegendPosition::kBottomLeft);
  Figure map;
  map.set_title(sc.name + ": map")
      .set_x_label("x", "m")
      .set_y_label("y", "m")
      .set_equal_aspect(true);
  Extent extent;
  std::vector<Point> occupied;
  bool first_building = true;
  for (const OccluderSpec& o : sc.occluders) {
    std::vector<Point> p;
    Extent box;
    for (const Eigen::Vector2d& v : o.polygon) {
      p.push_back({v.x(), v.y()});
      extent.add(v.x(), v.y());
      box.add(v.x(), v.y());
    }
    // Points covering the building (its bounding box) for the legend placement.
    for (double x = box.xmin; x <= box.xmax; x += 2.0) {
      for (double y = box.ymin; y <= box.ymax; y += 2.0) occupied.push_back({x, y});
    }
    map.add_polygon(p, {.fill = "#D9D9D9",
                        .stroke = "#7F7F7F",
                        .label = first_building ? "building (occluder)" : ""});
    first_building = false;
  }
  for (const RouteSpec& rs : sc.routes) {
    Series s{.label = "route " + rs.id, .color = "#AAAAAA", .width = 1.0, .dashed = true};
    for (const Eigen::Vector2d& v : rs.route->vertices()) {
      s.x.push_back(v.x());
      s.y.push_back(v.y());
      extent.add(v.x(), v.y());
      occupied.push_back({v.x(), v.y()});
    }
    map.add_line(std::move(s));
  }
  Table t({"sensor range [m]", "yield first active at s − s_MP [m]", "max decel [m/s²]",
           "min speed [m/s]", "speed at s_MP [m/s]", "peak speed after s_MP [m/s]",
           "at s − s_MP [m]", "collisions"});
  std::vector<double> decels;
  std::vector<double> first_seen;
  bool marker_in_legend = false;
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunRecord& r = *runs[i];
    const std::string color(plot::palette_color(i));
    const std::string label = plot::format_number(ranges[i], 4) + " m";
    Series s{.label = label, .color = color, .width = 2.0};
    s.x.push_back(r.scenario.ego.s_m - merge);
    s.y.push_back(r.scenario.ego.speed_mps);
    double v_at_mp = kNaN, peak = -1.0, peak_at = kNaN;
    double prev_x = s.x.back(), prev_v = s.y.back();
    for (const Tick& k : r.result.ticks) {
      const double x = k.s_m - merge;
      const double v = k.ego[StateIndex::kV];
      if (prev_x < 0.0 && x >= 0.0) {
        v_at_mp = prev_v + (v - prev_v) * (0.0 - prev_x) / std::max(1e-9, x - prev_x);
      }
      if (x >= 0.0 && v > peak) {
        peak = v;
        peak_at = x;
      }
      s.x.push_back(x);
      s.y.push_back(v);
      prev_x = x;
      prev_v = v;
    }
    speed.add_line(std::move(s));
    // Where the yield constraint (the intersection) first became active.
    double first = kNaN;
    for (const PlannerStep& p : r.result.steps) {
      if (p.scene.yield_stop_s && !p.x0.empty()) {
        const double s0 = p.x0.back();
        first = s0 - merge;
        speed.add_line({.label = marker_in_legend ? "" : "yield constraint first active",
                        .x = {first},
                        .y = {p.x0[StateIndex::kV]},
                        .color = std::string(plot::okabe_ito::kBlack),
                        .width = 1.0,
                        .markers = true});
        const Eigen::Vector2d at =
            r.scenario.route(r.scenario.ego.route).route->frenet_to_cartesian(s0, 0.0);
        map.add_circle(at.x(), at.y(), 1.5, {.fill = color, .stroke = "#000000"});
        marker_in_legend = true;
        break;
      }
    }
    first_seen.push_back(first);
    std::vector<double> px, py;
    executed_path(r, &px, &py);
    map.add_line({.label = "path, range " + label, .x = px, .y = py, .color = color, .width = 2.0});
    const RunSummary& sum = r.result.summary;
    decels.push_back(sum.max_decel_mps2);
    t.add_row({plot::format_number(ranges[i], 4), fixed(first, 1), fixed(sum.max_decel_mps2, 2),
               fixed(sum.min_speed_mps, 2), fixed(v_at_mp, 2), peak >= 0.0 ? fixed(peak, 2) : "—",
               fixed(peak_at, 1), std::to_string(sum.collisions)});
  }
  speed.add_vertical_line(0.0, "intersection centre");
  const Eigen::Vector2d mp = sc.route(sc.ego.route).route->frenet_to_cartesian(merge, 0.0);
  map.add_circle(
      mp.x(), mp.y(), 1.0,
      {.fill = "#FFFFFF", .stroke = "#000000", .stroke_width = 2.0, .label = "merge point"});
  doc.figure("limited_fov_speed.svg", speed, "limited_fov_intersection speed over path",
             "Executed speed over the path position relative to the merge point for four "
             "sensor ranges (paper Fig. 8, right); dots: where the yield constraint first became "
             "active. All runs cover the same time (" +
                 plot::format_number(duration_of(*runs.front()), 4) +
                 " s). Scenario `limited_fov_intersection`; produced by `dtmpc report` from " +
                 run_list(runs) + ".");
  place_legend(map, occupied, 720, map_height(extent));
  doc.figure("limited_fov_map.svg", map, "limited_fov_intersection map",
             "Map of `limited_fov_intersection` (paper Fig. 8, left): buildings, routes, the "
             "executed paths for each sensor range and where each run's yield constraint became "
             "active (filled dots); the white dot is the merge point. Same runs as the previous "
             "figure.",
             720, map_height(extent));
  md += t.to_markdown() + "\n";
  for (size_t i = 1; i < decels.size(); ++i) {
    if (decels[i] > decels[i - 1] + 0.05) {
      doc.claim(
          "limited_fov_intersection: max deceleration does not fall with the sensor "
          "range (" +
          plot::format_number(ranges[i - 1], 4) + " m: " + fixed(decels[i - 1], 2) + " m/s², " +
          plot::format_number(ranges[i], 4) + " m: " + fixed(decels[i], 2) +
          " m/s²); the paper reports harsher braking for shorter ranges.");
      break;
    }
  }
  for (size_t i = 0; i < first_seen.size(); ++i) {
    if (std::isnan(first_seen[i]) && runs[i]->result.ticks.size() > 0 &&
        runs[i]->result.ticks.back().s_m > merge) {
      doc.claim("limited_fov_intersection, range " + plot::format_number(ranges[i], 4) +
                " m: the ego passed the merge point without the yield constraint ever active.");
    }
  }
}

// ---------------------------------------------------------------------------
// 4. Right-of-way intersection with a rule-violating vehicle

/// A shaded band over the time intervals [t_i, t_{i+1}) of the steps where
/// `active(step)` holds, spanning [lo, hi].
plot::Band step_band(const RunResult& run, const std::function<bool(const PlannerStep&)>& active,
                     double lo, double hi, const std::string& label, const std::string& color) {
  plot::Band b{.label = label, .color = color, .opacity = 0.18};
  const double end = run.config.loop.duration_s;
  bool open = false;
  for (size_t i = 0; i < run.steps.size(); ++i) {
    const double t0 = run.steps[i].time_s;
    const double t1 = i + 1 < run.steps.size() ? run.steps[i + 1].time_s : end;
    if (active(run.steps[i])) {
      if (!open) {
        b.x.push_back(t0);
        b.lower.push_back(lo);
        b.upper.push_back(hi);
      }
      b.x.push_back(t1);
      b.lower.push_back(lo);
      b.upper.push_back(hi);
      open = true;
    } else if (open) {
      b.x.push_back(kNaN);
      b.lower.push_back(kNaN);
      b.upper.push_back(kNaN);
      open = false;
    }
  }
  return b;
}

double yield_weight(const PlannerStep& p) {
  for (const ManeuverBranch& b : p.scene.maneuvers) {
    if (b.name == "yield") return b.weight;
  }
  return 0.0;
}

double crossing_probability(const PlannerStep& p) {
  if (p.decision.crossing_probability.empty()) return kNaN;
  return *std::max_element(p.decision.crossing_probability.begin(),
                           p.decision.crossing_probability.end());
}

void t_intersection_section(Document& doc, const RunRecord& dt, const RunRecord& cv) {
  std::string& md = doc.md();
  md += "## 4. Right-of-way intersection with a rule-violating vehicle\n\n";
  md +=
      "Paper Sec. VII-D. The ego has the right of way; a vehicle on the side road approaches "
      "too fast to stop comfortably at its stop line and brakes at the last moment. The "
      "crossing probability P from F_DT weights the yield branch (w = P) against the go "
      "branch; while P exceeds the threshold the stop constraint before the merge point "
      "(eq:chance_constraints_braking_MP_general) stays active.\n\n";
  const auto active = [](const PlannerStep& p) { return p.scene.yield_stop_s.has_value(); };
  const double D = std::max(duration_of(dt), duration_of(cv));
  const double v_top = std::ceil(std::max(max_speed(dt), max_speed(cv)) + 1.0);
  Figure speed;
  speed.set_title(dt.scenario.name + ": ego speed")
      .set_x_label("t", "s")
      .set_y_label("v", "m/s")
      .set_x_range(0.0, D)
      .set_y_range(0.0, v_top)
      .set_legend(plot::LegendPosition::kBottomLeft);
  speed.add_band(step_band(dt.result, active, 0.0, v_top, "yield constraint active (DT-MPC)",
                           std::string(plot::okabe_ito::kOrange)));
  for (const RunRecord* r : {&dt, &cv}) {
    Series s{.label = planner_label(*r),
             .color = planner_color(*r),
             .width = 2.0,
             .dashed = is_conventional(*r)};
    speed_over_time(*r, &s.x, &s.y);
    speed.add_line(std::move(s));
  }
  Figure weights;
  weights.set_title(dt.scenario.name + ": crossing probability and yield weight (DT-MPC)")
      .set_x_label("t", "s")
      .set_y_label("probability / weight")
      .set_x_range(0.0, D)
      .set_y_range(0.0, 1.05)
      .set_legend(plot::LegendPosition::kTopRight);
  weights.add_band(step_band(dt.result, active, 0.0, 1.05, "yield constraint active",
                             std::string(plot::okabe_ito::kOrange)));
  Series p{.label = "crossing probability P",
           .color = std::string(plot::okabe_ito::kReddishPurple),
           .width = 2.0,
           .markers = true};
  Series w{.label = "weight of the yield branch",
           .color = std::string(plot::okabe_ito::kBluishGreen),
           .width = 2.0,
           .dashed = true};
  int active_steps = 0;
  double first_active = kNaN, last_active = kNaN;
  for (const PlannerStep& step : dt.result.steps) {
    p.x.push_back(step.time_s);
    p.y.push_back(crossing_probability(step));
    w.x.push_back(step.time_s);
    w.y.push_back(yield_weight(step));
    if (active(step)) {
      ++active_steps;
      if (std::isnan(first_active)) first_active = step.time_s;
      last_active = step.time_s;
    }
  }
  weights.add_horizontal_line(dt.result.config.decision.crossing_stop_threshold, "stop threshold",
                              {.color = "#888888"});
  weights.add_line(std::move(p));
  weights.add_line(std::move(w));
  const std::string caption_runs = run_list({&dt, &cv});
  doc.figure("t_intersection_speed.svg", speed, "t_intersection_rule_violation speed",
             "Ego speed of DT-MPC and the conventional planner; shaded: replans of DT-MPC in "
             "which the yield constraint (stop before the merge point) was active. Scenario "
             "`t_intersection_rule_violation`; produced by `dtmpc report` from " +
                 caption_runs + ".");
  doc.figure("t_intersection_weights.svg", weights, "t_intersection_rule_violation weights",
             "Crossing probability P of the side-road vehicle (gaps: no crossing decision, e.g. "
             "after the ego passed the merge point) and the weight of the yield branch per "
             "replan of DT-MPC (0 when the branch is pruned), with the yield constraint shaded. "
             "Scenario `t_intersection_rule_violation`; produced by `dtmpc report` from " +
                 md_code(dt.command) + ".");
  Table t({"planner", "yield active [s]", "max decel [m/s²]", "min speed [m/s]",
           "final speed [m/s]", "min true gap [m]", "collisions"});
  for (const RunRecord* r : {&dt, &cv}) {
    int n = 0;
    for (const PlannerStep& s : r->result.steps) n += active(s) ? 1 : 0;
    const double t_pin = r->result.config.ocp.pinned_steps * r->result.config.ocp.sample_time_s;
    const RunSummary& s = r->result.summary;
    t.add_row({planner_label(*r), fixed(n * t_pin, 1), fixed(s.max_decel_mps2, 2),
               fixed(s.min_speed_mps, 2), fixed(s.final_speed_mps, 2), fixed(s.min_true_gap_m, 2),
               std::to_string(s.collisions)});
  }
  md += t.to_markdown() + "\n";
  if (active_steps == 0) {
    doc.claim(
        "t_intersection_rule_violation: DT-MPC's yield constraint was never active; the "
        "paper keeps it until the oncoming vehicle is seen to yield.");
  } else {
    md += "DT-MPC kept the yield constraint from t = " + fixed(first_active, 1) +
          " s to t = " + fixed(last_active, 1) + " s.\n\n";
  }
}

// ---------------------------------------------------------------------------
// 5. Replanning times

const char* const kTable2Models[] = {"point_mass", "kinematic", "linear_kinematic", "dynamic"};
const char* const kTable2ModelNames[] = {"Point Mass", "Kinematic", "Linear Kin.", "Dynamic"};
const char* const kTable2Scenarios[] = {"s_shape_free", "s_shape_two_groups",
                                        "corner_180_two_groups"};
const char* const kTable2ScenarioNames[] = {"S-Shaped (free)", "S-Shaped", "180° Corner"};

const BenchRow* find_table2(const std::vector<BenchRow>& rows, const std::string& model,
                            const std::string& scenario) {
  for (const BenchRow& r : rows) {
    if (r.bench.label == "table2" && r.bench.model == model && r.bench.scenario == scenario) {
      return &r;
    }
  }
  return nullptr;
}

double number_at(const nlohmann::json& row, size_t i, const char* key) {
  if (!row.contains(key)) {
    throw std::runtime_error("rows[" + std::to_string(i) + "]: missing key \"" + key + "\"");
  }
  const nlohmann::json& v = row.at(key);
  if (!v.is_number()) {
    throw std::runtime_error("rows[" + std::to_string(i) + "]/" + key +
                             ": expected a number, got " + v.type_name());
  }
  return v.get<double>();
}

int int_at(const nlohmann::json& row, size_t i, const char* key) {
  const double v = number_at(row, i, key);
  if (!row.at(key).is_number_integer()) {
    throw std::runtime_error("rows[" + std::to_string(i) + "]/" + key +
                             ": expected an integer, got " + plot::format_number(v, 17));
  }
  return row.at(key).get<int>();
}

std::string string_at(const nlohmann::json& row, size_t i, const char* key) {
  if (!row.contains(key)) {
    throw std::runtime_error("rows[" + std::to_string(i) + "]: missing key \"" + key + "\"");
  }
  const nlohmann::json& v = row.at(key);
  if (!v.is_string()) {
    throw std::runtime_error("rows[" + std::to_string(i) + "]/" + key +
                             ": expected a string, got " + v.type_name());
  }
  return v.get<std::string>();
}

void bench_section(Document& doc, const ReportOptions& options, const std::vector<BenchRow>& rows,
                   const std::string& source, const std::string& build) {
  std::string& md = doc.md();
  md += "## 5. Replanning times (Table II analogue)\n\n";
  if (options.skip_bench) {
    md +=
        "Not produced in this report (`--skip-bench`). To include it, run the benchmark on an "
        "otherwise idle machine and regenerate:\n\n"
        "```sh\n"
        "dtmpc bench --json bench.json      # minutes; Table II and scaling rows\n"
        "dtmpc report --bench-json bench.json\n"
        "```\n\n"
        "or run `dtmpc report` without `--skip-bench` to benchmark as part of the report.\n\n";
    return;
  }
  md +=
      "Warm replanning times per closed-loop replan (the first, cold solve excluded), "
      "measured on this machine: " +
      source +
      ". Wall clock including scene and NLP setup; quote medians and compare with "
      "care on a shared machine.\n\n";
  md += table2_markdown(rows) + "\n";
  md +=
      "The paper's values for comparison (Intel i7-4710MQ, CppAD / Ipopt; avg / max ms): point "
      "mass 21.25 / 23.16, 50.78 / 75.21, 57.68 / 91.86; kinematic 26.73 / 39.95, 53.38 / "
      "91.76, 56.82 / 83.66; linear kinematic 27.08 / 33.55, 67.37 / 759.09, 69.19 / 183.52; "
      "dynamic 57.91 / 85.95, 115.84 / 194.49, 123.24 / 184.21.\n\n";
  const std::string scaling = scaling_markdown(rows);
  if (!scaling.empty()) {
    md +=
        "Scaling rows (kinematic model): horizon length N on `s_shape_two_groups` and number "
        "of parked cars on the `s_shape_free` road.\n\n" +
        scaling + "\n";
  }
  if (!build.empty()) {
    md += "Build of the benchmarked binary:\n\n```\n" + build + (build.back() == '\n' ? "" : "\n") +
          "```\n\n";
  }
  for (const BenchRow& r : rows) {
    if (r.failures > 0 || r.collisions > 0) {
      doc.note("bench " + r.bench.label + " " + r.bench.scenario + " " + r.bench.model +
               " N=" + std::to_string(r.bench.num_steps) + ": " + std::to_string(r.failures) +
               " failed replans, " + std::to_string(r.collisions) + " collisions.");
    }
  }
}

std::string today_utc() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

std::string run_summary_table(const std::vector<const RunRecord*>& runs) {
  Table t(
      {"run", "collisions", "min true gap [m]", "min chance margin [m]", "max decel [m/s²]",
       "replans", "solver failures", "fallback ticks", "median solve [ms]",
       "replans over " +
           (runs.empty() ? std::string("budget")
                         : plot::format_number(1e3 * runs.front()->realtime_budget_s, 4) + " ms"),
       "wall [s]"});
  for (const RunRecord* r : runs) {
    const RunSummary& s = r->result.summary;
    t.add_row({md_code(r->command), std::to_string(s.collisions), fixed(s.min_true_gap_m, 2),
               fixed(s.min_chance_margin_m, 2), fixed(s.max_decel_mps2, 2),
               std::to_string(s.replans), std::to_string(s.solver_failures),
               std::to_string(s.fallback_steps), fixed(s.solve_ms_median, 1),
               std::to_string(r->over_realtime_budget), fixed(r->wall_time_s, 1)});
  }
  return t.to_markdown();
}

/// Relative path from `from_dir` to `to` ('/' separated, ending in '/' for
/// directories), for links in results.md.
std::string relative_link(const fs::path& to, const fs::path& from_dir) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(fs::absolute(to), ec);
  const fs::path b = fs::weakly_canonical(fs::absolute(from_dir), ec);
  std::string rel = a.lexically_relative(b).generic_string();
  if (rel.empty() || rel == ".") return "";
  return rel + "/";
}

}  // namespace

// ===========================================================================
// Public: equation labels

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

// ===========================================================================
// Public: bench tables

std::vector<BenchRow> bench_rows_from_json(const nlohmann::json& document) {
  if (!document.is_object() || !document.contains("rows")) {
    throw std::runtime_error("expected an object with \"rows\" (as `dtmpc bench --json` writes)");
  }
  const nlohmann::json& rows = document.at("rows");
  if (!rows.is_array()) throw std::runtime_error("\"rows\" is not an array");
  std::vector<BenchRow> out;
  for (size_t i = 0; i < rows.size(); ++i) {
    const nlohmann::json& j = rows[i];
    if (!j.is_object()) throw std::runtime_error("rows[" + std::to_string(i) + "]: not an object");
    BenchRow r;
    r.bench.label = string_at(j, i, "label");
    r.bench.scenario = string_at(j, i, "scenario");
    r.bench.model = string_at(j, i, "model");
    r.bench.solver = string_at(j, i, "solver");
    r.bench.num_steps = int_at(j, i, "N");
    r.objects = int_at(j, i, "objects");
    r.replans = int_at(j, i, "replans");
    r.variables = int_at(j, i, "variables");
    r.constraints = int_at(j, i, "constraints");
    r.median_ms = number_at(j, i, "median_ms");
    r.avg_ms = number_at(j, i, "avg_ms");
    r.p95_ms = number_at(j, i, "p95_ms");
    r.max_ms = number_at(j, i, "max_ms");
    r.cold_ms = number_at(j, i, "cold_ms");
    r.iterations_median = number_at(j, i, "iterations_median");
    r.derivative_share = number_at(j, i, "derivative_share");
    r.function_share = number_at(j, i, "function_share");
    r.linear_solver_share = number_at(j, i, "linear_solver_share");
    r.kkt_factorizations_per_iteration = number_at(j, i, "kkt_factorizations_per_iteration");
    r.kkt_solves_per_iteration = number_at(j, i, "kkt_solves_per_iteration");
    r.over_t_pin = int_at(j, i, "over_t_pin");
    r.failures = int_at(j, i, "failures");
    r.collisions = int_at(j, i, "collisions");
    out.push_back(std::move(r));
  }
  return out;
}

std::string table2_markdown(const std::vector<BenchRow>& rows) {
  if (std::none_of(rows.begin(), rows.end(),
                   [](const BenchRow& r) { return r.bench.label == "table2"; })) {
    return "No Table II rows (label `table2`) in the benchmark data; `dtmpc bench` without "
           "`--only scaling` produces them.\n";
  }
  std::vector<std::string> head = {"Model"};
  std::vector<std::string> head2 = {"Model"};
  for (const char* s : kTable2ScenarioNames) {
    head.push_back(std::string(s) + " avg");
    head.push_back(std::string(s) + " max");
    head2.push_back(std::string(s) + " median");
    head2.push_back(std::string(s) + " iters");
  }
  Table times(head), medians(head2);
  for (size_t m = 0; m < std::size(kTable2Models); ++m) {
    std::vector<std::string> a = {kTable2ModelNames[m]}, b = {kTable2ModelNames[m]};
    for (const char* sc : kTable2Scenarios) {
      const BenchRow* r = find_table2(rows, kTable2Models[m], sc);
      a.push_back(r ? fixed(r->avg_ms, 2) : "—");
      a.push_back(r ? fixed(r->max_ms, 2) : "—");
      b.push_back(r ? fixed(r->median_ms, 2) : "—");
      b.push_back(r ? fixed(r->iterations_median, 0) : "—");
    }
    times.add_row(a);
    medians.add_row(b);
  }
  std::string md = "Solver times [ms] per warm replan (paper layout):\n\n" + times.to_markdown();
  md += "\nMedians [ms] and median Ipopt iterations of the same runs:\n\n" + medians.to_markdown();
  // Detail: failures, replans over t_pin and time shares.
  Table detail({"scenario", "model", "N", "variables", "replans", "cold [ms]", "p95 [ms]",
                "> t_pin", "failures", "deriv %", "MUMPS %"});
  for (const BenchRow& r : rows) {
    if (r.bench.label != "table2") continue;
    detail.add_row({r.bench.scenario, r.bench.model, std::to_string(r.bench.num_steps),
                    std::to_string(r.variables), std::to_string(r.replans), fixed(r.cold_ms, 1),
                    fixed(r.p95_ms, 1), std::to_string(r.over_t_pin), std::to_string(r.failures),
                    percent(r.derivative_share), percent(r.linear_solver_share)});
  }
  if (detail.rows() > 0) {
    md +=
        "\nPer case: NLP size, cold solve, replans slower than t_pin = k t_s, failed replans "
        "and the share of the solve time in derivative callbacks and in MUMPS:\n\n" +
        detail.to_markdown();
  }
  return md;
}

std::string scaling_markdown(const std::vector<BenchRow>& rows) {
  Table t({"case", "scenario", "N", "objects", "variables", "constraints", "median [ms]",
           "avg [ms]", "max [ms]", "iters", "> t_pin", "failures"});
  for (const BenchRow& r : rows) {
    if (r.bench.label == "table2") continue;
    t.add_row({r.bench.label, r.bench.scenario, std::to_string(r.bench.num_steps),
               std::to_string(r.objects), std::to_string(r.variables),
               std::to_string(r.constraints), fixed(r.median_ms, 1), fixed(r.avg_ms, 1),
               fixed(r.max_ms, 1), fixed(r.iterations_median, 0), std::to_string(r.over_t_pin),
               std::to_string(r.failures)});
  }
  return t.rows() == 0 ? std::string() : t.to_markdown();
}

// ===========================================================================
// Public: the report

ReportSummary generate_report(const ReportOptions& options, const ReportProgress& progress) {
  if (options.source_dir.empty()) {
    throw std::invalid_argument("report: source_dir (the tree with include/dtmpc) is required");
  }
  if (options.skip_bench && !options.bench_json.empty()) {
    throw std::invalid_argument("report: skip_bench and bench_json exclude each other");
  }
  const auto t_start = std::chrono::steady_clock::now();
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };

  // Everything that can fail cheaply first: equation scan, bench file, paper,
  // and the output directories.
  const std::vector<EquationRef> equations = scan_equation_labels(options.source_dir);
  std::vector<std::string> paper_labels;
  if (!options.paper_tex.empty()) {
    std::ifstream in(options.paper_tex, std::ios::binary);
    if (!in) throw std::runtime_error("report: cannot read the paper " + options.paper_tex);
    std::ostringstream text;
    text << in.rdbuf();
    paper_labels = paper_equation_labels(text.str());
  }
  std::vector<BenchRow> bench_rows;
  std::string bench_source, bench_build;
  if (!options.bench_json.empty()) {
    const nlohmann::json doc = read_json_file(options.bench_json);
    try {
      bench_rows = bench_rows_from_json(doc);
    } catch (const std::exception& e) {
      throw std::runtime_error(options.bench_json + ": " + e.what());
    }
    if (doc.contains("build") && doc.at("build").is_string()) {
      bench_build = doc.at("build").get<std::string>();
    }
    bench_source = "rows read from " + md_code(options.bench_json) + " (written by " +
                   md_code("dtmpc bench --json") + ")";
  }
  const fs::path out_dir(options.out_dir);
  const fs::path fig_dir = out_dir / "figures";
  {
    std::error_code ec;
    fs::create_directories(fig_dir, ec);
    if (ec || !fs::is_directory(fig_dir)) {
      throw std::runtime_error("report: cannot create " + fig_dir.string() +
                               (ec ? ": " + ec.message() : ""));
    }
  }

  // The runs.
  const std::vector<double> ranges = {20.0, 30.0, 50.0, 70.0};
  const int total_runs = 4 + 2 + static_cast<int>(ranges.size()) + 2;
  Runner runner(options, progress, total_runs);
  const std::string dt = "loop.planner=dt";
  const std::string cv = "loop.planner=conventional";
  std::vector<RunSpec> specs = {{"phantom_cleared", {dt}},    {"phantom_cleared", {cv}},
                                {"phantom_persistent", {dt}}, {"phantom_persistent", {cv}},
                                {"s_shape_two_groups", {dt}}, {"corner_180_two_groups", {dt}}};
  for (double r : ranges) {
    specs.push_back(
        {"limited_fov_intersection", {dt, "sensor.range_m=" + plot::format_number(r, 6)}});
  }
  specs.push_back({"t_intersection_rule_violation", {dt}});
  specs.push_back({"t_intersection_rule_violation", {cv}});
  // Every scenario (and defaults.json) is read before the first run, so all
  // runs of one report share one configuration even if the files change.
  std::vector<RunRecord> records;
  for (const RunSpec& spec : specs) records.push_back(runner.prepare(spec));
  for (RunRecord& r : records) runner.execute(r);
  const RunRecord& dt_cleared = records[0];
  const RunRecord& cv_cleared = records[1];
  const RunRecord& dt_persistent = records[2];
  const RunRecord& cv_persistent = records[3];
  const RunRecord& s_shape = records[4];
  const RunRecord& corner = records[5];
  std::vector<const RunRecord*> fov;
  for (size_t i = 0; i < ranges.size(); ++i) fov.push_back(&records[6 + i]);
  const RunRecord& dt_t = records[6 + ranges.size()];
  const RunRecord& cv_t = records[7 + ranges.size()];

  // The benchmark.
  if (!options.skip_bench && options.bench_json.empty()) {
    std::vector<BenchCase> cases = default_bench_cases();
    for (size_t i = 0; i < cases.size(); ++i) {
      BenchCase c = cases[i];
      if (options.quick) c.duration_s = ReportOptions::kQuickBenchDuration;
      say("[bench " + std::to_string(i + 1) + "/" + std::to_string(cases.size()) + "] " + c.label +
          " " + c.scenario + " " + c.model + " N=" + std::to_string(c.num_steps) +
          (c.objects >= 0 ? " objects=" + std::to_string(c.objects) : "") + " ...");
      bench_rows.push_back(run_bench_case(c));
      say("      median " + format_fixed(bench_rows.back().median_ms, 1) + " ms, max " +
          format_fixed(bench_rows.back().max_ms, 1) + " ms");
    }
    bench_source =
        "run by this report (`dtmpc bench` equivalent" +
        std::string(options.quick
                        ? ", quick: " + plot::format_number(ReportOptions::kQuickBenchDuration, 3) +
                              " s per case"
                        : "") +
        ")";
    bench_build = build_info();
  }

  // The document.
  Document doc(options.quick);
  phantom_section(doc, dt_cleared, cv_cleared, dt_persistent, cv_persistent);
  doc.md() += "## 2. Postponing decisions: two groups of uncertain obstacles\n\n";
  doc.md() +=
      "Paper Sec. VII-B, appendix Figs. 10-11. Only group_a exists; the perception "
      "reports every obstacle with existence 0.5, so F_DT weights one branch per group "
      "equally. All obstacles are in g_crc on the shared prefix 0..2k, after which each "
      "branch considers only its own group.\n\n";
  obstacle_section(doc, s_shape, "paper Fig. 10");
  obstacle_section(doc, corner, "paper Fig. 11");
  fov_section(doc, fov, ranges);
  t_intersection_section(doc, dt_t, cv_t);
  bench_section(doc, options, bench_rows, bench_source, bench_build);
  doc.md() += "## 6. Paper equations in the code\n\n";
  doc.md() +=
      "Generated by scanning the doc comments of `include/dtmpc/**/*.h` for paper labels "
      "(`eq:...`, `equ:...`, `Lemma N`); each row names the declaration that follows the "
      "comment.\n\n";
  doc.md() += equation_map_markdown(equations, relative_link(fs::path(options.source_dir), out_dir),
                                    paper_labels);

  std::vector<const RunRecord*> all;
  for (const RunRecord& r : records) all.push_back(&r);
  ReportSummary summary;
  int over_budget = 0, replans = 0;
  for (const RunRecord* r : all) {
    over_budget += r->over_realtime_budget;
    replans += r->result.summary.replans;
  }
  if (over_budget > 0 && options.time_budget_s > 0.0) {
    doc.note(std::to_string(over_budget) + " of " + std::to_string(replans) +
             " replans took longer than the scenarios' real-time budget (" +
             plot::format_number(1e3 * dt_cleared.realtime_budget_s, 4) +
             " ms) on this machine; with that budget (`--time-budget 0`) they would have been "
             "rejected and the vehicle would have braked on its Z-plan instead.");
  }
  for (const RunRecord* r : all) {
    const RunSummary& s = r->result.summary;
    summary.runs.push_back({r->command, s.collisions, s.solver_failures, s.fallback_steps,
                            s.min_true_gap_m, s.min_chance_margin_m, s.max_decel_mps2,
                            s.solve_ms_median, r->over_realtime_budget, r->wall_time_s});
    if (s.collisions > 0) {
      doc.note(md_code(r->command) + ": " + std::to_string(s.collisions) + " collision(s).");
    }
    if (s.collisions == 0 && s.min_true_gap_m < ReportOptions::kNearMissGap) {
      doc.note(md_code(r->command) + ": near miss, the ego came within " +
               fixed(s.min_true_gap_m, 2) + " m of a real agent.");
    }
    if (s.min_chance_margin_m < -0.01) {
      doc.note(md_code(r->command) +
               ": an accepted plan violated a chance constraint on its "
               "committed segment (min margin " +
               fixed(s.min_chance_margin_m, 2) + " m; the slack of the exact penalty was used).");
    }
    if (s.solver_failures > 0 || s.fallback_steps > 0) {
      doc.note(md_code(r->command) + ": " + std::to_string(s.solver_failures) +
               " failed replans, " + std::to_string(s.fallback_steps) + " ticks on the Z-plan.");
    }
  }

  std::string md;
  md += "# dtmpc results\n\n";
  md += "<!-- Generated by `dtmpc report`; do not edit by hand: rerun it instead. -->\n\n";
  md += "Generated by " + md_code(options.command_line) + " on " + today_utc() + " with dtmpc " +
        kVersion + ". Every figure comes from closed-loop runs of the shipped scenarios " +
        "(perception noise, scripted agents, replanning every k steps); the caption of each gives "
        "the equivalent `dtmpc run` command. Planner model " +
        md_code(std::string(to_string(dt_cleared.result.config.loop.planner_model))) + ", solver " +
        md_code(dt_cleared.result.config.loop.solver) +
        ", t_s = " + plot::format_number(dt_cleared.result.config.ocp.sample_time_s, 3) +
        " s, N = " + std::to_string(dt_cleared.result.config.ocp.num_steps) + ".\n\n";
  if (options.time_budget_s > 0.0) {
    md += "The runs use a replanning budget of " + plot::format_number(options.time_budget_s, 4) +
          " s (`--set solver.time_budget_s`) instead of the scenarios' real-time " +
          plot::format_number(1e3 * dt_cleared.realtime_budget_s, 4) +
          " ms, so that the load of the machine does not change the figures (a replan over the "
          "budget is rejected and the vehicle brakes on its Z-plan); the table of all runs at "
          "the end counts the replans that exceeded the real-time budget.\n\n";
  }
  if (options.quick) {
    md += "> **Quick report** (`--quick`): every run is cut to at most " +
          plot::format_number(ReportOptions::kQuickDuration, 3) +
          " s of simulated time, so the curves end early. Rerun without `--quick` for the full "
          "document.\n\n";
  }
  md += "## Observations\n\n";
  if (doc.notes().empty()) {
    md +=
        "No anomalies were detected: no collisions, no failed replans and the qualitative "
        "checks against the paper hold.\n\n";
  } else {
    md += "Automatic checks against the paper's qualitative claims and the runs' health:\n\n";
    for (const std::string& n : doc.notes()) md += "- " + n + "\n";
    md += "\n";
  }
  md += doc.md();
  md += "## All runs\n\n" + run_summary_table(all) + "\n";
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  md += "Report generated in " + format_fixed(elapsed, 0) + " s.\n";

  // Write: figures first, results.md last.
  for (const FigureFile& f : doc.figures()) {
    const fs::path p = fig_dir / f.name;
    plot::write_svg_atomically(p.string(), f.svg);
    summary.files.push_back(p.string());
  }
  const fs::path results = out_dir / "results.md";
  write_file_atomically(results.string(), md);
  summary.files.push_back(results.string());
  summary.bench_rows = static_cast<int>(bench_rows.size());
  summary.notes = doc.notes();
  summary.wall_time_s = elapsed;
  say("wrote " + std::to_string(doc.figures().size()) + " figures and " + results.string());
  return summary;
}

}  // namespace dtmpc
