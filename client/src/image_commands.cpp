#include "image_commands.hpp"

#include <fstream>
#include <iostream>

#include "errors.hpp"
#include "seekd/v1/maps.grpc.pb.h"
#include "seekd/v1/objects.grpc.pb.h"
#include "seekd/v1/search.grpc.pb.h"
#include "table.hpp"

namespace seekd::client {
namespace {

struct ImageArgs {
  std::string object, file, image_id, search_id, output;
  std::int64_t event = 0;
};

using Context = std::function<std::unique_ptr<grpc::ClientContext>()>;
using ChannelFn = std::function<std::shared_ptr<grpc::Channel>()>;

bool Save(const std::string& bytes, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  if (out.flush()) return true;
  std::cerr << "seekctl: cannot write '" << path << "'\n";
  return false;
}

void AddImage(CLI::App& image, std::shared_ptr<ImageArgs> args, ChannelFn channel, Context ctx,
              const std::string& server, std::function<int()>& command) {
  CLI::App* add = image.add_subcommand("add", "Add a reference photo (PNG or JPEG) of an object");
  add->add_option("object", args->object, "Object name or id")->required();
  add->add_option("file", args->file, "The photo")->required();
  add->callback([=, &command, &server] {
    command = [=, &server] {
      v1::AddObjectImageRequest request;
      request.set_object(args->object);
      if (!ReadFile(args->file, request.mutable_data())) return 2;
      v1::ObjectImage image;
      auto status =
          v1::ObjectService::NewStub(channel())->AddObjectImage(ctx().get(), request, &image);
      if (!status.ok()) return Fail(status, server);
      std::cout << "added " << image.id() << " to " << image.object() << ": " << image.width()
                << "x" << image.height() << " " << image.media_type() << ", " << image.features()
                << " features\n";
      return 0;
    };
  });
}

void ListAndDeleteImages(CLI::App& image, std::shared_ptr<ImageArgs> args, ChannelFn channel,
                         Context ctx, const std::string& server, std::function<int()>& command) {
  CLI::App* list = image.add_subcommand("list", "List an object's reference photos");
  list->add_option("object", args->object, "Object name or id")->required();
  list->callback([=, &command, &server] {
    command = [=, &server] {
      v1::ListObjectImagesRequest request;
      request.set_object(args->object);
      v1::ListObjectImagesResponse response;
      auto status =
          v1::ObjectService::NewStub(channel())->ListObjectImages(ctx().get(), request, &response);
      if (!status.ok()) return Fail(status, server);
      Table t({"ID", "OBJECT", "TYPE", "SIZE", "BYTES", "ADDED"});
      for (const auto& i : response.images()) {
        t.AddRow({i.id(), i.object(), i.media_type(),
                  std::to_string(i.width()) + "x" + std::to_string(i.height()),
                  std::to_string(i.bytes()), i.created_at()});
      }
      t.Print(std::cout);
      return 0;
    };
  });
  CLI::App* del = image.add_subcommand("delete", "Delete a reference photo");
  del->add_option("id", args->image_id, "Image id, e.g. img-3")->required();
  del->callback([=, &command, &server] {
    command = [=, &server] {
      v1::DeleteObjectImageRequest request;
      request.set_image_id(args->image_id);
      v1::DeleteObjectImageResponse response;
      auto status =
          v1::ObjectService::NewStub(channel())->DeleteObjectImage(ctx().get(), request, &response);
      if (!status.ok()) return Fail(status, server);
      std::cout << "deleted " << args->image_id << "\n";
      return 0;
    };
  });
}

void AddPhoto(CLI::App& search, std::shared_ptr<ImageArgs> args, ChannelFn channel, Context ctx,
              const std::string& server, std::function<int()>& command) {
  CLI::App* photo =
      search.add_subcommand("photo", "Save the photo of a detection (a JPEG with its outline)");
  photo->add_option("id", args->search_id, "Search id")->required();
  photo->add_option("--event", args->event, "The detection event's sequence number (#N)")
      ->required()
      ->check(CLI::PositiveNumber);
  photo->add_option("--object", args->object, "Which object's photo (default: the first)");
  photo->add_option("-o,--output", args->output, "File to write")->required();
  photo->callback([=, &command, &server] {
    command = [=, &server] {
      v1::GetDetectionImageRequest request;
      request.set_search_id(args->search_id);
      request.set_sequence(args->event);
      request.set_object(args->object);
      v1::DetectionImage image;
      auto status =
          v1::SearchService::NewStub(channel())->GetDetectionImage(ctx().get(), request, &image);
      if (!status.ok()) return Fail(status, server);
      if (!Save(image.data(), args->output)) return 2;
      std::cout << "wrote " << args->output << ": " << image.object() << " (" << image.photo_id()
                << ", " << image.data().size() << " bytes)\n";
      return 0;
    };
  });
}

void AddRender(CLI::App& map, std::shared_ptr<ImageArgs> args, ChannelFn channel, Context ctx,
               const std::string& server, std::function<int()>& command) {
  CLI::App* render = map.add_subcommand("render", "Save the map as a PNG with its furniture");
  render->add_option("map", args->object, "Map id or name")->required();
  render->add_option("-o,--output", args->output, "File to write")->required();
  render->callback([=, &command, &server] {
    command = [=, &server] {
      v1::RenderMapRequest request;
      request.set_map(args->object);
      v1::RenderedMap picture;
      auto status = v1::MapService::NewStub(channel())->RenderMap(ctx().get(), request, &picture);
      if (!status.ok()) return Fail(status, server);
      if (!Save(picture.data(), args->output)) return 2;
      std::cout << "wrote " << args->output << ": map " << picture.map_id() << " ("
                << picture.data().size() << " bytes)\n";
      return 0;
    };
  });
}

}  // namespace

void RegisterImageCommands(CLI::App& map, CLI::App& object, CLI::App& search, ChannelFn channel,
                           const std::string& server, const double& timeout_s,
                           std::function<int()>& command) {
  auto args = std::make_shared<ImageArgs>();
  Context ctx = [&timeout_s] { return CallContext(timeout_s); };
  CLI::App* image = object.add_subcommand("image", "Reference photos the detector recognises");
  image->require_subcommand(1);
  AddImage(*image, args, channel, ctx, server, command);
  ListAndDeleteImages(*image, args, channel, ctx, server, command);
  AddRender(map, args, channel, ctx, server, command);
  AddPhoto(search, args, std::move(channel), ctx, server, command);
}

}  // namespace seekd::client
