// cli_channel.cc: the CLI's channel to magfiltd: transport security and call credentials.
#include <fstream>

#include <grpcpp/security/credentials.h>

#include "client/address.h"
#include "client/cli.h"

namespace magfilt::cli {
namespace {

std::string read_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(what + " " + path + ": cannot read it");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool wants_tls(const Context& c) { return !c.tls_ca_file.empty() || !c.tls_cert_file.empty(); }

}  // namespace

std::string read_token_file(const std::string& path) {
  std::string text = read_file(path, "--token-file");
  auto end = text.find('\n');
  std::string line = text.substr(0, end);
  auto first = line.find_first_not_of(" \t\r");
  auto last = line.find_last_not_of(" \t\r");
  if (first == std::string::npos) throw std::runtime_error("--token-file " + path + ": empty");
  return line.substr(first, last - first + 1);
}

std::string Context::check() const {
  if (tls_cert_file.empty() != tls_key_file.empty()) {
    return "--tls-cert and --tls-key go together";
  }
  try {
    if (!tls_ca_file.empty()) read_file(tls_ca_file, "--tls-ca");
    if (!tls_cert_file.empty()) read_file(tls_cert_file, "--tls-cert");
    if (!tls_key_file.empty()) read_file(tls_key_file, "--tls-key");
  } catch (const std::exception& e) {
    return e.what();
  }
  bool local = is_unix_target(server) || is_loopback_host(target_host(server));
  if (insecure && wants_tls(*this)) return "--insecure and --tls-* exclude each other";
  if (insecure && !token.empty() && !local) {
    return "refusing to send the token in plaintext to " + server +
           " (drop --insecure and use TLS, e.g. --tls-ca)";
  }
  return "";
}

std::shared_ptr<grpc::ChannelCredentials> Context::credentials() const {
  std::shared_ptr<grpc::ChannelCredentials> transport;
  if (wants_tls(*this) ||
      !(insecure || is_unix_target(server) || is_loopback_host(target_host(server)))) {
    grpc::SslCredentialsOptions o;
    if (!tls_ca_file.empty()) o.pem_root_certs = read_file(tls_ca_file, "--tls-ca");
    if (!tls_cert_file.empty()) {
      o.pem_cert_chain = read_file(tls_cert_file, "--tls-cert");
      o.pem_private_key = read_file(tls_key_file, "--tls-key");
    }
    transport = grpc::SslCredentials(o);
  } else if (is_unix_target(server)) {
    transport = grpc::experimental::LocalCredentials(UDS);
  } else if (is_loopback_host(target_host(server))) {
    // local credentials count as secure for gRPC, so call credentials may ride on them;
    // they talk to a daemon's loopback port whatever it serves there without TLS.
    transport = grpc::experimental::LocalCredentials(LOCAL_TCP);
  } else {
    return grpc::InsecureChannelCredentials();
  }
  if (token.empty()) return transport;
  return grpc::CompositeChannelCredentials(transport, grpc::AccessTokenCredentials(token));
}

std::unique_ptr<v1::JobService::Stub> Context::stub() const {
  // short reconnect backoff: watch resumes soon after a daemon restart.
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 200);
  args.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
  // long watch streams: a ping every 30 s keeps NAT and proxies from dropping them and
  // notices a dead daemon.
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 30000);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 10000);
  args.SetInt(GRPC_ARG_MAX_RECEIVE_MESSAGE_LENGTH, 64 << 20);
  return v1::JobService::NewStub(grpc::CreateCustomChannel(server, credentials(), args));
}

}  // namespace magfilt::cli
