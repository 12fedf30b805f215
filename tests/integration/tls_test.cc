// TLS (SPEC 7 Security): a coordinator with a certificate serves a worker and the CLI that trust
// it, and refuses plaintext clients.
#include <gtest/gtest.h>

#include <cstdlib>

#include "absl/strings/str_cat.h"
#include "tests/integration/cluster.h"

namespace pumatune::integration {
namespace {

class TlsTest : public ClusterTest {};

TEST_F(TlsTest, AJobRunsOverTlsAndPlaintextClientsAreRefused) {
  const std::string cert = dir() + "/cert.pem", key = dir() + "/key.pem";
  // A self-signed certificate for 127.0.0.1, made with Debian's openssl.
  const std::string openssl = absl::StrCat(
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost -addext "
      "subjectAltName=IP:127.0.0.1,DNS:localhost -keyout ",
      key, " -out ", cert, " 2>", dir(), "/openssl.err");
  ASSERT_EQ(std::system(openssl.c_str()), 0) << "openssl could not make a certificate";

  CoordinatorConfig config;
  config.tls_cert = cert;
  config.tls_key = key;
  ASSERT_TRUE(StartCoordinator(config).ok());
  ASSERT_TRUE(StartWorker("", 1, {"--tls-ca=" + cert}).ok());

  absl::StatusOr<CliRun> run =
      RunCli({"submit", "--preset", "paper", "--generations", "1", "--watch", "--tls-ca", cert});
  ASSERT_TRUE(run.ok()) << run.status();
  EXPECT_EQ(run->exit_code, 0) << run->out << run->err;

  absl::StatusOr<CliRun> plaintext = RunCli({"jobs"});
  ASSERT_TRUE(plaintext.ok()) << plaintext.status();
  EXPECT_EQ(plaintext->exit_code, 1) << plaintext->out << plaintext->err;
}

}  // namespace
}  // namespace pumatune::integration
