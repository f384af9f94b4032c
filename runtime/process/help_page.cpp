#include "runtime/process/help_page.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>
#include <stdexcept>

namespace barsim::dds {

namespace {

bool is_number(const std::string& word) {
  return std::all_of(word.begin(), word.end(),
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == '-'; });
}

std::string without_final_period(const std::string& s) {
  return !s.empty() && s.back() == '.' ? s.substr(0, s.size() - 1) : s;
}

/// "(default: 10 s)", "(default: $BARSIM_DDS, else cyclone)", "(repeatable; default: none)", "" if none is known.
std::string default_clause(const OptionHelp& o) {
  std::string value = o.default_words;
  if (value.empty() && !o.initial_value.empty()) value = o.initial_value + (o.unit.empty() ? "" : " " + o.unit);
  if (value.empty() && o.repeatable) value = "none";
  if (value.empty()) return "";
  return (o.repeatable ? "(repeatable; default: " : "(default: ") + value + ")";
}

}  // namespace

bool OptionHelp::complete() const { return argument.empty() || required || !default_clause(*this).empty(); }

std::string OptionHelp::describe() const {
  if (!complete())
    throw std::logic_error("the option \"" + sentence + "\" has no default to print: give it one or make it required");
  const std::string s = without_final_period(sentence);
  if (argument.empty()) return s + ".";
  if (required) return s + " (required).";
  return s + " " + default_clause(*this) + ".";
}

std::string wrap(const std::string& text, std::size_t indent, std::size_t width) {
  std::istringstream in(text);
  std::vector<std::string> line;  // its words
  std::size_t length = 0;         // of the words and the spaces between them
  std::string out, word;
  const auto emit = [&](std::size_t words) {
    out += std::string(indent, ' ');
    for (std::size_t i = 0; i < words; ++i) {
      if (i > 0) out += ' ';
      out += line[i];
    }
    out += "\n";
    line.erase(line.begin(), line.begin() + static_cast<std::ptrdiff_t>(words));
    length = 0;
    for (const std::string& w : line) length += (length == 0 ? 0 : 1) + w.size();
  };
  while (in >> word) {
    if (!line.empty() && indent + length + 1 + word.size() > width) {
      // A number goes to the next line with its unit: "10 s", "0 to 230".
      emit(line.size() > 1 && is_number(line.back()) ? line.size() - 1 : line.size());
    }
    length += (line.empty() ? 0 : 1) + word.size();
    line.push_back(word);
  }
  if (!line.empty()) emit(line.size());
  return out;
}

std::string two_columns(const std::string& left, const std::string& text, std::size_t column, std::size_t width) {
  const std::string body = wrap(text, column, width);
  if (body.empty()) return left + "\n";
  if (left.size() + 1 > column) return left + "\n" + body;
  return left + body.substr(left.size());
}

std::string entry(const std::string& head, const std::string& text) { return "  " + head + "\n" + wrap(text, 8); }

std::string examples_section(const std::vector<Example>& examples) {
  std::string out = "Examples:\n";
  for (const Example& e : examples) out += entry(e.command, e.what);
  out.pop_back();
  return out;
}

}  // namespace barsim::dds
