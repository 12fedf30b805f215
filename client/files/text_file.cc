#include "client/files/text_file.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace pumatune::cli {

absl::Status FileError(const std::string& path, absl::string_view what, absl::string_view problem) {
  return absl::InvalidArgumentError(absl::StrCat(what, " '", path, "': ", problem));
}

absl::StatusOr<std::string> ReadTextFile(const std::string& path, absl::string_view what) {
  // An ifstream opens a directory on Linux and then reads nothing, which would pass for an empty
  // file.
  if (std::filesystem::is_directory(path)) {
    return FileError(path, what, "cannot read (a directory)");
  }
  std::ifstream in(path);
  if (!in) return FileError(path, what, absl::StrCat("cannot read (", std::strerror(errno), ")"));
  std::error_code error;
  const uintmax_t size = std::filesystem::file_size(path, error);
  if (!error && size > kMaxTextFileBytes) {
    return FileError(path, what,
                     absl::StrFormat("%d bytes, more than the %d MiB such a file may have", size,
                                     kMaxTextFileBytes >> 20));
  }
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

absl::StatusOr<nlohmann::json> ReadJsonFile(const std::string& path, absl::string_view what) {
  absl::StatusOr<std::string> text = ReadTextFile(path, what);
  if (!text.ok()) return text.status();
  try {
    return nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    return FileError(path, what, absl::StrCat("malformed JSON: ", e.what()));
  }
}

}  // namespace pumatune::cli
