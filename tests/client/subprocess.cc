#include "tests/client/subprocess.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

namespace pumatune::cli::test {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

Completed RunPumatune(const std::vector<std::string>& args, const std::string& dir) {
  static int run = 0;
  const std::string stem =
      dir + "/pumatune." + std::to_string(getpid()) + "." + std::to_string(run++);
  const std::string out_path = stem + ".out", err_path = stem + ".err";

  std::vector<std::string> argv_storage = {PUMATUNE_BINARY};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_storage) argv.push_back(arg.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  Completed completed;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) {
    completed.err = "posix_spawn failed: " + std::to_string(spawned);
    return completed;
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) completed.exit_code = WEXITSTATUS(status);
  completed.out = ReadFile(out_path);
  completed.err = ReadFile(err_path);
  return completed;
}

}  // namespace pumatune::cli::test
