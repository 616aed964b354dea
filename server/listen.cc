// listen.cc: address parsing and per-address server credentials.
#include "server/listen.h"

#include <charconv>
#include <fstream>
#include <sstream>

#include <grpcpp/security/server_credentials.h>

namespace magfilt {

ListenAddress parse_listen(const std::string& spec) {
  ListenAddress a;
  a.spec = spec;
  if (spec.rfind("unix:", 0) == 0) {
    a.unix_socket = true;
    a.path = spec.substr(5);
    // gRPC's unix:///abs form: one leading "//" means an authority we do not take.
    if (a.path.rfind("//", 0) == 0) a.path = a.path.substr(2);
    if (a.path.empty()) throw ListenError("--listen " + spec + ": unix:PATH needs a path");
    a.loopback = true;
    return a;
  }
  std::string port;
  if (!spec.empty() && spec[0] == '[') {
    auto close = spec.find(']');
    if (close == std::string::npos || close + 1 >= spec.size() || spec[close + 1] != ':') {
      throw ListenError("--listen " + spec + ": expected [IPv6]:PORT");
    }
    a.host = spec.substr(1, close - 1);
    port = spec.substr(close + 2);
  } else {
    auto colon = spec.rfind(':');
    if (colon == std::string::npos || spec.find(':') != colon) {
      throw ListenError("--listen " + spec + ": expected HOST:PORT, [IPv6]:PORT or unix:PATH");
    }
    a.host = spec.substr(0, colon);
    port = spec.substr(colon + 1);
  }
  int p = -1;
  auto r = std::from_chars(port.data(), port.data() + port.size(), p);
  if (a.host.empty() || r.ec != std::errc() || r.ptr != port.data() + port.size() || p < 0 ||
      p > 65535) {
    throw ListenError("--listen " + spec + ": port must be in [0, 65535] and the host given");
  }
  a.loopback = is_loopback_host(a.host);
  return a;
}

std::string read_pem(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw ListenError(what + " " + path + ": cannot read it");
  std::ostringstream s;
  s << in.rdbuf();
  if (s.str().find("-----BEGIN") == std::string::npos) {
    throw ListenError(what + " " + path + ": not a PEM file");
  }
  return s.str();
}

std::shared_ptr<grpc::ServerCredentials> server_credentials(const ListenAddress& addr,
                                                            const TlsOptions& tls, bool insecure,
                                                            bool* plaintext) {
  *plaintext = false;
  if (addr.unix_socket) return grpc::experimental::LocalServerCredentials(UDS);
  if (tls.enabled()) {
    if (tls.key_file.empty()) throw ListenError("--tls-cert needs --tls-key");
    grpc::SslServerCredentialsOptions o(
        tls.client_ca_file.empty() ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                                   : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
    if (!tls.client_ca_file.empty())
      o.pem_root_certs = read_pem(tls.client_ca_file, "--tls-client-ca");
    o.pem_key_cert_pairs.push_back(
        {read_pem(tls.key_file, "--tls-key"), read_pem(tls.cert_file, "--tls-cert")});
    return grpc::SslServerCredentials(o);
  }
  if (!tls.key_file.empty() || !tls.client_ca_file.empty()) {
    throw ListenError("--tls-key and --tls-client-ca need --tls-cert");
  }
  // loopback: peers are on this machine; local credentials let clients send tokens.
  if (addr.loopback) return grpc::experimental::LocalServerCredentials(LOCAL_TCP);
  if (!insecure) {
    throw ListenError("refusing to serve " + addr.spec +
                      " (not loopback) without TLS: give --tls-cert and --tls-key, or say "
                      "--insecure to serve plaintext to the network");
  }
  *plaintext = true;
  return grpc::InsecureServerCredentials();
}

}  // namespace magfilt
