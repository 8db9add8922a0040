#include "server/auth_credentials.h"

#include <grpc/grpc.h>
#include <grpc/grpc_security.h>

#include <string>
#include <string_view>
#include <vector>

#include "engine/common/file_access.h"
#include "engine/common/status_macros.h"

namespace automoma::server {
namespace {

std::string_view View(const grpc_slice& slice) {
  return {reinterpret_cast<const char*>(GRPC_SLICE_START_PTR(slice)), GRPC_SLICE_LENGTH(slice)};
}

// State of the C processor; owned by the core credentials (destroyed with them).
struct ProcessorState {
  std::shared_ptr<const AuthPolicy> policy;
  AuthRejectionObserver on_rejection;
};

// Runs inline on the gRPC thread that received the headers (a hash and a
// few comparisons: no need for gRPC's blocking-processor thread hop).
void Process(void* state, grpc_auth_context* /*context*/, const grpc_metadata* md, size_t num_md,
             grpc_process_auth_metadata_done_cb done, void* user_data) {
  const auto* s = static_cast<const ProcessorState*>(state);
  std::string_view path;
  std::vector<std::string_view> authorization;
  std::vector<grpc_metadata> consumed;
  for (size_t i = 0; i < num_md; ++i) {
    const std::string_view key = View(md[i].key);
    if (key == ":path") path = View(md[i].value);
    if (key == "authorization") {
      authorization.push_back(View(md[i].value));
      consumed.push_back(md[i]);  // removed from the call: handlers never see tokens
    }
  }
  const absl::Status verdict = s->policy->Check(path, authorization);
  if (verdict.ok()) {
    done(user_data, consumed.data(), consumed.size(), nullptr, 0, GRPC_STATUS_OK, nullptr);
    return;
  }
  if (s->on_rejection) s->on_rejection(verdict);
  const std::string message(verdict.message());  // copied by gRPC before `done` returns
  done(user_data, nullptr, 0, nullptr, 0, static_cast<grpc_status_code>(verdict.code()),
       message.c_str());
}

void DestroyState(void* state) { delete static_cast<ProcessorState*>(state); }

// grpc::ServerCredentials over core credentials built here. AddPortToServer
// is the hook ServerBuilder calls (a private virtual of the public class);
// the core server takes its own reference to the credentials.
class CoreServerCredentials final : public grpc::ServerCredentials {
 public:
  explicit CoreServerCredentials(grpc_server_credentials* creds) : creds_(creds) {}
  ~CoreServerCredentials() override { grpc_server_credentials_release(creds_); }

  void SetAuthMetadataProcessor(const std::shared_ptr<grpc::AuthMetadataProcessor>&) override {
    // The processor is attached at construction (MakeServerCredentials).
  }

 private:
  int AddPortToServer(const std::string& addr, grpc_server* server) override {
    return grpc_server_add_http2_port(server, addr.c_str(), creds_);
  }

  grpc_server_credentials* creds_;
};

struct Pem {
  std::string cert_chain, private_key, client_ca;
};

absl::StatusOr<Pem> ReadPem(const TlsConfig& tls) {
  Pem pem;
  AUTOMOMA_ASSIGN_OR_RETURN(pem.cert_chain, ReadFile(tls.cert_file, "tls.cert_file"));
  AUTOMOMA_ASSIGN_OR_RETURN(pem.private_key, ReadFile(tls.key_file, "tls.key_file"));
  if (!tls.client_ca_file.empty()) {
    AUTOMOMA_ASSIGN_OR_RETURN(pem.client_ca, ReadFile(tls.client_ca_file, "tls.client_ca_file"));
  }
  return pem;
}

grpc_ssl_client_certificate_request_type ClientCertificatePolicy(const TlsConfig& tls) {
  if (tls.client_ca_file.empty()) return GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE;
  return tls.require_client_cert ? GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY
                                 : GRPC_SSL_REQUEST_CLIENT_CERTIFICATE_AND_VERIFY;
}

}  // namespace

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const TlsConfig& tls, std::shared_ptr<const AuthPolicy> policy,
    AuthRejectionObserver on_rejection) {
  if (!tls.enabled() && policy == nullptr) return grpc::InsecureServerCredentials();
  grpc_server_credentials* creds = nullptr;
  if (tls.enabled()) {
    AUTOMOMA_ASSIGN_OR_RETURN(const Pem pem, ReadPem(tls));
    grpc_ssl_pem_key_cert_pair pair = {pem.private_key.c_str(), pem.cert_chain.c_str()};
    // gRPC copies the PEM strings.
    creds = grpc_ssl_server_credentials_create_ex(
        pem.client_ca.empty() ? nullptr : pem.client_ca.c_str(), &pair, 1,
        ClientCertificatePolicy(tls), nullptr);
  } else {
    creds = grpc_insecure_server_credentials_create();
  }
  if (creds == nullptr) return absl::InvalidArgumentError("gRPC refused the TLS configuration");
  if (policy != nullptr) {
    grpc_auth_metadata_processor processor;
    processor.process = &Process;
    processor.destroy = &DestroyState;
    processor.state = new ProcessorState{std::move(policy), std::move(on_rejection)};
    grpc_server_credentials_set_auth_metadata_processor(creds, processor);
  }
  return std::make_shared<CoreServerCredentials>(creds);
}

}  // namespace automoma::server
