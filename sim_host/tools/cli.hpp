// The host tools' command line, on CLI11: every option is declared once with its help (so
// --help is generated) and a parse function that gives the tool's own one-line error, printed
// as "PROGRAM: message (see --help)" with exit code 2.
#pragma once
#include <CLI/CLI.hpp>

#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace eta::sim::cli {

/// s as an integer in [lo, hi] (the whole string, base 10).
inline bool to_long(const std::string& s, long lo, long hi, long& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtol(s.c_str(), &end, 10);
  return !s.empty() && errno == 0 && *end == '\0' && out >= lo && out <= hi;
}

/// A value's parse: "" when it took the value, else the error (the whole message).
using Parse = std::function<std::string(const std::string&)>;

class CommandLine {
 public:
  /// program: the name errors start with; description: the first line of --help.
  CommandLine(std::string program, const std::string& description) : program_(std::move(program)), app_(description, program_) {
    app_.get_formatter()->column_width(kNameColumn);
  }

  CLI::App& app() { return app_; }
  /// Text after the options in --help.
  void footer(const std::string& text) { app_.footer(wrap(text, 0)); }

  /// An option with one value, given to parse; `needs` is the error when the value is missing
  /// ("--steps needs an integer in [1, 100000]"). The last occurrence wins.
  CLI::Option* value(const std::string& name, const std::string& help, const std::string& needs, Parse parse,
                     const std::string& type = "VALUE") {
    return add(name, help, needs, std::move(parse), type, false);
  }
  /// An option that may be repeated; each value, in order, goes to parse.
  CLI::Option* repeated(const std::string& name, const std::string& help, const std::string& needs, Parse parse,
                        const std::string& type = "VALUE") {
    return add(name, help + " (repeatable)", needs, std::move(parse), type, true);
  }
  /// A string option stored into *out.
  CLI::Option* text(const std::string& name, std::string* out, const std::string& help, const std::string& needs,
                    const std::string& type = "TEXT") {
    return value(
        name, help, needs,
        [out](const std::string& v) {
          *out = v;
          return std::string();
        },
        type);
  }
  /// An integer option in [lo, hi] stored into *out (error: "NAME needs WHAT in [lo, hi]").
  template <typename I>
  CLI::Option* integer(const std::string& name, I* out, long lo, long hi, const std::string& help,
                       const std::string& what = "an integer") {
    const std::string needs = name + " needs " + what + " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    return value(
        name, help, needs,
        [out, lo, hi, needs](const std::string& v) {
          long n = 0;
          if (!to_long(v, lo, hi, n)) return needs;
          *out = static_cast<I>(n);
          return std::string();
        },
        "N");
  }
  /// An option that takes one of two words: *out = 0 for `first`, 1 for `second` (error:
  /// "NAME needs FIRST or SECOND").
  CLI::Option* choice(const std::string& name, int* out, const std::string& first, const std::string& second,
                      const std::string& help, const std::string& type) {
    const std::string needs = name + " needs " + first + " or " + second;
    return value(
        name, help, needs,
        [out, first, second, needs](const std::string& v) {
          if (v != first && v != second) return needs;
          *out = v == second ? 1 : 0;
          return std::string();
        },
        type);
  }
  /// A flag without a value.
  CLI::Option* flag(const std::string& name, bool* out, const std::string& help) {
    return app_.add_flag(name, *out, wrap(help));
  }
  /// A flag without a value that runs on() when given.
  CLI::Option* flag(const std::string& name, const std::string& help, std::function<void()> on) {
    return app_.add_flag_callback(name, std::move(on), wrap(help));
  }
  /// A positional argument (a file, say), stored into *out.
  CLI::Option* positional(const std::string& name, std::string* out, const std::string& help) {
    return app_.add_option(name, *out, wrap(help))->type_name("");
  }

  /// Parses the command line. @return -1 to go on, 0 after --help, 2 after an error (printed).
  int parse(int argc, char** argv) {
    try {
      app_.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
      std::cout << app_.help();
      return 0;
    } catch (const CLI::ParseError& e) {
      return error(message(e));
    }
    return -1;
  }
  /// Prints "PROGRAM: what (see --help)". @return 2, the usage-error exit code.
  int error(const std::string& what) const {
    std::cerr << program_ << ": " << what << " (see --help)\n";
    return 2;
  }

 private:
  CLI::Option* add(const std::string& name, const std::string& help, const std::string& needs, Parse parse,
                   const std::string& type, bool repeatable) {
    needs_[name] = needs;
    CLI::Option* o = app_.add_option(
        name,
        [this, parse, repeatable](const CLI::results_t& r) {
          // One value: the last occurrence; repeatable: every occurrence, in order.
          for (std::size_t k = repeatable ? 0 : r.size() - 1; k < r.size(); ++k) {
            const std::string e = parse(r[k]);
            if (!e.empty()) {
              fail(e);
              return false;
            }
          }
          return true;
        },
        wrap(help));
    o->expected(1)->type_name(type)->multi_option_policy(repeatable ? CLI::MultiOptionPolicy::TakeAll
                                                                     : CLI::MultiOptionPolicy::TakeLast);
    return o;
  }
  static constexpr std::size_t kHelpWidth = 100;  ///< columns of --help
  static constexpr std::size_t kNameColumn = 30;  ///< where the descriptions start
  /// text broken at spaces so that each line ends before kHelpWidth when it starts at `indent`.
  static std::string wrap(const std::string& text, std::size_t indent = kNameColumn) {
    const std::size_t width = kHelpWidth - indent;
    std::string out, line;
    std::size_t at = 0;
    while (at <= text.size()) {
      std::size_t end = text.find(' ', at);
      if (end == std::string::npos) end = text.size();
      const std::string word = text.substr(at, end - at);
      if (!line.empty() && line.size() + 1 + word.size() > width) {
        out += line + "\n";
        line.clear();
      }
      line += (line.empty() ? "" : " ") + word;
      at = end + 1;
    }
    return out + line;
  }
  void fail(const std::string& e) {
    if (first_error_.empty()) first_error_ = e;
  }
  /// The tools' wording for CLI11's errors: our parse's message, an unknown option, a missing value.
  std::string message(const CLI::ParseError& e) const {
    if (!first_error_.empty()) return first_error_;
    const std::vector<std::string> extras = app_.remaining();
    if (!extras.empty()) {
      return extras.front().rfind("-", 0) == 0 ? "unknown option '" + extras.front() + "'"
                                               : "unexpected argument '" + extras.front() + "'";
    }
    // A value missing or malformed: CLI11 names the option; the longest name it contains.
    const std::string what = e.what();
    const std::string* best = nullptr;
    std::size_t best_len = 0;
    for (const auto& [name, needs] : needs_) {
      for (std::size_t at = what.find(name); at != std::string::npos; at = what.find(name, at + 1)) {
        const std::size_t end = at + name.size();
        const bool whole = end == what.size() || !(std::isalnum(static_cast<unsigned char>(what[end])) || what[end] == '-');
        if (whole && name.size() > best_len) {
          best = &needs;
          best_len = name.size();
        }
      }
    }
    return best != nullptr ? *best : what;
  }

  std::string program_;
  CLI::App app_;
  std::map<std::string, std::string> needs_;  ///< per option: the error when its value is missing
  std::string first_error_;
};

}  // namespace eta::sim::cli
