// listen.h: magfiltd's listening addresses and the transport security of each.
//   unix:PATH        Unix-domain socket, gRPC local credentials; file mode set after bind.
//   loopback:PORT    (127.0.0.0/8, ::1, localhost) local credentials, or TLS when given.
//   any other host   TLS required (--tls-cert/--tls-key, optional --tls-client-ca for
//                    mutual TLS), or plaintext only with --insecure (logged as a warning).
#pragma once

#include <grpcpp/grpcpp.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "client/address.h"

namespace magfilt {

struct TlsOptions {
  std::string cert_file;       // PEM certificate chain of the server
  std::string key_file;        // PEM private key
  std::string client_ca_file;  // PEM CA bundle: clients must present a certificate it signed
  bool enabled() const { return !cert_file.empty(); }
};

struct ListenAddress {
  std::string spec;  // as given
  bool unix_socket = false;
  std::string path;  // unix_socket: the socket file
  std::string host;  // TCP: host without brackets
  bool loopback = false;
};

class ListenError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// throws ListenError for a malformed address.
ListenAddress parse_listen(const std::string& spec);

// the credentials to serve `addr` with; throws ListenError when a non-loopback address has
// neither TLS nor `insecure`, or a TLS file cannot be read. *plaintext is set when the
// address will serve without any transport security (the caller logs the warning).
std::shared_ptr<grpc::ServerCredentials> server_credentials(const ListenAddress& addr,
                                                            const TlsOptions& tls, bool insecure,
                                                            bool* plaintext);

// a whole file, or ListenError naming it and `what` it is.
std::string read_pem(const std::string& path, const std::string& what);

}  // namespace magfilt
