// pumatune-worker's command line as a subprocess: bad values exit 2 naming the flag (from the
// command line or the environment), --help exits 0, and SIGTERM while dialing exits 0.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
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
  for (const char* flag :
       {"--coordinator", "--threads", "--token", "--token-file", "--health-listen", "--name",
        "--tls-ca", "PUMATUNE_COORDINATOR", "PUMATUNE_THREADS", "PUMATUNE_TOKEN_FILE"}) {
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
      {{"--token-file", "/nonexistent/token"}, "--token-file"},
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

// A file under the test's temporary directory holding `text`, removed at the end of the scope.
struct TempFile {
  TempFile(const std::string& name, const std::string& text)
      : path(::testing::TempDir() + "/" + name + "." + std::to_string(getpid())) {
    std::ofstream(path) << text;
  }
  ~TempFile() { std::remove(path.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  const std::string path;
};

TEST(WorkerFlagsTest, TokenFileFirstLineIsTheToken) {
  // The first line is the token (as a Docker secret's file, ending in a newline); the lines after
  // it are not read. The worker then dials a closed port until SIGTERM, and exits 0.
  const TempFile good("token-good", "s3cret-token\nnot read: two words\n");
  const Completed from_flag =
      RunWorker({"--token-file", good.path, "--coordinator", "127.0.0.1:1", "--threads", "1"}, {},
                std::chrono::milliseconds(500));
  EXPECT_EQ(from_flag.exit_code, 0) << from_flag.err;
  const Completed from_env =
      RunWorker({"--coordinator", "127.0.0.1:1", "--threads", "1"},
                {"PUMATUNE_TOKEN_FILE=" + good.path}, std::chrono::milliseconds(500));
  EXPECT_EQ(from_env.exit_code, 0) << from_env.err;
  // An empty PUMATUNE_TOKEN beside the file is no token: the file's token counts.
  const Completed empty_token = RunWorker({"--coordinator", "127.0.0.1:1", "--threads", "1"},
                                          {"PUMATUNE_TOKEN=", "PUMATUNE_TOKEN_FILE=" + good.path},
                                          std::chrono::milliseconds(500));
  EXPECT_EQ(empty_token.exit_code, 0) << empty_token.err;
  // The token itself is never printed.
  for (const Completed* c : {&from_flag, &from_env, &empty_token}) {
    EXPECT_EQ(c->err.find("s3cret"), std::string::npos) << c->err;
  }
}

TEST(WorkerFlagsTest, BadTokenFilesExitTwoNamingTheFlagAndTheVariable) {
  const TempFile empty("token-empty", "");
  const TempFile blank_first("token-blank", "\ntoken-on-line-two\n");
  const TempFile spaces("token-spaces", "two words\n");
  const TempFile crlf("token-crlf", "token\r\n");
  for (const std::string& path : {empty.path, blank_first.path, spaces.path, crlf.path}) {
    const Completed c = RunWorker({"--token-file", path});
    EXPECT_EQ(c.exit_code, 2) << path;
    EXPECT_NE(c.err.find("--token-file"), std::string::npos) << path << ": " << c.err;
    EXPECT_NE(c.err.find(path), std::string::npos) << path << ": " << c.err;
    EXPECT_EQ(c.err.find("two words"), std::string::npos) << "the file's text printed: " << c.err;
  }
  const Completed from_env = RunWorker({}, {"PUMATUNE_TOKEN_FILE=/nonexistent/token"});
  EXPECT_EQ(from_env.exit_code, 2);
  EXPECT_NE(from_env.err.find("--token-file"), std::string::npos) << from_env.err;
  EXPECT_NE(from_env.err.find("PUMATUNE_TOKEN_FILE"), std::string::npos) << from_env.err;
}

TEST(WorkerFlagsTest, TokenAndTokenFileTogetherExitTwoNamingBoth) {
  const TempFile good("token-both", "file-token\n");
  const Completed flags = RunWorker({"--token", "flag-token", "--token-file", good.path});
  EXPECT_EQ(flags.exit_code, 2);
  EXPECT_NE(flags.err.find("--token and --token-file"), std::string::npos) << flags.err;

  const Completed env =
      RunWorker({}, {"PUMATUNE_TOKEN=env-token", "PUMATUNE_TOKEN_FILE=" + good.path});
  EXPECT_EQ(env.exit_code, 2);
  for (const char* name : {"--token", "--token-file", "PUMATUNE_TOKEN", "PUMATUNE_TOKEN_FILE"}) {
    EXPECT_NE(env.err.find(name), std::string::npos) << name << ": " << env.err;
  }
  for (const Completed* c : {&flags, &env}) {
    EXPECT_EQ(c->err.find("flag-token"), std::string::npos) << c->err;
    EXPECT_EQ(c->err.find("env-token"), std::string::npos) << c->err;
  }
}

}  // namespace
