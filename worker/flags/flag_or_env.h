// Command lines on CLI11 for the coordinator, the worker and the benchmarks: a flag's value from
// the command line, else from its environment variable, named by its source in errors; and the
// exit codes every binary promises (0 after --help or --version, 2 for bad input).
#pragma once

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "CLI/CLI.hpp"
#include "absl/status/status.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace pumatune::flags {

inline constexpr int kExitUsage = 2;

// A flag's raw value and where it came from.
struct Raw {
  std::string value;
  std::string source;  // "" for the command line, else the environment variable
};

// The flag's value if it was given on the command line, else the variable's if it is set (even to
// ""), else nullopt. `value` is what CLI11 stored for `flag`.
inline std::optional<Raw> Lookup(const CLI::App& app, const std::string& flag,
                                 const std::string& value, const char* variable) {
  if (app.count(flag) > 0) return Raw{value, ""};
  if (const char* env = std::getenv(variable)) return Raw{env, variable};
  return std::nullopt;
}

// HOST:PORT with a non-empty host and a port in [min_port, 65535]; IPv6 hosts in brackets.
inline bool IsHostPort(const std::string& value, int min_port) {
  const size_t colon = value.rfind(':');
  if (colon == std::string::npos || colon == 0) return false;
  int port = 0;
  return absl::SimpleAtoi(absl::string_view(value).substr(colon + 1), &port) && port >= min_port &&
         port <= 65535;
}

// " (from VARIABLE)" when the value came from the environment, else "".
inline std::string SourceNote(const Raw& raw) {
  return raw.source.empty() ? "" : absl::StrCat(" (from ", raw.source, ")");
}

// INVALID_ARGUMENT "FLAG: REASON, got 'VALUE'", then SourceNote: e.g. "--threads: expected an
// integer in [1, 1024], got 'abc' (from PUMATUNE_THREADS)".
inline absl::Status BadValue(const std::string& flag, const Raw& raw, absl::string_view reason) {
  return absl::InvalidArgumentError(
      absl::StrCat(flag, ": ", reason, ", got '", raw.value, "'", SourceNote(raw)));
}

// An address to listen on, HOST:PORT (port 0: a free one) or empty for none, from `flag` or else
// `variable`, into `out` (left as it is when neither is set).
inline absl::Status ListenAddress(const CLI::App& app, const std::string& flag,
                                  const std::string& value, const char* variable,
                                  std::string& out) {
  const std::optional<Raw> raw = Lookup(app, flag, value, variable);
  if (!raw.has_value()) return absl::OkStatus();
  if (!raw->value.empty() && !IsHostPort(raw->value, 0)) {
    return BadValue(flag, *raw, "expected HOST:PORT with a port in [0, 65535], or empty for none");
  }
  out = raw->value;
  return absl::OkStatus();
}

// A CLI11 transform (Option::transform) for an integer option: base 10 only (CLI11 alone reads
// "010" as octal and "-1" as 2^64 - 1 for an unsigned type) and at least `min`; CLI11 names the
// flag: "--calls: must be an integer >= 1, got '0'".
template <typename T>
CLI::Validator IntegerAtLeast(T min) {
  return CLI::Validator(
      [min](std::string& input) {
        T n{};
        if (!absl::SimpleAtoi(input, &n) || n < min) {
          return absl::StrCat("must be an integer >= ", min, ", got '", input, "'");
        }
        input = absl::StrCat(n);
        return std::string();
      },
      "");
}

// argv with every "--flag=" of an option that takes a value passed as "--flag" "" (up to a "--").
// CLI11 2.1 reads "--flag=" as "--flag" and takes the next argument, even another flag, as its
// value; Abseil's flags, and a script's `--token="$TOKEN"`, mean an empty value.
inline std::vector<std::string> SplitEmptyValues(const CLI::App& app, int argc,
                                                 const char* const* argv) {
  std::vector<std::string> args;
  bool options_ended = false;
  for (int i = 0; i < argc; ++i) {
    const std::string arg = argv[i];
    const std::string name = arg.substr(0, arg.size() - 1);
    const CLI::Option* option = nullptr;
    if (i > 0 && !options_ended && arg.size() > 3 && arg.rfind("--", 0) == 0 &&
        arg.find('=') == arg.size() - 1) {
      option = app.get_option_no_throw(name);
    }
    if (option != nullptr && option->get_items_expected_max() > 0) {
      args.push_back(name);
      args.push_back("");
    } else {
      args.push_back(arg);
    }
    options_ended = options_ended || (i > 0 && arg == "--");
  }
  return args;
}

// Parses argv into `app`. Returns nullopt to go on, else the exit code: 0 after --help or
// --version (printed on `out`), kExitUsage for a bad flag or value (CLI11's message, which names
// the flag, on `err`).
inline std::optional<int> Parse(CLI::App& app, int argc, const char* const* argv,
                                std::ostream& out = std::cout, std::ostream& err = std::cerr) {
  const std::vector<std::string> args = SplitEmptyValues(app, argc, argv);
  std::vector<const char*> pointers;
  for (const std::string& arg : args) pointers.push_back(arg.c_str());
  try {
    app.parse(static_cast<int>(pointers.size()), pointers.data());
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; every other one is bad usage.
    return app.exit(e, out, err) == 0 ? 0 : kExitUsage;
  }
  return std::nullopt;
}

}  // namespace pumatune::flags
