// Tests of `dtmpc report` (include/dtmpc/results/): the equation-label
// scanner on the real headers and on synthetic text, the bench JSON reader and
// tables, and a quick report into a temporary directory whose figures must
// exist and be well-formed SVG.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dtmpc/results/bench_tables.h"
#include "dtmpc/results/equation_map.h"
#include "dtmpc/results/generate_report.h"

#include "test_util/xml_check.h"
#include <unistd.h>

#ifndef DTMPC_SOURCE_DIR
#error "DTMPC_SOURCE_DIR must name the source tree"
#endif

namespace dtmpc {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string line_of(const fs::path& p, int line) {
  std::ifstream in(p);
  std::string l;
  for (int i = 0; i < line && std::getline(in, l); ++i) {
  }
  return l;
}

const EquationRef* find_ref(const std::vector<EquationRef>& refs, const std::string& label,
                            const std::string& name) {
  for (const EquationRef& r : refs) {
    if (r.label == label && r.name == name) return &r;
  }
  return nullptr;
}

/// A fresh directory below the system temp directory, removed at the end.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    path_ = fs::temp_directory_path() / ("dtmpc_report_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// ---------------------------------------------------------------------------
// Labels

TEST(EquationLabels, FindsEquationsAndLemmas) {
  EXPECT_EQ(
      equation_labels_in("eq:braking_dist — F = v^2 / (2 a), see equ:decision_theoretic_opt_probl"),
      (std::vector<std::string>{"eq:braking_dist", "equ:decision_theoretic_opt_probl"}));
  EXPECT_EQ(equation_labels_in("Gaussian stop position (Lemma 1-2)."),
            (std::vector<std::string>{"Lemma 1", "Lemma 2"}));
  EXPECT_EQ(equation_labels_in("(Lemma 1 and Lemma 2): noise"),
            (std::vector<std::string>{"Lemma 1", "Lemma 2"}));
  EXPECT_EQ(equation_labels_in("Lemma 2 — variance; again Lemma 2 and eq:x"),
            (std::vector<std::string>{"Lemma 2", "eq:x"}));
  // Not labels: part of a longer word, or no name.
  EXPECT_TRUE(equation_labels_in("seq:abc, freq: 3, eq: nothing, Lemmas").empty());
}

TEST(EquationLabels, PaperLabelsAndLemmasInOrder) {
  const std::string tex =
      "\\begin{equation} \\label{eq:projection} x \\end{equation}\n"
      "\\begin{lemma} a \\end{lemma}\n\\label{fig:not_an_equation}\n"
      "\\begin{subequations} \\label{eq:mpcc_error} \\end{subequations}\n"
      "\\begin{lemma} b \\end{lemma}\n\\label{equ:decision_theoretic_opt_probl}\n";
  EXPECT_EQ(paper_equation_labels(tex),
            (std::vector<std::string>{"eq:projection", "Lemma 1", "eq:mpcc_error", "Lemma 2",
                                      "equ:decision_theoretic_opt_probl"}));
}

// ---------------------------------------------------------------------------
// Scanner on synthetic text

TEST(EquationScanner, AttachesDocCommentsToTheFollowingDeclaration) {
  const std::string text = R"(#pragma once
// Header comment citing eq:file_level.

namespace dtmpc {

/// eq:free — a free template function.
template <typename T>
T free_function(const T& v, const T& a) {
  return v;
}

/// A type for eq:a_type.
struct Outer {
  /// eq:member_fn — a member function.
  double member_fn(int x) const { return x; }
  double s_m = 0.0, d_m = 0.0;  ///< eq:two_fields
  std::array<double, 3> arr{};  ///< eq:array_field
  struct Inner {
    /// Lemma 1-2 — nested.
    static int nested(const std::string& s);
  };
  enum class Kind {
    kA,  ///< eq:enumerator
    kB,
  };
  /// eq:call
  double operator()(double x) const;
};

/// eq:alias
using Alias = std::vector<int>;

/// eq:multi_line
template <typename T,
          typename U>
Eigen::Matrix<T, 2, 1> spread(const T& a,
                              const U& b);

}  // namespace dtmpc
)";
  const std::vector<EquationRef> refs = scan_header_equations(text, "x.h");
  auto expect = [&](const std::string& label, const std::string& name, EquationRef::Kind kind,
                    int line, bool leading) {
    const EquationRef* r = find_ref(refs, label, name);
    ASSERT_NE(r, nullptr) << label << " -> " << name;
    EXPECT_EQ(r->kind, kind) << label;
    EXPECT_EQ(r->line, line) << label;
    EXPECT_EQ(r->leading, leading) << label;
    EXPECT_EQ(r->header, "x.h");
  };
  expect("eq:file_level", "", EquationRef::Kind::kHeaderComment, 2, false);
  expect("eq:free", "free_function", EquationRef::Kind::kFunction, 8, true);
  expect("eq:a_type", "Outer", EquationRef::Kind::kType, 13, false);
  expect("eq:member_fn", "Outer::member_fn", EquationRef::Kind::kFunction, 15, true);
  expect("eq:two_fields", "Outer::s_m, Outer::d_m", EquationRef::Kind::kVariable, 16, true);
  expect("eq:array_field", "Outer::arr", EquationRef::Kind::kVariable, 17, true);
  expect("Lemma 1", "Outer::Inner::nested", EquationRef::Kind::kFunction, 20, true);
  expect("Lemma 2", "Outer::Inner::nested", EquationRef::Kind::kFunction, 20, true);
  expect("eq:enumerator", "Outer::Kind::kA", EquationRef::Kind::kEnumerator, 23, true);
  expect("eq:call", "Outer::operator()", EquationRef::Kind::kFunction, 27, true);
  expect("eq:alias", "Alias", EquationRef::Kind::kAlias, 31, true);
  expect("eq:multi_line", "spread", EquationRef::Kind::kFunction, 36, true);
  EXPECT_EQ(refs.size(), 12u);
}

// ---------------------------------------------------------------------------
// Scanner on the real headers

TEST(EquationScanner, FindsKnownLabelsInTheRealHeaders) {
  const std::vector<EquationRef> refs = scan_equation_labels(DTMPC_SOURCE_DIR);
  ASSERT_FALSE(refs.empty());
  struct Known {
    const char* label;
    const char* name;
    const char* header;
    EquationRef::Kind kind;
  };
  const Known known[] = {
      {"eq:braking_dist", "braking_distance", "include/dtmpc/uncertainty/braking.h",
       EquationRef::Kind::kFunction},
      {"eq:collision_ellipse", "collision_ellipse_distance",
       "include/dtmpc/safety/collision_ellipse.h", EquationRef::Kind::kFunction},
      {"eq:mpcc_error", "mpcc_errors", "include/dtmpc/route/mpcc.h", EquationRef::Kind::kFunction},
      {"eq:mpcc_error_lon", "ContouringErrors::e_lon", "include/dtmpc/route/mpcc.h",
       EquationRef::Kind::kVariable},
      {"eq:frenet2cartesian", "Route::frenet_to_cartesian", "include/dtmpc/route/route.h",
       EquationRef::Kind::kFunction},
      {"eq:projection", "projected_variance", "include/dtmpc/uncertainty/projection.h",
       EquationRef::Kind::kFunction},
      {"Lemma 2", "stop_distance", "include/dtmpc/uncertainty/braking.h",
       EquationRef::Kind::kFunction},
      {"eq:chance_constraints_braking_delta", "follow_drive_chance_constraint",
       "include/dtmpc/safety/chance_constraints.h", EquationRef::Kind::kFunction},
  };
  for (const Known& k : known) {
    const EquationRef* r = find_ref(refs, k.label, k.name);
    ASSERT_NE(r, nullptr) << k.label << " -> " << k.name;
    EXPECT_EQ(r->header, k.header) << k.label;
    EXPECT_EQ(r->kind, k.kind) << k.label;
  }
  EXPECT_TRUE(find_ref(refs, "eq:braking_dist", "braking_distance")->leading);
  // The report's own headers describe the label syntax with placeholders only.
  for (const EquationRef& r : refs) {
    EXPECT_NE(r.header, "include/dtmpc/results/generate_report.h") << r.label << " -> " << r.name;
    EXPECT_NE(r.header, "include/dtmpc/results/equation_map.h") << r.label << " -> " << r.name;
  }
  // Every declaration's line holds (the last component of) its name.
  for (const EquationRef& r : refs) {
    if (r.kind == EquationRef::Kind::kHeaderComment) continue;
    std::string last =
        r.name.substr(r.name.rfind(':') == std::string::npos ? 0 : r.name.rfind(':') + 1);
    last = last.substr(0, last.find(','));
    const std::string line = line_of(fs::path(DTMPC_SOURCE_DIR) / r.header, r.line);
    EXPECT_NE(line.find(last), std::string::npos)
        << r.label << " -> " << r.name << " at " << r.header << ":" << r.line << ": " << line;
  }
  // Sorted by label, then header and line.
  for (size_t i = 1; i < refs.size(); ++i) {
    if (refs[i - 1].label == refs[i].label) {
      EXPECT_LE(std::make_pair(refs[i - 1].header, refs[i - 1].line),
                std::make_pair(refs[i].header, refs[i].line));
    }
  }
  const std::string md = equation_map_markdown(refs, "../");
  EXPECT_NE(md.find("[include/dtmpc/uncertainty/braking.h:17](../include/dtmpc/uncertainty/"
                    "braking.h#L17)"),
            std::string::npos)
      << md;
}

TEST(EquationScanner, MissingSourceTreeThrows) {
  EXPECT_THROW(scan_equation_labels("/nonexistent/dtmpc/tree"), std::runtime_error);
}

// ---------------------------------------------------------------------------
// Bench JSON and tables

BenchRow sample_row(const std::string& label, const std::string& scenario, const std::string& model,
                    double avg) {
  BenchRow r;
  r.bench = {label, scenario, model, "ipopt", 60, -1, 0.0, -1};
  r.objects = 4;
  r.replans = 59;
  r.variables = 1234;
  r.constraints = 987;
  r.median_ms = avg - 1.0;
  r.avg_ms = avg;
  r.p95_ms = avg + 5.0;
  r.max_ms = avg + 10.0;
  r.cold_ms = 3 * avg;
  r.iterations_median = 12;
  r.derivative_share = 0.12;
  r.linear_solver_share = 0.4;
  return r;
}

TEST(BenchTables, ReadsWhatBenchWrites) {
  std::vector<BenchRow> rows = {sample_row("table2", "s_shape_free", "kinematic", 26.5),
                                sample_row("table2", "corner_180_two_groups", "dynamic", 120.25),
                                sample_row("scaling_N", "s_shape_two_groups", "kinematic", 40.0)};
  rows[2].bench.num_steps = 120;
  nlohmann::json doc = {{"rows", nlohmann::json::array()}, {"build", "test build\n"}};
  for (const BenchRow& r : rows) doc["rows"].push_back(bench_row_to_json(r));
  const std::vector<BenchRow> back = bench_rows_from_json(doc);
  ASSERT_EQ(back.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(bench_row_to_json(back[i]), bench_row_to_json(rows[i])) << i;
  }
  const std::string t2 = table2_markdown(back);
  EXPECT_NE(t2.find("| Kinematic"), std::string::npos) << t2;
  EXPECT_NE(t2.find("26.50"), std::string::npos) << t2;
  EXPECT_NE(t2.find("130.25"), std::string::npos) << t2;  // dynamic corner max
  EXPECT_NE(t2.find("—"), std::string::npos) << t2;       // missing cells
  const std::string sc = scaling_markdown(back);
  EXPECT_NE(sc.find("scaling_N"), std::string::npos) << sc;
  EXPECT_NE(sc.find("120"), std::string::npos) << sc;
  EXPECT_EQ(sc.find("table2"), std::string::npos) << sc;
  // Only scaling rows: the Table II section says so instead of an empty table.
  const std::string none = table2_markdown({back[2]});
  EXPECT_NE(none.find("No Table II rows"), std::string::npos) << none;
  EXPECT_EQ(scaling_markdown({back[0]}), "");
}

// The cells (trimmed) of the first table line of `md` whose leading cells
// are `lead`; empty when there is none.
std::vector<std::string> table_line(const std::string& md, const std::vector<std::string>& lead) {
  std::istringstream in(md);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '|') continue;
    std::vector<std::string> cells;
    std::istringstream cs(line.substr(1));
    std::string c;
    while (std::getline(cs, c, '|')) {
      const size_t a = c.find_first_not_of(' ');
      const size_t b = c.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
    }
    if (cells.size() >= lead.size() && std::equal(lead.begin(), lead.end(), cells.begin())) {
      return cells;
    }
  }
  return {};
}

// The backend comparison: ratios to Ipopt's median and the factor per
// doubling come out of the rows' numbers (worked by hand below).
TEST(BenchTables, BackendComparisonFromTheRows) {
  auto row = [](const std::string& label, const std::string& scenario, const std::string& solver,
                int n, int m, double median, double max) {
    BenchRow r = sample_row(label, scenario, "kinematic", median + 1.0);
    r.bench.solver = solver;
    r.bench.num_steps = n;
    r.bench.maneuvers = m;
    r.max_ms = max;
    r.setup_ms = 0.5;
    r.derivative_ms = 0.25;
    r.linear_algebra_ms = solver == "ipopt" ? 6.0 : 0.75;
    return r;
  };
  std::vector<BenchRow> rows = {
      row("backends_pair", "s_shape_two_groups", "ipopt", 60, -1, 16.0, 30.0),
      row("backends_pair", "s_shape_two_groups", "riccati_ipm", 60, -1, 3.0, 9.0),
      row("backends_growth_N", "s_shape_two_groups", "ipopt", 30, -1, 10.0, 20.0),
      row("backends_growth_N", "s_shape_two_groups", "riccati_ipm", 30, -1, 1.0, 3.0),
      row("backends_growth_N", "s_shape_two_groups", "ipopt", 60, -1, 16.0, 30.0),
      row("backends_growth_N", "s_shape_two_groups", "riccati_ipm", 60, -1, 2.5, 6.0),
      row("backends_dynamic", "follow_drive", "ipopt", 60, -1, 90.0, 150.0),
      row("backends_dynamic", "follow_drive", "riccati_ipm", 60, -1, 20.0, 45.0),
      row("backends_dynamic", "phantom_cleared", "ipopt", 60, -1, 95.0, 210.0),
      row("backends_dynamic", "phantom_cleared", "riccati_ipm", 60, -1, 25.0, 60.0)};
  rows.back().over_t_pin = 0;
  rows[8].over_t_pin = 1;
  nlohmann::json doc = {{"rows", nlohmann::json::array()}};
  for (const BenchRow& r : rows) doc["rows"].push_back(bench_row_to_json(r));
  const std::vector<BenchRow> back = bench_rows_from_json(doc);
  ASSERT_EQ(back.size(), rows.size());
  EXPECT_EQ(back[1].bench.maneuvers, -1);
  EXPECT_EQ(back[1].linear_algebra_ms, 0.75);
  const std::string md = backend_comparison_markdown(back);
  // pair: riccati_ipm's median 3 over Ipopt's 16 = 0.1875 -> "0.19"; Ipopt's own ratio 1.00
  const std::vector<std::string> fast = table_line(md, {"s_shape_two_groups", "riccati_ipm"});
  ASSERT_GE(fast.size(), 11u) << md;
  EXPECT_EQ(fast[3], "3.00") << md;   // median
  EXPECT_EQ(fast[4], "9.0") << md;    // max
  EXPECT_EQ(fast[5], "0.19") << md;   // ratio to Ipopt
  EXPECT_EQ(fast[9], "0.75") << md;   // linear algebra
  EXPECT_EQ(fast[10], "2.50") << md;  // rest: avg 4 - 0.5 - 0.25 - 0.75
  const std::vector<std::string> ref = table_line(md, {"s_shape_two_groups", "ipopt"});
  ASSERT_GE(ref.size(), 6u) << md;
  EXPECT_EQ(ref[5], "1.00") << md;
  // growth in N: 30 -> 60 is one doubling: Ipopt 16 / 10 = 1.60, riccati_ipm 2.5 / 1 = 2.50
  EXPECT_EQ(table_line(md, {"60", "1234"}),
            (std::vector<std::string>{"60", "1234", "16.00", "2.50", "0.16", "30.0", "6.0", "1.60",
                                      "2.50", "12", "12"}))
      << md;
  // dynamic: the max over scenarios of each backend
  const std::vector<std::string> max = table_line(md, {"**max over scenarios**"});
  ASSERT_GE(max.size(), 7u) << md;
  EXPECT_EQ(max[2], "210.0") << md;
  EXPECT_EQ(max[6], "60.0") << md;
  // the scaling table of docs/results.md leaves these rows out
  EXPECT_EQ(scaling_markdown(back), "");
  // rows without the backend keys still read, with the defaults
  nlohmann::json old = bench_row_to_json(sample_row("table2", "s_shape_free", "kinematic", 20));
  for (const char* k : {"maneuvers", "maneuvers_max", "setup_ms", "derivative_ms",
                        "linear_algebra_ms", "restorations"}) {
    old.erase(k);
  }
  const std::vector<BenchRow> old_rows = bench_rows_from_json({{"rows", {old}}});
  ASSERT_EQ(old_rows.size(), 1u);
  EXPECT_EQ(old_rows[0].bench.maneuvers, -1);
  EXPECT_EQ(old_rows[0].linear_algebra_ms, -1.0);
  EXPECT_EQ(backend_comparison_markdown(old_rows), "");
}

TEST(BenchTables, RejectsMalformedRows) {
  nlohmann::json row = bench_row_to_json(sample_row("table2", "s_shape_free", "kinematic", 20));
  row.erase("avg_ms");
  try {
    bench_rows_from_json({{"rows", {row}}});
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("avg_ms"), std::string::npos) << e.what();
  }
  nlohmann::json bad = bench_row_to_json(sample_row("table2", "s_shape_free", "kinematic", 20));
  bad["N"] = "sixty";
  EXPECT_THROW(bench_rows_from_json({{"rows", {bad}}}), std::runtime_error);
  EXPECT_THROW(bench_rows_from_json(nlohmann::json::object()), std::runtime_error);
  EXPECT_THROW(bench_rows_from_json({{"rows", 3}}), std::runtime_error);
}

// ---------------------------------------------------------------------------
// The report

TEST(Report, FailureLeavesResultsUntouched) {
  TempDir dir("fail");
  const fs::path results = dir.path() / "results.md";
  { std::ofstream(results) << "previous report\n"; }
  ReportOptions o;
  o.out_dir = dir.path().string();
  o.source_dir = DTMPC_SOURCE_DIR;
  o.quick = true;
  o.bench_json = (dir.path() / "missing_bench.json").string();
  EXPECT_THROW(generate_report(o), std::runtime_error);
  EXPECT_EQ(read_file(results), "previous report\n");
  ReportOptions both = o;
  both.skip_bench = true;
  EXPECT_THROW(generate_report(both), std::invalid_argument);
  ReportOptions no_source = o;
  no_source.source_dir.clear();
  EXPECT_THROW(generate_report(no_source), std::invalid_argument);
}

TEST(Report, QuickReportWritesResultsAndWellFormedFigures) {
  TempDir dir("quick");
  ReportOptions o;
  o.out_dir = (dir.path() / "docs").string();
  o.source_dir = DTMPC_SOURCE_DIR;
  o.quick = true;
  o.skip_bench = true;
  o.command_line = "dtmpc report --quick --skip-bench";
  int progress_lines = 0;
  const ReportSummary s = generate_report(o, [&](const std::string&) { ++progress_lines; });
  EXPECT_GT(progress_lines, 10);
  EXPECT_EQ(s.runs.size(), 14u);  // with the conventional runs of the two-group scenarios
  const fs::path results = fs::path(o.out_dir) / "results.md";
  ASSERT_TRUE(fs::exists(results));
  ASSERT_FALSE(s.files.empty());
  EXPECT_EQ(fs::path(s.files.back()), results);
  const std::string md = read_file(results);
  // Every referenced figure exists, is well-formed SVG and was reported.
  const std::regex ref(R"(\]\((figures/[^)]+\.svg)\))");
  std::set<std::string> referenced;
  for (auto it = std::sregex_iterator(md.begin(), md.end(), ref); it != std::sregex_iterator();
       ++it) {
    referenced.insert((*it)[1].str());
  }
  EXPECT_GE(referenced.size(), 18u);
  for (const std::string& f : referenced) {
    const fs::path p = fs::path(o.out_dir) / f;
    ASSERT_TRUE(fs::exists(p)) << f;
    const auto parsed = plot::testing::parse_xml(read_file(p));
    EXPECT_TRUE(parsed.ok) << f << ": " << parsed.error;
    EXPECT_EQ(parsed.root.name, "svg") << f;
  }
  // Nothing else (no temporary files) in figures/.
  for (const auto& e : fs::directory_iterator(fs::path(o.out_dir) / "figures")) {
    EXPECT_TRUE(referenced.count("figures/" + e.path().filename().string())) << e.path();
  }
  // Sections, captions naming their commands, the equation map, the bench hint.
  for (const char* needle :
       {"Quick report", "## Claims of the paper", "not checked (quick)", "## 1.", "## 2.", "## 3.",
        "## 4.", "## 5.", "## 6.", "`dtmpc run phantom_cleared --set loop.planner=conventional",
        "sensor.range_m=30", "t_intersection_rule_violation", "dtmpc bench --json",
        "`eq:braking_dist`", "`braking_distance`", "`eq:collision_ellipse`", "`eq:mpcc_error`",
        "## All runs"}) {
    EXPECT_NE(md.find(needle), std::string::npos) << needle;
  }
  // Every figure is followed by a caption that names the producing command.
  const std::regex caption(R"(\*Figure \d+\.\*[^\n]*)");
  int captions = 0;
  for (auto it = std::sregex_iterator(md.begin(), md.end(), caption); it != std::sregex_iterator();
       ++it) {
    ++captions;
    const std::string c = it->str();
    EXPECT_TRUE(c.find("dtmpc run") != std::string::npos ||
                c.find("Same runs") != std::string::npos)
        << c;
  }
  EXPECT_EQ(captions, static_cast<int>(referenced.size()));
}

}  // namespace
}  // namespace dtmpc
