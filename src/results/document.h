#pragma once
// The body of docs/results.md while it is being made: the Markdown text, the
// figures (rendered SVG, numbered in order of appearance) and the notes that
// go into the "Observations" section. Nothing is written to disk here.

#include <string>
#include <vector>

#include "dtmpc/plot/figure.h"

namespace dtmpc::results {

struct FigureFile {
  std::string name;  ///< file name inside figures/
  std::string svg;
};

class Document {
 public:
  explicit Document(bool quick) : quick_(quick) {}
  std::string& md() { return md_; }
  std::vector<FigureFile>& figures() { return figures_; }

  /// Adds a section heading ("## `title`") and its opening paragraph.
  void section(const std::string& title, const std::string& intro) {
    md_ += "## " + title + "\n\n" + intro + "\n\n";
  }

  /// Adds an image paragraph and its caption.
  void figure(const std::string& name, const plot::Figure& fig, const std::string& alt,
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

}  // namespace dtmpc::results
