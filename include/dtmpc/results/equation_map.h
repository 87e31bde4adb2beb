#pragma once
// The map from the paper's equation labels to the code (section 6 of
// docs/results.md): the doc comments of include/dtmpc/**/*.h are scanned for
// labels (eq:..., equ:..., Lemma N) and each is tied to the declaration the
// comment documents, found by a small C++ declaration scanner that tracks
// the enclosing classes (comments and literals skipped). Markdown rows link
// to the header line.

#include <string>
#include <string_view>
#include <vector>

namespace dtmpc {

/// One declaration (or header comment) that cites a paper label.
struct EquationRef {
  enum class Kind {
    kFunction,       ///< a free or member function (template or not)
    kType,           ///< struct, class, union or enum
    kVariable,       ///< a field, constant or variable
    kEnumerator,     ///< an enumerator (documented with a trailing ///<)
    kAlias,          ///< using X = ...;
    kHeaderComment,  ///< a plain // comment at the top of the file (no declaration)
  };
  /// As the paper writes it: eq:<name>, equ:<name> or "Lemma <n>".
  std::string label;
  /// Qualified by the enclosing classes ("Route::frenet_to_cartesian"); several
  /// declarators of one declaration are joined ("s_m, d_m"); empty for
  /// kHeaderComment.
  std::string name;
  Kind kind = Kind::kFunction;
  std::string header;  ///< path relative to the scanned source tree, '/' separated
  int line = 0;        ///< 1-based line of the declared name (of the comment for kHeaderComment)
  /// The doc comment opens with the label ("/// eq:<name> — ..."): the
  /// declaration is the label's implementation rather than a mention.
  bool leading = false;
};

std::string_view to_string(EquationRef::Kind kind);

/// The paper labels cited in `text`, in order of appearance, without
/// duplicates: eq:<name> and equ:<name> ([A-Za-z0-9_] names), and lemmas:
/// "Lemma <n>" gives "Lemma <n>"; a range "Lemma <a>-<b>" and the pairs
/// "Lemma <a> and Lemma <b>", "Lemma <a> and <b>" give each lemma from a to b.
/// (Doc comments cite labels literally, so examples here use placeholders.)
std::vector<std::string> equation_labels_in(std::string_view text);

/// Scans one header's source text. A doc comment is a run of lines starting
/// with "///" (not "///<"); it belongs to the declaration that starts on the
/// next line (a template header is skipped). A trailing "///<" comment
/// belongs to the declaration on its own line. The leading block of plain "//"
/// comments of the file gives kHeaderComment entries. Comments, string and
/// character literals are skipped when tracking the enclosing classes.
/// `header` labels the results.
std::vector<EquationRef> scan_header_equations(std::string_view text, const std::string& header);

/// Scans every *.h below `source_dir`/include/dtmpc (recursively). Header
/// paths are relative to `source_dir` ("include/dtmpc/uncertainty/braking.h").
/// Sorted by label (eq/equ labels by name, then lemmas by number), header and
/// line. Throws std::runtime_error if the directory does not exist or a header
/// cannot be read.
std::vector<EquationRef> scan_equation_labels(const std::string& source_dir);

/// The eq:/equ: labels defined with \label{...} in a LaTeX source and the
/// lemmas ("Lemma <n>", numbered by \begin{lemma} in order), in
/// order of appearance.
std::vector<std::string> paper_equation_labels(std::string_view tex);

/// The markdown section body: one table row per (label, declaration), with
/// links `link_prefix` + header + "#L" + line (e.g. link_prefix "../" from
/// docs/). Labels that only header comments cite are listed after the table;
/// when `paper_labels` is not empty, the paper labels that no header cites are
/// listed as well.
std::string equation_map_markdown(const std::vector<EquationRef>& refs,
                                  const std::string& link_prefix,
                                  const std::vector<std::string>& paper_labels = {});

}  // namespace dtmpc
