#include "HtmlPage.hpp"

#include <algorithm>

namespace flexdyn::cli {

namespace {

constexpr const char* kStyle =
    R"(body{font-family:sans-serif;margin:1.5em auto;padding:0 1.2em;max-width:1300px;color:#222}
h1{font-size:1.5em;border-bottom:2px solid #345}h2{font-size:1.25em;margin-top:1.6em;color:#234}
h3{font-size:1.05em}table{border-collapse:collapse;margin:.6em 0;font-size:.85em}
th,td{border:1px solid #bbb;padding:.2em .5em}th{background:#e8edf2;text-align:left}
td.num{text-align:right;font-family:monospace}caption{text-align:left;font-weight:bold;padding:.3em 0}
.banner{padding:.7em 1em;margin:1em 0;border-radius:4px;font-weight:bold}
.warning{background:#fff3cd;border:1px solid #e0b000}.error{background:#f8d7da;border:1px solid #c00}
img{max-width:100%;border:1px solid #ddd;margin:.4em 0}pre{background:#f6f8fa;padding:.6em;font-size:.75em;overflow-x:auto}
)";

} // namespace

std::string htmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    default:
      out += c;
    }
  return out;
}

std::string base64(const std::string& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    unsigned v = 0;
    for (std::size_t k = 0; k < 3; ++k)
      v = v << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

HtmlPage::HtmlPage(std::string title) : title_(std::move(title)) {}

void HtmlPage::heading(int level, const std::string& text, const std::string& id) {
  const std::string h = "h" + std::to_string(level);
  body_ += "<" + h + (id.empty() ? "" : " id=\"" + htmlEscape(id) + "\"") + ">" + htmlEscape(text) +
           "</" + h + ">\n";
}

void HtmlPage::paragraph(const std::string& text) {
  body_ += "<p>" + htmlEscape(text) + "</p>\n";
}

void HtmlPage::banner(const std::string& kind, const std::string& text) {
  body_ += "<div class=\"banner " + htmlEscape(kind) + "\">" + htmlEscape(text) + "</div>\n";
}

void HtmlPage::table(const HtmlTable& t) {
  body_ += "<table" + (t.id.empty() ? std::string() : " id=\"" + htmlEscape(t.id) + "\"") + ">";
  if (!t.caption.empty()) body_ += "<caption>" + htmlEscape(t.caption) + "</caption>";
  body_ += "\n<tr>";
  for (const std::string& h : t.header) body_ += "<th>" + htmlEscape(h) + "</th>";
  body_ += "</tr>\n";
  for (const auto& row : t.rows) {
    body_ += "<tr>";
    for (const HtmlCell& c : row)
      body_ += c.value.empty() ? "<td>" + htmlEscape(c.text) + "</td>"
                               : "<td class=\"num\" data-value=\"" + htmlEscape(c.value) + "\">" +
                                     htmlEscape(c.text) + "</td>";
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlPage::png(const std::string& bytes, const std::string& alt) {
  body_ +=
      "<img alt=\"" + htmlEscape(alt) + "\" src=\"data:image/png;base64," + base64(bytes) + "\">\n";
}

void HtmlPage::preformatted(const std::string& text) {
  body_ += "<pre>" + htmlEscape(text) + "</pre>\n";
}

std::string HtmlPage::text() const {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         htmlEscape(title_) + "</title>\n<style>\n" + kStyle + "</style>\n</head>\n<body>\n" +
         body_ + "</body>\n</html>\n";
}

} // namespace flexdyn::cli
