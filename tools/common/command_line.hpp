// The command line of pbvr's programs (pbvr-render, pbvr-convert, the
// benchmarks), on CLI11, with the conventions they share:
//  * `--name value` and `--name=value`; a value may start with '-'
//    (`--azimuth -30`); "--" ends the options.
//  * Words are handled left to right as they come, so the first bad word is
//    the one reported, in the one-line texts scripts rely on:
//    "unknown option '--x' (see --help)", "--x needs a value: META",
//    "--x takes no value", and the handlers' own (cli_numbers.hpp).
//  * A stop flag (--help, --version) ends parsing where it stands: the rest
//    of the line is not checked.
// The help text is each tool's own; CLI11's help and error output are off.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pbvr::tools {

/// A command line that cannot run: an unknown option, a missing or bad value.
/// The programs exit with status 2 for these and 1 for failures at run time.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class CommandLine {
 public:
  /// `option`: the option's long name, for messages.
  using ValueHandler = std::function<void(std::string_view option, std::string_view value)>;
  using WordsHandler =
      std::function<void(std::string_view option, const std::vector<std::string>& words)>;

  /// With `positionals`, words that are not options are collected (positionals());
  /// without, every such word is an unknown option.
  explicit CommandLine(bool positionals);

  /// An option with one value. `names`: CLI11's spelling, "-o,--output".
  /// `metavar` ends the "needs a value" message; empty: the message stops at "value".
  void option(const std::string& names, std::string metavar, ValueHandler handler);
  /// An option taking `minWords` to `maxWords` words: the first always, the
  /// next ones while they do not look like options.
  void words(const std::string& names, std::string metavar, int minWords, int maxWords,
             WordsHandler handler);
  /// An option without a value.
  void flag(const std::string& names, std::function<void()> handler);
  /// A flag that ends parsing; `seen` becomes true.
  void stopFlag(const std::string& names, bool& seen);

  /// Parses argv[1..argc-1]. Throws UsageError.
  void parse(int argc, const char* const* argv);
  /// The positional words, in order (after parse, unless a stop flag ended it).
  const std::vector<std::string>& positionals() const { return positionals_; }

 private:
  struct StopParsing {};
  /// argv[1..] with the words whose meaning CLI11 reads otherwise respelled:
  /// `--name=` (an empty value, not the next word) and `--flag=X` (an error).
  std::vector<std::string> spellForCli11(int argc, const char* const* argv) const;
  /// Throws for the first word so far that is no option, as "unknown option".
  void rejectUnknown() const;
  bool endOfOptionsSeen() const;
  [[noreturn]] void throwMissingValue(std::string_view lastWord) const;

  CLI::App app_;
  std::vector<std::string> positionals_;
  CLI::Option* positionalOption_ = nullptr;
  std::map<const CLI::Option*, std::string> metavars_;
};

/// Runs a program's body and returns its exit status: the body's, 2 for a
/// UsageError, 1 for any other exception, each reported as one line
/// "TOOL: error: ..." on stderr (see reportError).
int runTool(std::string_view tool, const std::function<int()>& body);

}  // namespace pbvr::tools
