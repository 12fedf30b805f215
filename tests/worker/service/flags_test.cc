// pumatune-worker's command line as a subprocess: bad values exit 2 naming the flag (from the
// command line or the environment), --help exits 0, and SIGTERM while dialing exits 0.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

struct Completed {
  int exit_code = -1;  // -1 if it did not exit normally
  std::string out, err;
};

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs the worker with `args` and `env` ("NAME=value"), sending SIGTERM after `term_after` if
// that is positive; stdout and stderr captured through files.
Completed RunWorker(const std::vector<std::string>& args, std::vector<std::string> env = {},
                    std::chrono::milliseconds term_after = std::chrono::milliseconds(0)) {
  static int run = 0;
  const std::string stem =
      ::testing::TempDir() + "/worker." + std::to_string(getpid()) + "." + std::to_string(run++);
  std::vector<std::string> argv_storage = {PUMATUNE_WORKER_BINARY};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv, envp;
  for (std::string& arg : argv_storage) argv.push_back(arg.data());
  argv.push_back(nullptr);
  for (std::string& variable : env) envp.push_back(variable.data());
  envp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, (stem + ".out").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, (stem + ".err").c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  Completed completed;
  const int spawned = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return completed;
  if (term_after.count() > 0) {
    std::this_thread::sleep_for(term_after);
    kill(pid, SIGTERM);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status)) completed.exit_code = WEXITSTATUS(status);
  completed.out = ReadFile(stem + ".out");
  completed.err = ReadFile(stem + ".err");
  return completed;
}

TEST(WorkerFlagsTest, HelpExitsZeroAndListsEveryFlag) {
  const Completed c = RunWorker({"--help"});
  EXPECT_EQ(c.exit_code, 0) << c.err;
  for (const char* flag : {"--coordinator", "--threads", "--token", "--health-listen", "--name",
                           "--tls-ca", "PUMATUNE_COORDINATOR", "PUMATUNE_THREADS"}) {
    EXPECT_NE(c.out.find(flag), std::string::npos) << flag;
  }
}

TEST(WorkerFlagsTest, BadValuesExitTwoNamingTheFlag) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--threads", "0"}, "--threads"},
      {{"--threads", "abc"}, "--threads"},
      {{"--threads", "100000"}, "--threads"},
      {{"--coordinator", "nohost"}, "--coordinator"},
      {{"--coordinator", "host:99999"}, "--coordinator"},
      {{"--health-listen", "x"}, "--health-listen"},
      {{"--name", "two words"}, "--name"},
      {{"--tls-ca", "/nonexistent/ca.pem"}, "--tls-ca"},
      {{"--no-such-flag"}, "--no-such-flag"},
  };
  for (const auto& [args, flag] : cases) {
    const Completed c = RunWorker(args);
    EXPECT_EQ(c.exit_code, 2) << flag;
    EXPECT_NE(c.err.find(flag), std::string::npos) << flag << ": " << c.err;
  }
}

TEST(WorkerFlagsTest, TheEnvironmentIsCheckedAndTheFlagBeatsIt) {
  const Completed from_env = RunWorker({}, {"PUMATUNE_THREADS=abc"});
  EXPECT_EQ(from_env.exit_code, 2);
  EXPECT_NE(from_env.err.find("--threads"), std::string::npos) << from_env.err;
  EXPECT_NE(from_env.err.find("PUMATUNE_THREADS"), std::string::npos) << from_env.err;

  // The flag's good value wins over the variable's bad one; the worker then dials a closed port
  // until SIGTERM, and exits 0.
  const Completed flag_wins = RunWorker({"--threads", "1", "--coordinator", "127.0.0.1:1"},
                                        {"PUMATUNE_THREADS=abc"}, std::chrono::milliseconds(500));
  EXPECT_EQ(flag_wins.exit_code, 0) << flag_wins.err;
  EXPECT_NE(flag_wins.err.find("with 1 threads"), std::string::npos) << flag_wins.err;
}

}  // namespace
