#pragma once
// GitHub-flavoured Markdown tables for docs/results.md and the CLI's
// summaries.

#include <cstddef>
#include <string>
#include <vector>

namespace dtmpc::plot {

/// A GitHub-flavoured markdown table, e.g. for the Table II analogue:
///   | Planner | Mean speed [m/s] |
///   | :------ | ---------------: |
///   | DT-MPC  |             8.42 |
/// Columns are padded to equal width (counted in UTF-8 code points). With
/// Align::kAuto a column is right-aligned when every body cell is numeric
/// (an optional sign, digits with optional fraction and exponent, optionally
/// "± <number>" and a trailing '%'; empty cells and "-", "—", "n/a" are
/// ignored) and at least one cell is a number, otherwise left-aligned.
/// '|' in cells is escaped as "\|" and line breaks become spaces.
class Table {
 public:
  enum class Align { kAuto, kLeft, kRight, kCenter };

  /// Throws std::invalid_argument for an empty header.
  explicit Table(std::vector<std::string> header);

  /// Throws std::out_of_range for a column >= columns().
  Table& set_align(std::size_t column, Align align);
  /// Throws std::invalid_argument unless cells.size() == columns().
  Table& add_row(std::vector<std::string> cells);

  std::size_t columns() const { return header_.size(); }
  std::size_t rows() const { return rows_.size(); }

  /// The table: header line, alignment line, one line per row, each ending
  /// in '\n'.
  std::string to_markdown() const;

 private:
  std::vector<std::string> header_;
  std::vector<Align> align_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace dtmpc::plot
