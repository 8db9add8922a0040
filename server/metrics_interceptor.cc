#include "server/metrics_interceptor.h"

#include <google/protobuf/descriptor.h>

#include <chrono>
#include <set>
#include <string>
#include <string_view>

#include "absl/strings/str_cat.h"
#include "automoma/v1/planner.pb.h"

namespace automoma::server {
namespace {

using grpc::experimental::InterceptionHookPoints;

class MetricsInterceptor : public grpc::experimental::Interceptor {
 public:
  MetricsInterceptor(Metrics* metrics, std::string method)
      : metrics_(metrics), method_(std::move(method)), start_(std::chrono::steady_clock::now()) {}

  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(InterceptionHookPoints::PRE_SEND_STATUS)) {
      const grpc::Status status = methods->GetSendStatus();
      const double latency =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
      metrics_->RecordRpc(method_, StatusCodeName(status.error_code()), latency);
    }
    methods->Proceed();
  }

 private:
  Metrics* metrics_;
  std::string method_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

std::string ShortMethodName(const char* full_method) {
  // The known methods, read once from the service's descriptor so a new RPC
  // in planner.proto gets its own label without an edit here.
  static const std::set<std::string, std::less<>>* const kKnown = [] {
    auto* known = new std::set<std::string, std::less<>>{
        "/grpc.health.v1.Health/Check", "/grpc.health.v1.Health/Watch",
        "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo",
        "/grpc.reflection.v1.ServerReflection/ServerReflectionInfo"};
    const google::protobuf::ServiceDescriptor* planner =
        automoma::v1::GetServerInfoRequest::descriptor()->file()->FindServiceByName("Planner");
    for (int i = 0; i < planner->method_count(); ++i) {
      known->insert(absl::StrCat("/", planner->full_name(), "/", planner->method(i)->name()));
    }
    return known;
  }();
  const std::string_view name = full_method ? full_method : "";
  if (!kKnown->contains(name)) return "unknown";
  constexpr std::string_view kPrefix = "/automoma.v1.Planner/";
  if (name.substr(0, kPrefix.size()) == kPrefix) return std::string(name.substr(kPrefix.size()));
  return std::string(name);
}

const char* StatusCodeName(int code) {
  static const char* const kNames[] = {"OK",
                                       "CANCELLED",
                                       "UNKNOWN",
                                       "INVALID_ARGUMENT",
                                       "DEADLINE_EXCEEDED",
                                       "NOT_FOUND",
                                       "ALREADY_EXISTS",
                                       "PERMISSION_DENIED",
                                       "RESOURCE_EXHAUSTED",
                                       "FAILED_PRECONDITION",
                                       "ABORTED",
                                       "OUT_OF_RANGE",
                                       "UNIMPLEMENTED",
                                       "INTERNAL",
                                       "UNAVAILABLE",
                                       "DATA_LOSS",
                                       "UNAUTHENTICATED"};
  if (code < 0 || code > 16) return "UNKNOWN";
  return kNames[code];
}

grpc::experimental::Interceptor* MetricsInterceptorFactory::CreateServerInterceptor(
    grpc::experimental::ServerRpcInfo* info) {
  return new MetricsInterceptor(metrics_, ShortMethodName(info->method()));
}

}  // namespace automoma::server
