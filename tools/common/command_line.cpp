// The shared command line: CLI11 does the word splitting and matching; the
// messages and the left-to-right order of errors are pbvr's.
#include "command_line.hpp"

#include <algorithm>
#include <exception>

#include "cli_text.hpp"

namespace pbvr::tools {

namespace {

// "-o,--output" -> "--output": messages name an option by its long name.
std::string longName(std::string_view names) {
  const std::size_t at = names.rfind("--");
  return std::string(names.substr(at, names.find(',', at) - at));
}

}  // namespace

CommandLine::CommandLine(bool positionals) {
  app_.set_help_flag();  // the tools print their own help
  app_.allow_extras();   // unknown words are reported by rejectUnknown, in order
  app_.set_config();     // no configuration file option
  if (positionals) positionalOption_ = app_.add_option("ARGS", positionals_)->expected(0, -1);
}

void CommandLine::option(const std::string& names, std::string metavar, ValueHandler handler) {
  words(names, std::move(metavar), 1, 1,
        [handler = std::move(handler)](std::string_view option,
                                       const std::vector<std::string>& words) {
          handler(option, words.front());
        });
}

void CommandLine::words(const std::string& names, std::string metavar, int minWords, int maxWords,
                        WordsHandler handler) {
  CLI::Option* added = app_.add_option(
      names,
      [this, name = longName(names), handler = std::move(handler)](const CLI::results_t& words) {
        rejectUnknown();
        handler(name, words);
        return true;
      });
  // The callback runs as the option is read, so errors come in command-line order.
  added->expected(minWords, maxWords)->trigger_on_parse();
  metavars_[added] = std::move(metavar);
}

void CommandLine::flag(const std::string& names, std::function<void()> handler) {
  const std::string name = longName(names);
  // A value-less option rather than a CLI11 flag: CLI11 would read
  // `--flag=yes` as a flag value, where pbvr calls it an error.
  app_.add_option(names,
                  [this, name, handler = std::move(handler)](const CLI::results_t& words) {
                    rejectUnknown();
                    if (words.size() != 1 || words.front() != "true")
                      throw UsageError(name + " takes no value");
                    handler();
                    return true;
                  })
      ->expected(0)
      ->trigger_on_parse();
}

void CommandLine::stopFlag(const std::string& names, bool& seen) {
  flag(names, [&seen] {
    seen = true;
    throw StopParsing{};
  });
}

void CommandLine::parse(int argc, const char* const* argv) {
  std::vector<std::string> words = spellForCli11(argc, argv);
  const std::string lastWord = words.empty() ? "" : words.back();
  std::reverse(words.begin(), words.end());  // CLI11 takes the words last first
  try {
    app_.parse(words);
  } catch (const StopParsing&) {
    return;
  } catch (const CLI::ArgumentMismatch&) {
    // CLI11 takes an option's values whatever they look like, so only the
    // last word can lack its value.
    rejectUnknown();
    throwMissingValue(lastWord);
  } catch (const CLI::ParseError& error) {
    rejectUnknown();
    throw UsageError(error.what());
  }
  rejectUnknown();
}

std::vector<std::string> CommandLine::spellForCli11(int argc, const char* const* argv) const {
  std::vector<std::string> words;
  for (int i = 1; i < argc; ++i) {
    const std::string_view word = argv[i];
    if (word == "--") {
      words.insert(words.end(), argv + i, argv + argc);
      break;
    }
    const std::size_t equals = word.starts_with("--") ? word.find('=') : std::string_view::npos;
    const CLI::Option* option = word.starts_with('-')
                                    ? app_.get_option_no_throw(std::string(word.substr(0, equals)))
                                    : nullptr;
    if (option == nullptr) {
      words.emplace_back(word);
    } else if (equals == std::string_view::npos) {
      words.emplace_back(word);
      // The option's value passes as it is, whatever it looks like.
      if (option->get_expected_max() > 0 && i + 1 < argc) words.emplace_back(argv[++i]);
    } else if (option->get_expected_max() == 0) {
      // A flag with any value, even "true" or none: a value CLI11 rejects.
      words.push_back(std::string(word.substr(0, equals)) + "==");
    } else if (equals + 1 == word.size()) {
      words.emplace_back(word.substr(0, equals));  // `--name=`: an empty value
      words.emplace_back();
    } else {
      words.emplace_back(word);
    }
  }
  return words;
}

void CommandLine::rejectUnknown() const {
  for (const std::string& word : app_.remaining()) {
    if (word == "--") continue;  // CLI11 keeps the end-of-options mark here
    std::string_view name = word;
    if (name.starts_with("--")) name = name.substr(0, name.find('='));
    throw UsageError("unknown option '" + std::string(name) + "' (see --help)");
  }
  // CLI11 reads "-30" as a positional word; pbvr, before "--", as an option.
  if (positionalOption_ == nullptr || endOfOptionsSeen()) return;
  for (const std::string& word : positionalOption_->results()) {
    if (word.size() >= 2 && word[0] == '-')
      throw UsageError("unknown option '" + word + "' (see --help)");
  }
}

bool CommandLine::endOfOptionsSeen() const {
  const std::vector<std::string> remaining = app_.remaining();
  return std::find(remaining.begin(), remaining.end(), "--") != remaining.end();
}

void CommandLine::throwMissingValue(std::string_view lastWord) const {
  std::string name(
      lastWord.substr(0, lastWord.starts_with("--") ? lastWord.find('=') : std::string_view::npos));
  const CLI::Option* option = app_.get_option_no_throw(name);
  if (option == nullptr) throw UsageError(name + " needs a value");
  const std::string& metavar = metavars_.at(option);
  throw UsageError(option->get_name() + " needs a value" + (metavar.empty() ? "" : ": " + metavar));
}

int runTool(std::string_view tool, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& error) {
    reportError(tool, error.what());
    return 2;
  } catch (const std::exception& error) {
    reportError(tool, error.what());
    return 1;
  } catch (...) {
    reportError(tool, "unknown exception");
    return 1;
  }
}

}  // namespace pbvr::tools
