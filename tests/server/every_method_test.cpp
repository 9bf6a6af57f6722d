// Every method of every seekd service, found from the descriptors (so a new method is covered
// without editing this file), called with an empty request and with hostile ones: none may
// answer UNKNOWN or INTERNAL (the status guard turns an exception that escaped a handler into
// INTERNAL and logs it, so the guard's log line is watched too) or a status message over the
// limit.
#include <google/protobuf/descriptor.h>
#include <google/protobuf/dynamic_message.h>
#include <grpcpp/generic/generic_stub.h>

#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>

#include "seekd/v1/common.pb.h"
#include "seekd/v1/robots.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"
#include "server_fixture.hpp"

namespace seekd::testing {
namespace {

namespace pb = google::protobuf;

// What a hostile client puts in every field.
struct Hostility {
  std::string text;
  double number;
  std::int64_t integer;
};

void Fill(pb::Message& m, const Hostility& h, int depth) {
  const pb::Descriptor* d = m.GetDescriptor();
  const pb::Reflection* r = m.GetReflection();
  for (int i = 0; i < d->field_count(); ++i) {
    const pb::FieldDescriptor* f = d->field(i);
    if (f->containing_oneof() && i > 0 &&
        f->containing_oneof() == d->field(i - 1)->containing_oneof()) {
      continue;  // one member per oneof
    }
    const bool rep = f->is_repeated();
    switch (f->cpp_type()) {
      case pb::FieldDescriptor::CPPTYPE_STRING:
        rep ? r->AddString(&m, f, h.text) : r->SetString(&m, f, h.text);
        break;
      case pb::FieldDescriptor::CPPTYPE_DOUBLE:
        rep ? r->AddDouble(&m, f, h.number) : r->SetDouble(&m, f, h.number);
        break;
      case pb::FieldDescriptor::CPPTYPE_FLOAT:
        rep ? r->AddFloat(&m, f, static_cast<float>(h.number))
            : r->SetFloat(&m, f, static_cast<float>(h.number));
        break;
      case pb::FieldDescriptor::CPPTYPE_INT32:
        rep ? r->AddInt32(&m, f, static_cast<std::int32_t>(h.integer))
            : r->SetInt32(&m, f, static_cast<std::int32_t>(h.integer));
        break;
      case pb::FieldDescriptor::CPPTYPE_INT64:
        rep ? r->AddInt64(&m, f, h.integer) : r->SetInt64(&m, f, h.integer);
        break;
      case pb::FieldDescriptor::CPPTYPE_UINT32:
        rep ? r->AddUInt32(&m, f, static_cast<std::uint32_t>(h.integer))
            : r->SetUInt32(&m, f, static_cast<std::uint32_t>(h.integer));
        break;
      case pb::FieldDescriptor::CPPTYPE_UINT64:
        rep ? r->AddUInt64(&m, f, static_cast<std::uint64_t>(h.integer))
            : r->SetUInt64(&m, f, static_cast<std::uint64_t>(h.integer));
        break;
      case pb::FieldDescriptor::CPPTYPE_BOOL:
        rep ? r->AddBool(&m, f, true) : r->SetBool(&m, f, true);
        break;
      case pb::FieldDescriptor::CPPTYPE_ENUM:  // a value no enum declares
        rep ? r->AddEnumValue(&m, f, 97) : r->SetEnumValue(&m, f, 97);
        break;
      case pb::FieldDescriptor::CPPTYPE_MESSAGE:
        if (depth < 3) Fill(rep ? *r->AddMessage(&m, f) : *r->MutableMessage(&m, f), h, depth + 1);
        break;
    }
  }
}

// Every service declared in the API's files.
std::vector<const pb::ServiceDescriptor*> Services() {
  std::vector<const pb::ServiceDescriptor*> services;
  for (const char* file :
       {"seekd/v1/common.proto", "seekd/v1/maps.proto", "seekd/v1/locations.proto",
        "seekd/v1/objects.proto", "seekd/v1/search.proto", "seekd/v1/robots.proto",
        "seekd/v1/operations.proto"}) {
    const pb::FileDescriptor* f = pb::DescriptorPool::generated_pool()->FindFileByName(file);
    EXPECT_NE(f, nullptr) << file;
    for (int i = 0; f && i < f->service_count(); ++i) services.push_back(f->service(i));
  }
  return services;
}

// Calls `method` with `request` through the generic stub (one message, then half-close, which
// fits unary and server-streaming methods alike); returns the final status.
grpc::Status Call(grpc::GenericStub& stub, const pb::MethodDescriptor* method,
                  const pb::Message& request) {
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::CompletionQueue cq;
  const std::string path = "/" + method->service()->full_name() + "/" + method->name();
  auto call = stub.PrepareCall(&ctx, path, &cq);
  void* tag;
  bool ok;
  auto step = [&](std::intptr_t id) {
    EXPECT_TRUE(cq.Next(&tag, &ok));
    EXPECT_EQ(reinterpret_cast<std::intptr_t>(tag), id);
    return ok;
  };
  call->StartCall(reinterpret_cast<void*>(1));
  step(1);
  std::string bytes = request.SerializeAsString();
  grpc::Slice slice(bytes);
  grpc::ByteBuffer buffer(&slice, 1);
  call->Write(buffer, reinterpret_cast<void*>(2));
  step(2);
  call->WritesDone(reinterpret_cast<void*>(3));
  step(3);
  for (grpc::ByteBuffer response;;) {
    call->Read(&response, reinterpret_cast<void*>(4));
    if (!step(4)) break;
  }
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(5));
  step(5);
  return status;
}

// Counts the log lines that contain a phrase, on the default logger while it lives.
class PhraseCounter final : public spdlog::sinks::base_sink<std::mutex> {
 public:
  explicit PhraseCounter(std::string phrase) : phrase_(std::move(phrase)) {}
  int count() const { return count_.load(); }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    if (std::string_view(msg.payload.data(), msg.payload.size()).find(phrase_) !=
        std::string_view::npos) {
      ++count_;
    }
  }
  void flush_() override {}

 private:
  const std::string phrase_;
  std::atomic<int> count_{0};
};

struct EveryMethodTest : ServerTest {
  void SetUp() override {
    escaped = std::make_shared<PhraseCounter>("an exception escaped the handler");
    spdlog::default_logger()->sinks().push_back(escaped);
    ServerTest::SetUp();
  }
  void TearDown() override {
    ServerTest::TearDown();
    auto& sinks = spdlog::default_logger()->sinks();
    sinks.erase(std::remove(sinks.begin(), sinks.end(), escaped), sinks.end());
  }
  std::shared_ptr<PhraseCounter> escaped;
};

TEST_F(EveryMethodTest, NoMethodAnswersUnknownInternalOrAnOverlongMessage) {
  ImportArena();
  grpc::GenericStub stub(channel);
  pb::DynamicMessageFactory factory;
  const Hostility kinds[] = {
      {std::string(10'000, 'x'), std::numeric_limits<double>::quiet_NaN(), -1},
      {"", std::numeric_limits<double>::infinity(), std::numeric_limits<std::int64_t>::max()},
      {"arena", 1e308, 1 << 30},
      {"\u202e' OR 1=1; --\n\t", -1e-300, std::numeric_limits<std::int64_t>::min()},
      {"caf\xe9 \xff\xfe", 0.5, 7},  // Latin-1 and stray bytes: not UTF-8
  };
  int calls = 0;
  for (const pb::ServiceDescriptor* service : Services()) {
    for (int i = 0; i < service->method_count(); ++i) {
      const pb::MethodDescriptor* method = service->method(i);
      std::unique_ptr<pb::Message> empty(factory.GetPrototype(method->input_type())->New());
      std::vector<std::unique_ptr<pb::Message>> requests;
      requests.push_back(std::move(empty));
      for (const Hostility& h : kinds) {
        requests.emplace_back(factory.GetPrototype(method->input_type())->New());
        Fill(*requests.back(), h, 0);
      }
      for (const auto& request : requests) {
        const grpc::Status status = Call(stub, method, *request);
        ++calls;
        EXPECT_NE(status.error_code(), grpc::StatusCode::UNKNOWN)
            << method->full_name() << ": " << status.error_message();
        EXPECT_NE(status.error_code(), grpc::StatusCode::INTERNAL)
            << method->full_name() << ": " << status.error_message();
        // The 10,000-character values are quoted by a short prefix, well under the guard's cut.
        EXPECT_LE(status.error_message().size(), 400u) << method->full_name();
      }
    }
  }
  EXPECT_GE(calls, 6 * 25);  // six requests for each of the 25+ methods
  EXPECT_EQ(escaped->count(), 0) << "the status guard caught an escaped exception";
}

// A proto3 string whose bytes are not UTF-8 fails gRPC's own parse of the request, before any
// handler runs; it is the caller's mistake and is answered so.
TEST_F(EveryMethodTest, AStringThatIsNotUtf8IsAnInvalidArgument) {
  ImportArena();
  v1::ImportLocationsRequest request;
  request.set_map("arena");
  request.set_geojson(R"({"type": "FeatureCollection", "features": [], "name": "caf)"
                      "\xe9\"}");
  v1::ImportLocationsResponse response;
  const grpc::Status status = locations->ImportLocations(Ctx().get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
  EXPECT_NE(status.error_message().find("UTF-8"), std::string::npos) << status.error_message();
  EXPECT_EQ(escaped->count(), 0);
}

// Regression: a GeoJSON "type" of the wrong JSON kind answered UNKNOWN.
TEST_F(EveryMethodTest, ImportLocationsNamesATypeOfTheWrongKind) {
  v1::Map map;
  ASSERT_TRUE(maps->ImportMap(Ctx().get(), ArenaImport(), &map).ok());
  for (const char* body : {R"({"type": 1})", R"({"type": "FeatureCollection", "features": [
                            {"type": 7}]})",
                           R"({"type": null})"}) {
    v1::ImportLocationsRequest request;
    request.set_map("arena");
    request.set_geojson(body);
    v1::ImportLocationsResponse response;
    const grpc::Status status = locations->ImportLocations(Ctx().get(), request, &response);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << body << " -> " << status.error_message();
  }
}

}  // namespace
}  // namespace seekd::testing
