// The coordinator's command line (server/service/coordinator_options.h): its defaults, both
// spellings of every flag, the environment when a flag is absent and the flag beating it, each bad
// flag or value rejected with exit code 2 and a message naming the flag (and the variable it came
// from), --help and --version exiting 0.
#include "server/service/coordinator_options.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "gtest/gtest.h"

namespace pumatune::server {
namespace {

constexpr const char* kVariables[] = {"PUMATUNE_LISTEN",
                                      "PUMATUNE_WORKER_LISTEN",
                                      "PUMATUNE_DB",
                                      "PUMATUNE_TOKEN",
                                      "PUMATUNE_TOKEN_FILE",
                                      "PUMATUNE_WORKER_TOKENS_FILE",
                                      "PUMATUNE_TLS_CERT",
                                      "PUMATUNE_TLS_KEY",
                                      "PUMATUNE_TASK_DEADLINE",
                                      "PUMATUNE_MAX_RUNNING_JOBS",
                                      "PUMATUNE_MAX_WORKER_STREAMS"};

struct Parsed {
  std::optional<int> exit_code;
  CoordinatorOptions options;
  std::string out, err;
};

// Every test starts with none of the coordinator's variables set (whatever the shell that runs
// it exports) and leaves the environment as it found it.
class CoordinatorOptionsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : kVariables) {
      if (const char* value = std::getenv(name)) saved_.emplace_back(name, value);
      unsetenv(name);
    }
  }
  void TearDown() override {
    for (const char* name : kVariables) unsetenv(name);
    for (const auto& [name, value] : saved_) setenv(name.c_str(), value.c_str(), 1);
  }

  static Parsed Parse(const std::vector<std::string>& args) {
    std::vector<const char*> argv = {"pumatune-coordinator"};
    for (const std::string& arg : args) argv.push_back(arg.c_str());
    Parsed parsed;
    std::ostringstream out, err;
    parsed.exit_code = ParseCoordinatorOptions(static_cast<int>(argv.size()), argv.data(),
                                               parsed.options, out, err);
    parsed.out = out.str();
    parsed.err = err.str();
    return parsed;
  }

  // A file in the test's temporary directory holding `text`; its path.
  static std::string WriteFile(const std::string& name, const std::string& text) {
    std::string path =
        ::testing::TempDir() + "/coordinator_options." + std::to_string(getpid()) + "." + name;
    std::ofstream(path) << text;
    return path;
  }

 private:
  std::vector<std::pair<std::string, std::string>> saved_;
};

TEST_F(CoordinatorOptionsTest, Defaults) {
  const Parsed p = Parse({});
  ASSERT_FALSE(p.exit_code.has_value()) << p.err;
  EXPECT_EQ(p.err, "");
  EXPECT_EQ(p.options.listen, "0.0.0.0:50051");
  EXPECT_EQ(p.options.worker_listen, "0.0.0.0:50052");
  EXPECT_EQ(p.options.db, "pumatune.db");
  EXPECT_EQ(p.options.token, "");
  EXPECT_EQ(p.options.worker_tokens, "");
  EXPECT_EQ(p.options.tls_cert, "");
  EXPECT_EQ(p.options.tls_key, "");
  EXPECT_EQ(p.options.task_deadline, absl::Seconds(30));
  EXPECT_EQ(p.options.max_running_jobs, 4);
  EXPECT_EQ(p.options.max_worker_streams, 1024);
  EXPECT_EQ(p.options.metrics_listen, "");  // off
  EXPECT_EQ(p.options.http_listen, "");     // off
}

TEST_F(CoordinatorOptionsTest, EveryFlagTakesEqualsAndSpaceSpellings) {
  const std::string token_file = WriteFile("token", "s3cret-from-file\nsecond line\n");
  const std::vector<std::pair<std::string, std::string>> flags = {
      {"--listen", "127.0.0.1:6001"},
      {"--worker-listen", "127.0.0.1:6002"},
      {"--db", "/tmp/x.db"},
      {"--token-file", token_file},
      {"--worker-tokens", "/etc/pumatune/workers"},
      {"--tls-cert", "cert.pem"},
      {"--tls-key", "key.pem"},
      {"--task-deadline", "1m30s"},
      {"--max-running-jobs", "17"},
      {"--max-worker-streams", "9"},
      {"--metrics-listen", "0.0.0.0:9464"},
      {"--http-listen", "127.0.0.1:8080"},
  };
  for (const bool equals : {true, false}) {
    SCOPED_TRACE(equals ? "--flag=value" : "--flag value");
    std::vector<std::string> args;
    for (const auto& [flag, value] : flags) {
      if (equals) {
        args.push_back(flag + "=" + value);
      } else {
        args.push_back(flag);
        args.push_back(value);
      }
    }
    const Parsed p = Parse(args);
    ASSERT_FALSE(p.exit_code.has_value()) << p.err;
    EXPECT_EQ(p.options.listen, "127.0.0.1:6001");
    EXPECT_EQ(p.options.worker_listen, "127.0.0.1:6002");
    EXPECT_EQ(p.options.db, "/tmp/x.db");
    EXPECT_EQ(p.options.token, "s3cret-from-file");
    EXPECT_EQ(p.options.worker_tokens, "/etc/pumatune/workers");
    EXPECT_EQ(p.options.tls_cert, "cert.pem");
    EXPECT_EQ(p.options.tls_key, "key.pem");
    EXPECT_EQ(p.options.task_deadline, absl::Seconds(90));
    EXPECT_EQ(p.options.max_running_jobs, 17);
    EXPECT_EQ(p.options.max_worker_streams, 9);
    EXPECT_EQ(p.options.metrics_listen, "0.0.0.0:9464");
    EXPECT_EQ(p.options.http_listen, "127.0.0.1:8080");
  }
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--token=abc"}, std::vector<std::string>{"--token", "abc"}}) {
    const Parsed p = Parse(args);
    ASSERT_FALSE(p.exit_code.has_value()) << p.err;
    EXPECT_EQ(p.options.token, "abc");
  }
  // "--flag=" is an empty value, not a flag that takes the next argument as its value.
  const Parsed empty = Parse({"--token=", "--db", "d.db"});
  ASSERT_FALSE(empty.exit_code.has_value()) << empty.err;
  EXPECT_EQ(empty.options.token, "");
  EXPECT_EQ(empty.options.db, "d.db");
  const Parsed ms = Parse({"--task-deadline", "500ms"});
  ASSERT_FALSE(ms.exit_code.has_value()) << ms.err;
  EXPECT_EQ(ms.options.task_deadline, absl::Milliseconds(500));
}

TEST_F(CoordinatorOptionsTest, AFlagGivenTwiceTakesItsLastValue) {
  const Parsed p = Parse({"--max-running-jobs", "2", "--max-running-jobs=3"});
  ASSERT_FALSE(p.exit_code.has_value()) << p.err;
  EXPECT_EQ(p.options.max_running_jobs, 3);
}

TEST_F(CoordinatorOptionsTest, TheEnvironmentIsUsedWhenAFlagIsAbsent) {
  setenv("PUMATUNE_LISTEN", "10.0.0.1:7001", 1);
  setenv("PUMATUNE_WORKER_LISTEN", "10.0.0.1:7002", 1);
  setenv("PUMATUNE_DB", "env.db", 1);
  setenv("PUMATUNE_TOKEN", "env-token", 1);
  setenv("PUMATUNE_WORKER_TOKENS_FILE", "env-workers", 1);
  setenv("PUMATUNE_TLS_CERT", "env-cert.pem", 1);
  setenv("PUMATUNE_TLS_KEY", "env-key.pem", 1);
  setenv("PUMATUNE_TASK_DEADLINE", "2m", 1);
  setenv("PUMATUNE_MAX_RUNNING_JOBS", "8", 1);
  setenv("PUMATUNE_MAX_WORKER_STREAMS", "100", 1);
  const Parsed p = Parse({});
  ASSERT_FALSE(p.exit_code.has_value()) << p.err;
  EXPECT_EQ(p.options.listen, "10.0.0.1:7001");
  EXPECT_EQ(p.options.worker_listen, "10.0.0.1:7002");
  EXPECT_EQ(p.options.db, "env.db");
  EXPECT_EQ(p.options.token, "env-token");
  EXPECT_EQ(p.options.worker_tokens, "env-workers");
  EXPECT_EQ(p.options.tls_cert, "env-cert.pem");
  EXPECT_EQ(p.options.tls_key, "env-key.pem");
  EXPECT_EQ(p.options.task_deadline, absl::Minutes(2));
  EXPECT_EQ(p.options.max_running_jobs, 8);
  EXPECT_EQ(p.options.max_worker_streams, 100);

  unsetenv("PUMATUNE_TOKEN");
  setenv("PUMATUNE_TOKEN_FILE", WriteFile("env-token", "from-env-file\n").c_str(), 1);
  const Parsed from_file = Parse({});
  ASSERT_FALSE(from_file.exit_code.has_value()) << from_file.err;
  EXPECT_EQ(from_file.options.token, "from-env-file");
}

TEST_F(CoordinatorOptionsTest, AFlagBeatsItsVariable) {
  setenv("PUMATUNE_LISTEN", "10.0.0.1:7001", 1);
  setenv("PUMATUNE_DB", "env.db", 1);
  setenv("PUMATUNE_TOKEN", "env-token", 1);
  setenv("PUMATUNE_TASK_DEADLINE", "2m", 1);
  // A bad value in the environment is not looked at when the flag is given.
  setenv("PUMATUNE_MAX_RUNNING_JOBS", "many", 1);
  setenv("PUMATUNE_MAX_WORKER_STREAMS", "0", 1);
  const Parsed p =
      Parse({"--listen=127.0.0.1:1", "--db", "flag.db", "--token", "flag-token",
             "--task-deadline=5s", "--max-running-jobs", "6", "--max-worker-streams=7"});
  ASSERT_FALSE(p.exit_code.has_value()) << p.err;
  EXPECT_EQ(p.options.listen, "127.0.0.1:1");
  EXPECT_EQ(p.options.db, "flag.db");
  EXPECT_EQ(p.options.token, "flag-token");
  EXPECT_EQ(p.options.task_deadline, absl::Seconds(5));
  EXPECT_EQ(p.options.max_running_jobs, 6);
  EXPECT_EQ(p.options.max_worker_streams, 7);
}

TEST_F(CoordinatorOptionsTest, BadFlagsAndValuesExitTwoNamingTheFlag) {
  const std::string token_file = WriteFile("good-token", "t\n");
  const std::string empty_file = WriteFile("empty-token", "");
  const struct {
    std::vector<std::string> args;
    std::string message;  // a part of stderr
  } cases[] = {
      {{"--task-deadline", "soon"},
       "--task-deadline: expected a duration such as 30s, 500ms or "
       "2m, got 'soon'"},
      {{"--task-deadline=0s"}, "--task-deadline: must be in (0, 24h], got '0s'"},
      {{"--task-deadline=25h"}, "--task-deadline: must be in (0, 24h], got '25h'"},
      {{"--max-running-jobs", "257"},
       "--max-running-jobs: must be an integer in [1, 256], got "
       "'257'"},
      {{"--max-running-jobs=0"}, "--max-running-jobs: must be an integer in [1, 256], got '0'"},
      {{"--max-running-jobs", "four"},
       "--max-running-jobs: must be an integer in [1, 256], got "
       "'four'"},
      {{"--max-worker-streams=1.5"},
       "--max-worker-streams: must be an integer in [1, 65536], got "
       "'1.5'"},
      {{"--max-worker-streams", "65537"}, "--max-worker-streams: must be an integer"},
      {{"--no-such-flag"}, "--no-such-flag"},
      {{"--no-such-flag=1"}, "--no-such-flag"},
      {{"stray"}, "stray"},
      {{"--listen"}, "--listen"},
      {{"--listen="}, "--listen: must not be empty"},
      {{"--worker-listen", ""}, "--worker-listen: must not be empty"},
      {{"--db="}, "--db: must not be empty"},
      {{"--token", "a", "--token-file", token_file},
       "--token and --token-file: give one or neither"},
      {{"--token-file", "/nonexistent/token"},
       "--token-file: expected a readable file with the token on its first line, got "
       "'/nonexistent/token'"},
      {{"--token-file", empty_file},
       "--token-file: expected a readable file with the token on its first line"},
      // As the worker's: gRPC sends a token as metadata, printable ASCII without spaces.
      {{"--token", "two words"}, "--token: expected printable ASCII without spaces, got '…'"},
      {{"--token-file", WriteFile("spaced", "two words\n")},
       "--token-file: expected printable ASCII without spaces on the file's first line"},
      {{"--tls-cert", "cert.pem"}, "--tls-cert and --tls-key: give both or neither"},
      {{"--tls-key=key.pem"}, "--tls-key and --tls-cert: give both or neither"},
      {{"--metrics-listen=9464"},
       "--metrics-listen: expected HOST:PORT with a port in [0, 65535], or empty for none, got "
       "'9464'"},
      {{"--http-listen", "localhost:http"}, "--http-listen: expected HOST:PORT"},
      {{"--http-listen=:70000"}, "--http-listen: expected HOST:PORT"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args.empty() ? "" : c.args[0]);
    const Parsed p = Parse(c.args);
    EXPECT_EQ(p.exit_code, 2);
    EXPECT_NE(p.err.find(c.message), std::string::npos) << p.err;
    EXPECT_EQ(p.err.find("(from "), std::string::npos) << p.err;
    EXPECT_EQ(p.out, "");
  }
  // The whole line for one of them.
  EXPECT_EQ(Parse({"--max-running-jobs=300"}).err,
            "pumatune-coordinator: --max-running-jobs: must be an integer in [1, 256], got "
            "'300'\n");
}

TEST_F(CoordinatorOptionsTest, BadValuesFromTheEnvironmentNameTheVariableToo) {
  const struct {
    const char* variable;
    const char* value;
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {"PUMATUNE_TASK_DEADLINE",
       "soon",
       {},
       "--task-deadline: expected a duration such as 30s, 500ms or 2m, got 'soon' (from "
       "PUMATUNE_TASK_DEADLINE)"},
      {"PUMATUNE_MAX_RUNNING_JOBS",
       "x",
       {},
       "--max-running-jobs: must be an integer in [1, 256], got 'x' (from "
       "PUMATUNE_MAX_RUNNING_JOBS)"},
      {"PUMATUNE_MAX_WORKER_STREAMS",
       "0",
       {},
       "--max-worker-streams: must be an integer in [1, 65536], got '0' (from "
       "PUMATUNE_MAX_WORKER_STREAMS)"},
      {"PUMATUNE_LISTEN", "", {}, "--listen: must not be empty (from PUMATUNE_LISTEN)"},
      {"PUMATUNE_TOKEN_FILE",
       "/nonexistent/t",
       {},
       "--token-file: expected a readable file with the token on its first line, got "
       "'/nonexistent/t' (from PUMATUNE_TOKEN_FILE)"},
      {"PUMATUNE_TOKEN",
       "a",
       {"--token-file", WriteFile("t2", "t\n")},
       "--token (from PUMATUNE_TOKEN) and --token-file: give one or neither"},
      {"PUMATUNE_TLS_KEY",
       "key.pem",
       {},
       "--tls-key (from PUMATUNE_TLS_KEY) and --tls-cert: give both or neither"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.variable);
    setenv(c.variable, c.value, 1);
    const Parsed p = Parse(c.args);
    unsetenv(c.variable);
    EXPECT_EQ(p.exit_code, 2);
    EXPECT_NE(p.err.find(c.message), std::string::npos) << p.err;
  }
}

TEST_F(CoordinatorOptionsTest, HelpAndVersionExitZero) {
  const Parsed help = Parse({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_EQ(help.err, "");
  for (const char* text : {"--listen", "--worker-listen", "--db", "--token", "--token-file",
                           "--worker-tokens", "--tls-cert", "--tls-key", "--task-deadline",
                           "--max-running-jobs", "--max-worker-streams", "--version"}) {
    EXPECT_NE(help.out.find(text), std::string::npos) << text;
  }
  for (const char* variable : kVariables) {
    EXPECT_NE(help.out.find(variable), std::string::npos) << variable;
  }
  // --help wins over a bad value elsewhere on the line.
  EXPECT_EQ(Parse({"--max-running-jobs", "0", "--help"}).exit_code, 0);

  const Parsed version = Parse({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find(PUMATUNE_VERSION), std::string::npos) << version.out;
}

}  // namespace
}  // namespace pumatune::server
