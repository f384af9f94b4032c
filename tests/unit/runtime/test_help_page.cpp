// The help pages' text: an option's sentence with its default, unit or
// "required"; wrapping; the examples section.
#include "runtime/process/help_page.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>

namespace barsim::dds {
namespace {

TEST(OptionHelp, AValuedOptionSaysItsDefaultWithItsUnit) {
  const OptionHelp h{.sentence = "How long to wait", .argument = "SECONDS", .unit = "s", .initial_value = "30"};
  EXPECT_EQ(h.describe(), "How long to wait (default: 30 s).");
  OptionHelp plain = h;
  plain.unit.clear();
  plain.sentence = "Redraws per second at most.";
  EXPECT_EQ(plain.describe(), "Redraws per second at most (default: 30).") << "one period, none doubled";
}

TEST(OptionHelp, TheDefaultInWordsTakesThePlaceOfTheValueAndItsUnit) {
  const OptionHelp h{.sentence = "The middleware",
                     .argument = "cyclone|fastdds",
                     .unit = "s",
                     .initial_value = "cyclone",
                     .default_words = "$BARSIM_DDS, else cyclone"};
  EXPECT_EQ(h.describe(), "The middleware (default: $BARSIM_DDS, else cyclone).");
}

TEST(OptionHelp, RequiredFlagAndRepeatable) {
  EXPECT_EQ((OptionHelp{.sentence = "The run directory", .argument = "DIR", .required = true}).describe(),
            "The run directory (required).");
  EXPECT_EQ((OptionHelp{.sentence = "Print nothing but errors"}).describe(), "Print nothing but errors.");
  EXPECT_EQ((OptionHelp{.sentence = "Another host", .argument = "ADDRESS", .repeatable = true}).describe(),
            "Another host (repeatable; default: none).");
  EXPECT_EQ(
      (OptionHelp{.sentence = "A point", .argument = "X,Y", .initial_value = "1,2", .repeatable = true}).describe(),
      "A point (repeatable; default: 1,2).");
}

TEST(OptionHelp, AValuedOptionWithoutDefaultOrRequiredIsIncomplete) {
  const OptionHelp h{.sentence = "How long to run", .argument = "SECONDS", .unit = "s"};
  EXPECT_FALSE(h.complete());
  EXPECT_THROW(h.describe(), std::logic_error);
  EXPECT_TRUE((OptionHelp{.sentence = "A flag"}).complete());
}

TEST(Wrap, LinesStayWithinTheWidthAndAWordLongerThanALineStaysWhole) {
  const std::string text =
      "Hard real time: SCHED_FIFO at this priority for the threads that carry the step, memory locked "
      "(for the plant and the agents; barsim run passes it to them only) "
      "config/cyclonedds-NAME.xml-and-a-word-longer-than-any-line-can-hold-at-all-in-eighty-columns";
  const std::string wrapped = wrap(text, 8);
  std::istringstream lines(wrapped);
  std::string line, words;
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    EXPECT_EQ(line.substr(0, 8), std::string(8, ' ')) << line;
    EXPECT_NE(line[8], ' ') << line;
    if (line.find("longer-than") == std::string::npos) {
      EXPECT_LE(line.size(), kHelpWidth) << line;
    }
    if (!words.empty()) words += ' ';
    words.append(line, 8);
  }
  EXPECT_EQ(words, text) << "every word, in order";
  EXPECT_EQ(count, 4);
  EXPECT_EQ(wrapped.back(), '\n');
  EXPECT_EQ(wrap("", 8), "");
}

TEST(Wrap, ANumberStaysOnTheLineOfTheWordAfterIt) {
  EXPECT_EQ(wrap("wait for 10 s.", 2, 14), "  wait for\n  10 s.\n");
  EXPECT_EQ(wrap("wait for 10 s and 0.5 s more", 0, 11), "wait for\n10 s and\n0.5 s more\n");
}

TEST(TwoColumns, TheTextStartsAtItsColumnBesideAShortHeadAndBelowALongOne) {
  EXPECT_EQ(two_columns("  sim", "Run it", 10), "  sim     Run it\n");
  EXPECT_EQ(two_columns("  dds-config", "Run it", 10), "  dds-config\n          Run it\n");
  EXPECT_EQ(two_columns("  plot", "", 10), "  plot\n");
}

TEST(Examples, EachCommandWithItsSentenceBelowIt) {
  EXPECT_EQ(examples_section({{"barsim plot runs/y", "Draw the figures."}, {"barsim sim A --out B", "Fly A."}}),
            "Examples:\n"
            "  barsim plot runs/y\n"
            "        Draw the figures.\n"
            "  barsim sim A --out B\n"
            "        Fly A.");
}

}  // namespace
}  // namespace barsim::dds
