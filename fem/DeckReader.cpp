#include "fem/DeckReader.hpp"

#include "fem/DeckError.hpp"
#include "fem/detail/BulkDataLexer.hpp"
#include "fem/detail/CardParsers.hpp"
#include "fem/detail/CrossReference.hpp"
#include "fem/detail/IgnoredInput.hpp"
#include "fem/detail/NastranNumber.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace flexdyn::fem {
namespace {

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::string upper(std::string s) {
  for (char& c : s)
    c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// Case control: SPC = n, MPC = n, METHOD = n and LOAD = n (any case and spacing, METHOD(...) and
/// Nastran's four-letter abbreviations allowed). Every other executive and case-control line
/// is screened: noted if harmless, else an error (detail/IgnoredInput.hpp).
std::map<std::string, SourceLocation> readCaseControl(const std::vector<detail::DeckLine>& lines,
                                                      Model& model) {
  CaseControl& cc = model.caseControl;
  std::map<std::string, SourceLocation> where;
  // Lines up to CEND are executive control; without CEND all are case control.
  const auto cend = std::find_if(lines.begin(), lines.end(), [](const detail::DeckLine& l) {
    return upper(trim(l.text)) == "CEND";
  });
  const bool haveCend = cend != lines.end();
  bool executive = haveCend, continued = false, plotPacket = false;
  for (const detail::DeckLine& l : lines) {
    const std::string t = upper(l.text);
    const bool continuation = continued; // the previous line ended with a comma
    continued = !trim(t).empty() && trim(t).back() == ',';
    if (haveCend && &l == &*cend) {
      executive = false;
      continue;
    }
    if (continuation) continue;
    const std::string keyword = t.substr(0, t.find_first_of(" =(,"));
    if (plotPacket) { // OUTPUT(PLOT), OUTPUT(XYPLOT), ...: plotter commands to BEGIN BULK
      detail::noteIgnored(model, "case control OUTPUT packet", "plot and post-processing output",
                          l.loc);
      continue;
    }
    if (!executive && keyword == "OUTPUT" && t.find('(') != std::string::npos) plotPacket = true;
    const size_t eq = t.find('=');
    std::string name;
    if (!executive && eq != std::string::npos) {
      std::string key = trim(t.substr(0, eq));
      key = trim(key.substr(0, key.find('(')));
      for (const char* k : {"SPC", "MPC", "METHOD", "LOAD"})
        if (key == k || (key.size() >= 4 && std::string(k).rfind(key, 0) == 0)) name = k;
    }
    if (name.empty()) {
      detail::screenControlLine(keyword, l, executive, model);
      continue;
    }
    const std::string value = trim(t.substr(eq + 1));
    const auto v = detail::parseNastranInteger(value);
    if (!v || *v <= 0 || *v > 99999999)
      throw DeckError(l.loc, "case control: " + name + " = '" + value +
                                 "': a positive integer set ID is required");
    std::optional<int>& slot = name == "SPC"      ? cc.spc
                               : name == "MPC"    ? cc.mpc
                               : name == "METHOD" ? cc.method
                                                  : cc.load;
    if (slot && *slot != *v)
      throw DeckError(l.loc, "case control: " + name + " = " + std::to_string(*v) +
                                 " differs from the earlier " + name + " = " +
                                 std::to_string(*slot) + " (subcases are not supported)");
    if (!slot) where[name] = l.loc;
    slot = static_cast<int>(*v);
  }
  return where;
}

/// "$ flexdyn units: length=ft mass=slug time=s force=lbf".
void readUnits(const std::vector<detail::DeckLine>& comments, Units& units) {
  static const std::string tag = "flexdyn units:";
  for (const detail::DeckLine& c : comments) {
    const std::string t = trim(c.text);
    std::string head = t.substr(0, tag.size());
    std::transform(head.begin(), head.end(), head.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (head != tag) continue;
    std::string rest = t.substr(tag.size());
    std::replace(rest.begin(), rest.end(), ',', ' ');
    std::istringstream in(rest);
    for (std::string item; in >> item;) {
      const size_t eq = item.find('=');
      const std::string key = eq == std::string::npos ? item : item.substr(0, eq);
      const std::string value = eq == std::string::npos ? "" : item.substr(eq + 1);
      std::string* slot = key == "length"  ? &units.length
                          : key == "mass"  ? &units.mass
                          : key == "time"  ? &units.time
                          : key == "force" ? &units.force
                                           : nullptr;
      if (!slot || value.empty())
        throw DeckError(c.loc, "units comment: expected length=, mass=, time=, force=, found '" +
                                   item + "'");
      if (!slot->empty() && *slot != value)
        throw DeckError(c.loc, "units comment: " + key + "=" + value + " contradicts " + key + "=" +
                                   *slot + " declared earlier");
      *slot = value;
    }
  }
}

Model build(const detail::LexedDeck& deck, const std::string& source) {
  Model model;
  model.source = source;
  const auto caseLoc = readCaseControl(deck.caseControl, model);
  readUnits(deck.comments, model.units);
  detail::ParseContext ctx{model, {}, {}, {}};
  for (const detail::RawCard& card : deck.cards)
    detail::parseCard(card, ctx);
  detail::crossReference(model, ctx.spcs);

  const CaseControl& cc = model.caseControl;
  if (cc.spc && !model.spcAdds.count(*cc.spc) &&
      std::none_of(model.spcs.begin(), model.spcs.end(),
                   [&](const SpcEntry& s) { return s.sid == *cc.spc; }))
    throw DeckError(caseLoc.at("SPC"), "case control: SPC = " + std::to_string(*cc.spc) +
                                           ": no SPC, SPC1 or SPCADD card has this set ID");
  if (cc.mpc && !model.mpcAdds.count(*cc.mpc) &&
      std::none_of(model.mpcs.begin(), model.mpcs.end(),
                   [&](const MpcEquation& e) { return e.sid == *cc.mpc; }))
    throw DeckError(caseLoc.at("MPC"), "case control: MPC = " + std::to_string(*cc.mpc) +
                                           ": no MPC or MPCADD card has this set ID");
  if (cc.method && !model.eigenRequests.count(*cc.method))
    throw DeckError(caseLoc.at("METHOD"), "case control: METHOD = " + std::to_string(*cc.method) +
                                              ": no EIGRL card has this set ID");
  if (cc.load && !model.spinLoads.count(*cc.load))
    throw DeckError(caseLoc.at("LOAD"), "case control: LOAD = " + std::to_string(*cc.load) +
                                            ": no RFORCE card has this set ID");
  return model;
}

} // namespace

Model readDeck(const std::string& path) {
  return build(detail::lexDeckFile(path), path);
}

std::vector<std::string> deckFiles(const std::string& path) {
  return detail::lexDeckFile(path).files;
}

std::vector<std::string> ignoredNotes(const Model& model) {
  std::vector<std::string> out;
  for (const IgnoredInput& i : model.ignored)
    out.push_back(i.first.file + ":" + std::to_string(i.first.line) + ": note: " + i.what +
                  " ignored (" + i.reason + ")" +
                  (i.count > 1 ? ", " + std::to_string(i.count) + " times" : ""));
  return out;
}

Model readDeckText(const std::string& text, const std::string& name, const std::string& baseDir) {
  return build(detail::lexDeckText(text, name, baseDir), name);
}

} // namespace flexdyn::fem
