#pragma once
// A report's page in the report tests: the values of its tables, and the page in headless
// Chromium (a screenshot, and how many of its images loaded with what width).
#include "tests/tools/RunFlexdyn.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <regex>
#include <string>
#include <vector>

namespace flexdyn::test {

/// The data-value attributes of each row of the table with id `id`, "" for a text cell.
inline std::vector<std::vector<std::string>> tableValues(const std::string& html,
                                                         const std::string& id) {
  const auto begin = html.find("<table id=\"" + id + "\">");
  EXPECT_NE(begin, std::string::npos) << id;
  if (begin == std::string::npos) return {};
  const std::string table = html.substr(begin, html.find("</table>", begin) - begin);
  std::vector<std::vector<std::string>> rows;
  const std::regex row("<tr>(.*?)</tr>"), cell("<td( class=\"num\" data-value=\"([^\"]*)\")?>");
  for (std::sregex_iterator r(table.begin(), table.end(), row), end; r != end; ++r) {
    const std::string text = (*r)[1];
    if (text.find("<td") == std::string::npos) continue; // the header
    std::vector<std::string> values;
    for (std::sregex_iterator c(text.begin(), text.end(), cell); c != end; ++c)
      values.push_back((*c)[2]);
    rows.push_back(values);
  }
  return rows;
}

inline std::string chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

/// Renders `page` (a file in `dir`): its screenshot (`shot`, a PNG) must be a real page, and
/// every image, once loaded, must decode wider than 600 px; `images` of them. Fails the test
/// if Chromium is missing.
inline void expectRenderedWithImages(const std::filesystem::path& dir,
                                     const std::filesystem::path& page, std::size_t images) {
  const std::string browser = chromium();
  if (browser.empty())
    FAIL() << "chromium is not installed (the Debian package chromium; tools/setup-deps "
              "installs it): the report's page cannot be rendered";
  // A copy of the page that records, once loaded, how many images decoded with a width.
  std::string probe = slurp(page);
  const std::string script =
      "<script>window.addEventListener('load',function(){var ok=0,all=document.images;"
      "for(var i=0;i<all.length;++i){var w=all[i].complete?all[i].naturalWidth:0;"
      "all[i].setAttribute('data-width',w);if(w>0)++ok;}"
      "document.title='images '+ok+' of '+all.length;});</script>";
  probe.insert(probe.rfind("</body>"), script);
  const std::filesystem::path probed = dir / ("probe-" + page.filename().string());
  std::ofstream(probed) << probe;
  const std::string common = "timeout 25 " + browser +
                             " --headless --disable-gpu --no-sandbox --no-first-run "
                             "--disable-extensions --user-data-dir=" +
                             (dir / "chromium").string() + " --virtual-time-budget=5000 ";
  const std::filesystem::path shot = dir / (page.stem().string() + "-screenshot.png");
  const RunResult r = runCommand(common + "--screenshot=" + shot.string() +
                                     " --window-size=1280,2000 file://" + page.string(),
                                 dir);
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string png = slurp(shot);
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.compare(0, 8, "\x89PNG\r\n\x1a\n"), 0);
  EXPECT_GT(png.size(), 50000u); // text, tables and plots, not a blank page
  const RunResult dom = runCommand(common + "--dump-dom file://" + probed.string(), dir);
  ASSERT_EQ(dom.status, 0) << dom.err;
  const std::string all = std::to_string(images);
  EXPECT_NE(dom.out.find("<title>images " + all + " of " + all + "</title>"), std::string::npos)
      << dom.out.substr(0, 400);
  const std::regex width("data-width=\"(\\d+)\"");
  std::size_t seen = 0;
  for (std::sregex_iterator m(dom.out.begin(), dom.out.end(), width), end; m != end; ++m) {
    ++seen;
    EXPECT_GT(std::stoi((*m)[1]), 600) << "an image did not load";
  }
  EXPECT_EQ(seen, images);
}

} // namespace flexdyn::test
