#pragma once
// A sweep case's scenario (docs/sweep.md "Cases"): the base scenario's text with the case's
// values written over the values of its keys, in place, so that the comments and the layout
// stay. An integer key's value is written as an integer, a float key's as the shortest text
// that reads back as exactly that number, a string key's as its format with the number in it;
// every file the base names (database, deck, la..le, csv: terms of force histories) is made
// absolute against the base's folder, so that the case reads the same files from its own.

#include "solve/SweepCases.hpp"
#include "solve/SweepDefinition.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace flexdyn::solve {

/// The case's scenario text, after a comment header naming the sweep, the case and its inputs.
/// Throws ScenarioError at a target that would give an integer key a fraction.
std::string caseScenarioText(const SweepDefinition& d, const SweepCase& c);

/// `s`, a string of the role, with its file paths made absolute against `dir`.
std::string absolutePaths(const std::string& s, BaseValue::Role role,
                          const std::filesystem::path& dir);
/// `s` as a TOML basic string (quoted, escaped).
std::string tomlString(std::string_view s);
/// The shortest text that reads back as exactly v ("30.1", "1e-07"); with `asFloat` a TOML
/// float ("30.0", not "30").
std::string shortestText(double v, bool asFloat = false);

} // namespace flexdyn::solve
