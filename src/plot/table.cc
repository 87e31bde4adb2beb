// Markdown tables (table.h).

#include "dtmpc/plot/table.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "utf8.h"

namespace dtmpc::plot {
namespace {

using internal::code_points;

std::string_view trim(std::string_view s) {
  const std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const std::size_t e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

bool is_number(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t int_digits = 0;
  while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++int_digits;
  std::size_t frac_digits = 0;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++frac_digits;
  }
  if (int_digits + frac_digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && s[i] >= '0' && s[i] <= '9') ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  return i == s.size();
}

bool is_numeric_cell(std::string_view s) {
  s = trim(s);
  if (!s.empty() && s.back() == '%') s = trim(s.substr(0, s.size() - 1));
  for (std::string_view pm : {std::string_view("\xC2\xB1"), std::string_view("+/-")}) {
    const std::size_t at = s.find(pm);
    if (at != std::string_view::npos && at > 0) {
      return is_number(trim(s.substr(0, at))) && is_number(trim(s.substr(at + pm.size())));
    }
  }
  return is_number(s);
}

bool is_neutral_cell(std::string_view s) {
  s = trim(s);
  return s.empty() || s == "-" || s == "\xE2\x80\x94" || s == "\xE2\x80\x93" || s == "n/a" ||
         s == "N/A";
}

std::string table_cell(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '|') {
      out += "\\|";
    } else if (c == '\r' || c == '\n') {
      if (c == '\r' && i + 1 < s.size() && s[i + 1] == '\n') ++i;
      out += ' ';
    } else {
      out += c;
    }
  }
  return std::string(trim(out));
}

}  // namespace

Table::Table(std::vector<std::string> header) : header_(std::move(header)) {
  if (header_.empty()) throw std::invalid_argument("Table: the header needs at least one column");
  align_.assign(header_.size(), Align::kAuto);
}

Table& Table::set_align(std::size_t column, Align align) {
  if (column >= columns()) {
    throw std::out_of_range("Table::set_align: column " + std::to_string(column) + " of " +
                            std::to_string(columns()));
  }
  align_[column] = align;
  return *this;
}

Table& Table::add_row(std::vector<std::string> cells) {
  if (cells.size() != columns()) {
    throw std::invalid_argument("Table::add_row: " + std::to_string(cells.size()) + " cells for " +
                                std::to_string(columns()) + " columns");
  }
  rows_.push_back(std::move(cells));
  return *this;
}

std::string Table::to_markdown() const {
  const std::size_t n = columns();
  std::vector<std::vector<std::string>> cells;
  cells.reserve(rows_.size() + 1);
  cells.emplace_back();
  for (const std::string& h : header_) cells.back().push_back(table_cell(h));
  for (const auto& row : rows_) {
    cells.emplace_back();
    for (const std::string& c : row) cells.back().push_back(table_cell(c));
  }

  std::vector<Align> align(align_);
  std::vector<std::size_t> width(n, 3);
  for (std::size_t c = 0; c < n; ++c) {
    bool any_number = false;
    bool all_numeric = true;
    for (std::size_t r = 0; r < cells.size(); ++r) {
      width[c] = std::max(width[c], code_points(cells[r][c]));
      if (r == 0 || is_neutral_cell(cells[r][c])) continue;
      const bool numeric = is_numeric_cell(cells[r][c]);
      any_number = any_number || numeric;
      all_numeric = all_numeric && numeric;
    }
    if (align[c] == Align::kAuto)
      align[c] = any_number && all_numeric ? Align::kRight : Align::kLeft;
  }

  auto pad = [&](const std::string& s, std::size_t c) {
    const std::size_t extra = width[c] - code_points(s);
    std::size_t before = 0;
    if (align[c] == Align::kRight) before = extra;
    if (align[c] == Align::kCenter) before = extra / 2;
    std::string out(before, ' ');
    out += s;
    out.append(extra - before, ' ');
    return out;
  };
  auto line = [&](const std::vector<std::string>& row) {
    std::string s = "|";
    for (std::size_t c = 0; c < n; ++c) {
      s += ' ';
      s += pad(row[c], c);
      s += " |";
    }
    return s + "\n";
  };

  std::string out = line(cells[0]);
  out += "|";
  for (std::size_t c = 0; c < n; ++c) {
    switch (align[c]) {
      case Align::kRight:
        out += ' ';
        out.append(width[c] - 1, '-');
        out += ": |";
        break;
      case Align::kCenter:
        out += " :";
        out.append(width[c] - 2, '-');
        out += ": |";
        break;
      default:
        out += " :";
        out.append(width[c] - 1, '-');
        out += " |";
    }
  }
  out += "\n";
  for (std::size_t r = 1; r < cells.size(); ++r) out += line(cells[r]);
  return out;
}

}  // namespace dtmpc::plot
