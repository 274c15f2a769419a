#pragma once
// One self-contained HTML page (flexdyn report): inline CSS, images as base64 data: URIs, no
// reference to any other file. Text is escaped as it is added.

#include <string>
#include <vector>

namespace flexdyn::cli {

/// s with & < > " escaped.
std::string htmlEscape(const std::string& s);
/// RFC 4648 base64 of the bytes.
std::string base64(const std::string& bytes);

/// A table cell: its text, and for a number the exact value (a data-value attribute, so that a
/// reader of the page gets every digit).
struct HtmlCell {
  std::string text;
  std::string value; // "" for text
};

struct HtmlTable {
  std::string id, caption;
  std::vector<std::string> header;
  std::vector<std::vector<HtmlCell>> rows;
};

class HtmlPage {
public:
  explicit HtmlPage(std::string title);

  void heading(int level, const std::string& text, const std::string& id = "");
  void paragraph(const std::string& text);
  /// A coloured box at the top of a section: kind "warning" or "error".
  void banner(const std::string& kind, const std::string& text);
  void table(const HtmlTable& t);
  /// A PNG as an <img> with a data: URI.
  void png(const std::string& bytes, const std::string& alt);
  void preformatted(const std::string& text);

  /// The whole page.
  std::string text() const;

private:
  std::string title_, body_;
};

} // namespace flexdyn::cli
