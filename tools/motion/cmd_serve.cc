// motion serve DB [--host H] [--port P] [--table T] [--compare DB2]: the library in a web browser
// (docs/viewer.md). Read-only; bound to 127.0.0.1 unless --host says otherwise.
#include <atomic>
#include <chrono>
#include <iostream>
#include <thread>

#include "cli_interrupt.h"
#include "serve_api.h"
#include "serve_static.h"
#include "viewer_commands.h"

// After Eigen (through the headers above): httplib.h brings <resolv.h>, whose
// `_res` macro breaks Eigen's parameters of that name.
// clang-format off
#include <httplib.h>
// clang-format on

namespace motion::cli {
namespace {

void send(const ApiResponse& a, httplib::Response& res) {
  res.status = a.status;
  for (const auto& [k, v] : a.headers) res.set_header(k, v);
  res.set_header("Cache-Control", "no-store");
  res.set_content(a.body, a.content_type);
}

// The query parameters, each bounded in length; false (and a 400) for an overlong one.
bool params(const httplib::Request& req, ApiParams* out, httplib::Response& res) {
  for (const auto& [k, v] : req.params) {
    if (k.size() > kMaxParamLength || v.size() > kMaxParamLength) {
      send(api_error(400, "a parameter is longer than " + std::to_string(kMaxParamLength) + " bytes"), res);
      return false;
    }
    (*out)[k] = v;
  }
  return true;
}

void route(httplib::Server& svr, const char* path, ApiResponse (LibraryApi::*call)(const ApiParams&), LibraryApi* api) {
  svr.Get(path, [api, call](const httplib::Request& req, httplib::Response& res) {
    ApiParams p;
    if (params(req, &p, res)) send((api->*call)(p), res);
  });
}

void serve_page(const httplib::Request& req, httplib::Response& res) {
  StaticFile f;
  std::string body;
  if (!find_static_file(req.path, &f)) return send(api_error(404, "no such page or API call"), res);
  if (!read_static_file(f.path, &body))
    return send(api_error(500, "the page's file is missing (run scripts/setup): " + req.path), res);
  res.set_content(body, f.content_type);
}

}  // namespace

int run_serve(const Args& args) {
  const std::string host = args.get("--host", "127.0.0.1");
  int port = 0;
  std::string error;
  if (!parse_frame_option(args, "--port", 8470, &port, &error) || port > 65535)
    return fail(Status(ErrorCode::kInvalidArgument, error.empty() ? "--port must be 0..65535" : error));
  StatusOr<std::unique_ptr<LibraryApi>> api =
      LibraryApi::open(args.positional[0], library_table(args), args.get("--compare", ""));
  if (!api.ok()) return fail(api.status());
  httplib::Server svr;
  svr.set_payload_max_length(1 << 16);
  route(svr, "/api/clips", &LibraryApi::clips, api->get());
  route(svr, "/api/clip", &LibraryApi::clip, api->get());
  route(svr, "/api/positions", &LibraryApi::positions, api->get());
  route(svr, "/api/thumbnail", &LibraryApi::thumbnail, api->get());
  route(svr, "/api/error", &LibraryApi::error, api->get());
  route(svr, "/api/search", &LibraryApi::search, api->get());
  route(svr, "/api/nearest", &LibraryApi::nearest, api->get());
  svr.Get(".*", serve_page);
  const auto not_allowed = [](const httplib::Request&, httplib::Response& res) {
    send(api_error(405, "read-only: only GET is served"), res);
  };
  svr.Post(".*", not_allowed);
  svr.Put(".*", not_allowed);
  svr.Patch(".*", not_allowed);
  svr.Delete(".*", not_allowed);
  svr.Options(".*", not_allowed);
  svr.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.body.empty()) send(api_error(res.status, "bad request"), res);
  });
  svr.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    send(api_error(500, "internal error"), res);
  });
  const int bound = port == 0 ? svr.bind_to_any_port(host) : (svr.bind_to_port(host, port) ? port : -1);
  if (bound < 0) return fail(Status(ErrorCode::kIo, "cannot listen on " + host + ":" + std::to_string(port)));
  std::cout << "motion serve: http://" << host << ":" << bound << "/" << std::endl;
  std::atomic<bool> done{false};
  std::thread watcher([&] {  // Ctrl-C stops the server
    while (!done && !interrupted()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    svr.stop();
  });
  const bool ok = svr.listen_after_bind();
  done = true;
  watcher.join();
  return ok || interrupted() ? 0 : fail(Status(ErrorCode::kIo, "the server stopped"));
}

}  // namespace motion::cli
