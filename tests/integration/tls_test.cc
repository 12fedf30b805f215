// TLS (SPEC 7 Security): a coordinator with a certificate serves a worker and the CLI that trust
// it, and refuses plaintext clients; a bad key is named at start.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "tests/integration/cluster.h"

namespace pumatune::integration {
namespace {

class TlsTest : public ClusterTest {
 protected:
  // A coordinator with this pair, expected to exit at start: its stderr.
  std::string RefusedWith(const std::string& cert, const std::string& key) {
    CoordinatorConfig config;
    config.tls_cert = cert;
    config.tls_key = key;
    EXPECT_FALSE(StartCoordinator(config).ok());
    const std::optional<int> status = coordinator().WaitExit(absl::Seconds(30));
    // A bad flag value exits 2, as every bad input of the binaries.
    EXPECT_TRUE(status.has_value() && WIFEXITED(*status) && WEXITSTATUS(*status) == 2);
    return coordinator().Stderr();
  }
};

// A self-signed certificate for 127.0.0.1 and its key, made with Debian's openssl.
void MakeCertificate(const std::string& dir, const std::string& cert, const std::string& key) {
  const std::string openssl = absl::StrCat(
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost -addext "
      "subjectAltName=IP:127.0.0.1,DNS:localhost -keyout ",
      key, " -out ", cert, " 2>>", dir, "/openssl.err");
  ASSERT_EQ(std::system(openssl.c_str()), 0) << "openssl could not make a certificate";
}

TEST_F(TlsTest, AKeyThatIsNotTheCertificatesOrNotAKeyIsNamedAtStart) {
  const std::string cert = dir() + "/cert.pem", key = dir() + "/key.pem";
  const std::string other_cert = dir() + "/other-cert.pem", other_key = dir() + "/other-key.pem";
  MakeCertificate(dir(), cert, key);
  MakeCertificate(dir(), other_cert, other_key);
  std::string err = RefusedWith(cert, other_key);
  EXPECT_TRUE(absl::StrContains(err, absl::StrCat("--tls-key: gRPC refuses the pair of '",
                                                  other_key, "' and --tls-cert '", cert)))
      << err;
  EXPECT_FALSE(absl::StrContains(err, "cannot listen")) << err;

  const std::string garbage = dir() + "/garbage.pem";
  std::ofstream(garbage) << "not a key\n";
  err = RefusedWith(cert, garbage);
  EXPECT_TRUE(
      absl::StrContains(err, absl::StrCat("--tls-key: '", garbage, "' holds no PEM private key")))
      << err;
  err = RefusedWith(garbage, key);
  EXPECT_TRUE(
      absl::StrContains(err, absl::StrCat("--tls-cert: '", garbage, "' holds no PEM certificate")))
      << err;

  // An EC key file starts with an EC PARAMETERS block before its key: it is accepted.
  const std::string ec_key = dir() + "/ec-key.pem", ec_cert = dir() + "/ec-cert.pem";
  const std::string openssl =
      absl::StrCat("openssl ecparam -genkey -name prime256v1 -out ", ec_key, " 2>>", dir(),
                   "/openssl.err && openssl req -x509 -key ", ec_key,
                   " -days 1 -subj /CN=localhost -addext subjectAltName=IP:127.0.0.1 -out ",
                   ec_cert, " 2>>", dir(), "/openssl.err");
  ASSERT_EQ(std::system(openssl.c_str()), 0) << "openssl could not make an EC certificate";
  CoordinatorConfig config;
  config.tls_cert = ec_cert;
  config.tls_key = ec_key;
  EXPECT_TRUE(StartCoordinator(config).ok()) << coordinator().Stderr();
}

TEST_F(TlsTest, AJobRunsOverTlsAndPlaintextClientsAreRefused) {
  const std::string cert = dir() + "/cert.pem", key = dir() + "/key.pem";
  MakeCertificate(dir(), cert, key);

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
