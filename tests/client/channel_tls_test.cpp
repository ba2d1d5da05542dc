// Tests of client/channel.h with TLS: certificates made for the test with the openssl command
// (skipped where it is missing). A client that trusts the server's certificate is served; one
// without TLS, or trusting another CA, or (mutual TLS) without its own certificate is refused.
#include <grpcpp/security/server_credentials.h>
#include <gtest/gtest.h>

#include <cstdlib>

#include "client/channel.h"
#include "client/exit_codes.h"
#include "client/grasp_client.h"
#include "tests/client/fake_grasp_service.h"
#include "tests/client/test_support.h"

namespace graspd::client {
namespace {

using testing::FakeServer;
using testing::ReadText;
using testing::TempDir;

class ChannelTls : public ::testing::Test {
 protected:
  void SetUp() override {
    // Self-signed, one day, the names a loopback test uses.
    for (const std::string name : {"server", "client", "stranger"}) {
      const std::string command =
          "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=" + name +
          " -addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " + dir_.File(name + ".key") +
          " -out " + dir_.File(name + ".pem") + " >/dev/null 2>&1";
      if (std::system(command.c_str()) != 0) GTEST_SKIP() << "no working openssl command";
    }
  }

  std::shared_ptr<grpc::ServerCredentials> ServerCredentials(bool require_client_certificate) {
    grpc::SslServerCredentialsOptions options(
        require_client_certificate ? GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY
                                   : GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
    options.pem_key_cert_pairs.push_back(
        {ReadText(dir_.File("server.key")), ReadText(dir_.File("server.pem"))});
    if (require_client_certificate) options.pem_root_certs = ReadText(dir_.File("client.pem"));
    return grpc::SslServerCredentials(options);
  }

  grpc::StatusCode ListPlugins(const std::string& target, const TlsFiles& tls) {
    GraspClient client(MakeChannel(ResolveTarget({target}), tls), CallOptions{5.0, ""});
    v1::ListPluginsResponse response;
    return client.ListPlugins(&response).error_code();
  }

  TempDir dir_;
};

// Trusting the server's certificate: served. No TLS or another CA: refused (UNAVAILABLE).
TEST_F(ChannelTls, ServerAuthentication) {
  FakeServer server({}, ServerCredentials(false));
  TlsFiles trusted;
  trusted.ca_file = dir_.File("server.pem");
  EXPECT_EQ(ListPlugins(server.address(), trusted), grpc::StatusCode::OK);
  EXPECT_EQ(ListPlugins(server.address(), TlsFiles{}), grpc::StatusCode::UNAVAILABLE);
  TlsFiles wrong_ca;
  wrong_ca.ca_file = dir_.File("stranger.pem");
  EXPECT_EQ(ListPlugins(server.address(), wrong_ca), grpc::StatusCode::UNAVAILABLE);
}

// An ipv4: list has no host name; --tls-server-name says which name the certificate carries.
TEST_F(ChannelTls, ServerNameForAddressLists) {
  FakeServer first({}, ServerCredentials(false));
  FakeServer second({}, ServerCredentials(false));
  TlsFiles tls;
  tls.ca_file = dir_.File("server.pem");
  tls.server_name = "localhost";
  EXPECT_EQ(ListPlugins(first.address() + "," + second.address(), tls), grpc::StatusCode::OK);
  tls.server_name = "graspd.elsewhere";
  EXPECT_EQ(ListPlugins(first.address() + "," + second.address(), tls),
            grpc::StatusCode::UNAVAILABLE);
}

// Mutual TLS: with the client certificate the server knows, served; without it, refused.
TEST_F(ChannelTls, MutualAuthentication) {
  FakeServer server({}, ServerCredentials(true));
  TlsFiles tls;
  tls.ca_file = dir_.File("server.pem");
  EXPECT_EQ(ListPlugins(server.address(), tls), grpc::StatusCode::UNAVAILABLE);
  tls.cert_file = dir_.File("client.pem");
  tls.key_file = dir_.File("client.key");
  EXPECT_EQ(ListPlugins(server.address(), tls), grpc::StatusCode::OK);
  tls.cert_file = dir_.File("stranger.pem");
  tls.key_file = dir_.File("stranger.key");
  EXPECT_EQ(ListPlugins(server.address(), tls), grpc::StatusCode::UNAVAILABLE);
}

// A certificate without its key, or an unreadable file, is a usage error naming the flag.
TEST_F(ChannelTls, RefusesIncompleteTlsFlags) {
  TlsFiles half;
  half.cert_file = dir_.File("client.pem");
  EXPECT_THROW(MakeChannel(ResolveTarget({"127.0.0.1:1"}), half), CommandError);
  TlsFiles missing;
  missing.ca_file = dir_.File("nope.pem");
  try {
    MakeChannel(ResolveTarget({"127.0.0.1:1"}), missing);
    ADD_FAILURE() << "no error";
  } catch (const CommandError& e) {
    EXPECT_EQ(e.exit_code(), kExitUsage);
    EXPECT_NE(std::string(e.what()).find("--tls-ca"), std::string::npos);
  }
}

}  // namespace
}  // namespace graspd::client
