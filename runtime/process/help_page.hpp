// The text of barsim's help pages, laid out as a man page lays out its
// options: each option with its argument in words and one sentence saying
// its unit and its default. Plain strings; runtime/process/command_line.cpp hands
// them to CLI11's formatter.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace barsim::dds {

/// The columns a help page fills at most.
inline constexpr std::size_t kHelpWidth = 80;

/// What one option's help says besides its name.
struct OptionHelp {
  std::string sentence{};       ///< what the option does, as the program says it
  std::string argument{};       ///< the value in words (FILE, SECONDS, ROLE=IMPL); empty for a flag
  std::string unit{};           ///< the symbol printed after a default taken from the value ("s"); empty: none
  std::string initial_value{};  ///< the bound variable's value before parsing, as text; empty: none
  std::string default_words{};  ///< the default in words, where the value cannot say it; empty: none
  bool required = false;
  bool repeatable = false;

  /// A flag, a required option, or one whose default is known: what describe() needs.
  bool complete() const;
  /// The sentence with its default: "Wall-clock bound for one step's answer
  /// (default: 10 s)." or "... (required)."; "... (repeatable; default:
  /// none)." for a repeatable one. Throws std::logic_error if !complete().
  std::string describe() const;
};

/// text in lines of at most width columns (a longer word stays whole), each
/// indented by indent spaces and ended by a newline.
std::string wrap(const std::string& text, std::size_t indent, std::size_t width = kHelpWidth);

/// left, then text from the given column (on the next line if left reaches
/// into it), text wrapped to width.
std::string two_columns(const std::string& left, const std::string& text, std::size_t column,
                        std::size_t width = kHelpWidth);

/// One entry of a list, as a man page lays it out: head (an option's name and
/// argument, or a command) indented by 2, text wrapped below it, indented by 8.
std::string entry(const std::string& head, const std::string& text);

/// A command line a new user can type, and what it does.
struct Example {
  std::string command;
  std::string what;
};
/// "Examples:" and each command, its sentence indented below it (no final newline).
std::string examples_section(const std::vector<Example>& examples);

}  // namespace barsim::dds
