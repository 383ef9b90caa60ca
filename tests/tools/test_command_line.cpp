// tools/common/command_line: the conventions every pbvr program's command
// line keeps (the end-to-end cases are in tests/cli).
#include "command_line.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli_numbers.hpp"

namespace {

using pbvr::tools::CommandLine;
using pbvr::tools::UsageError;

struct Parsed {
  std::string output, azimuth;
  bool quiet = false, help = false;
  std::vector<std::string> positionals;
};

// Parses `words` with -o/--output FILE, --azimuth DEG, --quiet and --help;
// returns the error text, empty when it parsed.
std::string parse(std::vector<const char*> words, Parsed& parsed) {
  words.insert(words.begin(), "tool");
  CommandLine commandLine(/*positionals=*/true);
  commandLine.stopFlag("-h,--help", parsed.help);
  commandLine.option("-o,--output", "FILE",
                     [&](std::string_view, std::string_view value) { parsed.output = value; });
  commandLine.option("--azimuth", "DEG",
                     [&](std::string_view, std::string_view value) { parsed.azimuth = value; });
  commandLine.flag("--quiet", [&] { parsed.quiet = true; });
  try {
    commandLine.parse(static_cast<int>(words.size()), words.data());
  } catch (const UsageError& error) {
    return error.what();
  }
  parsed.positionals = commandLine.positionals();
  return "";
}

TEST(CommandLine, BothSpellingsAndDashValues) {
  Parsed parsed;
  EXPECT_EQ(parse({"mesh", "--output=a.png", "--azimuth", "-30", "--quiet"}, parsed), "");
  EXPECT_EQ(parsed.output, "a.png");
  EXPECT_EQ(parsed.azimuth, "-30");
  EXPECT_TRUE(parsed.quiet);
  EXPECT_EQ(parsed.positionals, std::vector<std::string>{"mesh"});
  EXPECT_EQ(parse({"-o", "b.png", "--", "-x"}, parsed), "");
  EXPECT_EQ(parsed.output, "b.png");
  EXPECT_EQ(parsed.positionals, std::vector<std::string>{"-x"});
}

TEST(CommandLine, ErrorsInCommandLineOrder) {
  Parsed parsed;
  EXPECT_EQ(parse({"--bogus=1", "--help"}, parsed), "unknown option '--bogus' (see --help)");
  EXPECT_EQ(parse({"m", "-30", "--quiet"}, parsed), "unknown option '-30' (see --help)");
  EXPECT_EQ(parse({"m", "-o"}, parsed), "--output needs a value: FILE");
  EXPECT_EQ(parse({"--quiet=yes"}, parsed), "--quiet takes no value");
  EXPECT_EQ(parse({"--quiet="}, parsed), "--quiet takes no value");
}

TEST(CommandLine, EmptyAttachedValueIsAValue) {
  Parsed parsed;
  EXPECT_EQ(parse({"--output=", "mesh"}, parsed), "");
  EXPECT_EQ(parsed.output, "");
  EXPECT_EQ(parsed.positionals, std::vector<std::string>{"mesh"});
}

TEST(CommandLine, HelpEndsParsingWhereItStands) {
  Parsed parsed;
  EXPECT_EQ(parse({"--help", "--bogus", "-o"}, parsed), "");
  EXPECT_TRUE(parsed.help);
}

TEST(CliNumbers, CountsAreStrict) {
  using pbvr::tools::parseCount;
  EXPECT_EQ(parseCount("--p", "6M"), 6'000'000u);
  EXPECT_EQ(parseCount("--p", "1.5G"), 1'500'000'000u);
  EXPECT_EQ(parseCount("--p", "6e6"), 6'000'000u);
  EXPECT_EQ(parseCount("--p", "1.1k"), 1100u);
  for (const char* bad : {"0", "1e3k", "-5", "2.5", "6MM", " 6", "inf", "", "20000000000000000000"})
    EXPECT_THROW(parseCount("--p", bad), UsageError) << bad;
}

TEST(CliNumbers, MessagesNameTheWordAndTheExpectation) {
  try {
    pbvr::tools::parseDouble("--azimuth", "30deg", "an angle in degrees");
    FAIL();
  } catch (const UsageError& error) {
    EXPECT_STREQ(error.what(), "bad value '30deg' for --azimuth: expected an angle in degrees");
  }
  EXPECT_THROW(pbvr::tools::parseDouble("--fov", "nan"), UsageError);
  EXPECT_THROW(pbvr::tools::parseIntegerInRange("--frames", "0", 1, 10), UsageError);
  EXPECT_EQ(pbvr::tools::parseIntegerInRange("--frames", "10", 1, 10), 10);
}

}  // namespace
