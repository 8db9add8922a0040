#pragma once
// The credentials of the gRPC port: TLS (optionally mutual) or plaintext,
// and, with bearer tokens configured, the one place calls are authorized.
//
// Why an AuthMetadataProcessor and not a server interceptor: in gRPC 1.51
// an interceptor cannot fail a call before its handler runs (it can only
// TryCancel, which answers CANCELLED after the handler has started). The
// processor runs in the server's auth filter on every call of every service,
// with the call's ":path" and headers, and its status (UNAUTHENTICATED,
// PERMISSION_DENIED) is the call's: no handler, no interceptor, no request
// parsing happens for a refused call.
//
// grpc::InsecureServerCredentials() aborts on SetAuthMetadataProcessor in
// this gRPC version, so the port's credentials are built from gRPC's C API
// (grpc_ssl_server_credentials_create_ex / grpc_insecure_server_credentials_create,
// the same calls the C++ factories make) with the processor attached there,
// one path for TLS and plaintext alike.

#include <grpcpp/security/server_credentials.h>

#include <functional>
#include <memory>

#include "absl/status/statusor.h"
#include "server/auth_policy.h"
#include "server/config.h"

namespace automoma::server {

/// Called with every refusal (its code and message), for metrics and logs.
using AuthRejectionObserver = std::function<void(const absl::Status&)>;

/// Credentials for ServerBuilder::AddListeningPort: TLS when tls.enabled()
/// (client certificates per tls.client_ca_file / require_client_cert),
/// plaintext otherwise; `policy` (null = no tokens) checks every call.
/// Errors: NOT_FOUND for an unreadable PEM file.
absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const TlsConfig& tls, std::shared_ptr<const AuthPolicy> policy,
    AuthRejectionObserver on_rejection = nullptr);

}  // namespace automoma::server
