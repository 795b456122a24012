// tritonz web: the pilot's page on localhost, in the spirit of the paper's Flask interface. Live
// video with the detections drawn over it, telemetry pushed as server-sent events, and controls
// (arm, disarm, gripper, hold-to-move, keys) that publish as the web source through the shared
// pilot client. The page sends a command 20 times a second while it is open and nothing when
// it is closed or hidden: this server never repeats a command on its own, so a browser that
// stops sending holds nothing and propulsion's failsafe acts. Beyond localhost it wants the pilot
// token (web_access.hpp); under systemd (deploy/systemd/tritonz-web.service) it says READY=1 once
// listening and feeds the watchdog while it still serves.
#include <arpa/inet.h>
#include <httplib.h>
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <thread>

#include "context.hpp"
#include "gamepad_mapping.hpp"
#include "tritonz/common/heartbeat.hpp"
#include "tritonz/runtime/message_codec.hpp"
#include "tritonz/runtime/systemd_notifier.hpp"
#include "vehicle_modes.hpp"
#include "vehicle_snapshot.hpp"
#include "video_receiver.hpp"
#include "web_access.hpp"
#include "web_assets.hpp"

namespace tritonz::cli {

namespace {

constexpr const char* kBoundary = "tritonzframe";
constexpr const char* kNoLengthReason =
    "bad request: a POST needs a body or 'Content-Length: 0'; the values go in the query string, e.g. POST "
    "/api/drive?surge=0.5";

// A stick value from the query: finite and in [lo, hi], or the reason it is not.
std::optional<std::string> read_axis(const httplib::Request& req, const char* key, double lo, double hi, float& out) {
    if (!req.has_param(key)) {
        return std::nullopt;  // absent: the default
    }
    const std::string text = req.get_param_value(key);
    const auto v = parse_finite(text);
    if (!v || *v < lo || *v > hi) {
        return fmt::format("{} must be a number from {} to {}, got '{}'", key, lo, hi, text);
    }
    out = static_cast<float>(*v);
    return std::nullopt;
}

void reply_json(httplib::Response& res, int status, const std::string& body) {
    res.status = status;
    res.set_content(body, "application/json");
}

// The values come in the query string (or a form body): a JSON body would be read as no values
// at all, and a command of zeros is not what its sender meant. True when refused, with a reply.
bool refuse_other_body(const httplib::Request& req, httplib::Response& res) {
    if (req.body.empty() || req.get_header_value("Content-Type").rfind("application/x-www-form-urlencoded", 0) == 0) {
        return false;
    }
    reply_json(res, 415,
               "{\"ok\":false,\"message\":\"the values go in the query string or a form body "
               "(application/x-www-form-urlencoded), e.g. POST /api/drive?surge=0.5\"}");
    return true;
}

// 127.0.0.0/8, ::1 and "localhost": only this host can reach the page.
bool loopback(const std::string& address) {
    in_addr v4{};
    if (inet_pton(AF_INET, address.c_str(), &v4) == 1) {
        return (ntohl(v4.s_addr) >> 24) == 127;
    }
    return address == "::1" || address == "localhost";
}

std::string result_json(const RequestResult& r) {
    return fmt::format("{{\"ok\":{},\"message\":\"{}\"}}", r.ok() ? "true" : "false", codec_detail::json_escape(r.message));
}

}  // namespace

void add_web(CLI::App& app, Context& ctx) {
    struct Options {
        std::string bind = "127.0.0.1";
        int port = 8080;
        std::string mapping;
        std::string token_file;
        bool open_telemetry = false;
        std::string cert;
        std::string key;
    };
    auto o = std::make_shared<Options>();
    auto* cmd = app.add_subcommand("web", "the pilot's web page: video with detections, telemetry, controls");
    cmd->add_option("--bind", o->bind, "address to listen on (another than localhost lets the network drive)")
        ->capture_default_str();
    cmd->add_option("--port", o->port, "TCP port")->check(checks::in_range(1, 65535))->capture_default_str();
    cmd->add_option("--mapping", o->mapping,
                    "the page's gamepad mapping, as teleop's (default: ~/.config/tritonz/gamepad.yaml, then "
                    "/etc/tritonz/gamepad.yaml, else built in)");
    cmd->add_option("--token-file", o->token_file,
                    "the pilot token every control call must present (needed with a --bind beyond localhost; the "
                    "package writes /etc/tritonz/web.token)");
    cmd->add_flag("--open-telemetry", o->open_telemetry, "video, telemetry and the gamepad mapping without the token");
    auto* cert_option = cmd->add_option("--cert", o->cert, "HTTPS: the server's certificate (PEM), e.g. from tritonz keys");
    auto* key_option = cmd->add_option("--key", o->key, "HTTPS: the certificate's private key (PEM)");
    cert_option->needs(key_option);
    key_option->needs(cert_option);
    cmd->callback([&ctx, o] {
        std::string mapping_json;
        std::string token;
        try {
            mapping_json = GamepadMapping::find(o->mapping).json();
            if (!o->token_file.empty()) {
                token = read_pilot_token(o->token_file);
            }
        } catch (const ConfigError& e) {
            fail(ctx, e.what());
            return;
        }
        if (token.empty() && !loopback(o->bind)) {
            fail(ctx, fmt::format("--bind {} lets the network drive: give --token-file FILE with the pilot token (the "
                                  "package writes /etc/tritonz/web.token; or: head -c 18 /dev/urandom | base64 > FILE)",
                                  o->bind));
            return;
        }
        WebAccess access(token, o->open_telemetry);
        const bool https = !o->cert.empty();
        RefusalLog refusals;
        std::mutex refusals_mutex;
        if (ctx.dds.node.empty()) {
            ctx.dds.node = "web";  // its own identity under DDS Security
        }
        Participant p(ctx.dds);
        PilotClient pilot(p, msg::PILOT_SOURCE_WEB, "tritonz-web");
        GripperClient gripper(p, msg::PILOT_SOURCE_WEB);
        VehicleViews vehicle(p);
        HealthBoard health(p);
        VideoReceiver video(p, "tritonz-web");
        std::mutex pilot_mutex;  // handlers run on the server's pool

        std::unique_ptr<httplib::Server> server_made;
        if (https) {
            server_made = std::make_unique<httplib::SSLServer>(o->cert.c_str(), o->key.c_str());
            if (!server_made->is_valid()) {
                fail(ctx, fmt::format("cannot serve HTTPS with {} and {}: not a PEM certificate and its key, or unreadable",
                                      o->cert, o->key));
                return;
            }
        } else {
            server_made = std::make_unique<httplib::Server>();
        }
        httplib::Server& svr = *server_made;
        const auto refuse = [&](const httplib::Request& req, const std::string& what, const std::string& why) {
            std::lock_guard lock(refusals_mutex);
            if (const auto line = refusals.refuse(req.remote_addr, loggable(what), why, std::chrono::steady_clock::now())) {
                std::cerr << "tritonz web: " << *line << std::endl;
            }
        };
        svr.set_pre_routing_handler([&](const httplib::Request& req, httplib::Response& res) {
            // A POST with neither a length nor chunks (`curl -X POST`): httplib would read its body
            // until the client closes or its 5 s read timeout, then answer a bare 400.
            if (req.method == "POST" && !req.has_header("Content-Length") &&
                req.get_header_value("Transfer-Encoding").find("chunked") == std::string::npos) {
                res.set_header("Connection", "close");
                reply_json(res, 400, fmt::format("{{\"ok\":false,\"message\":\"{}\"}}", kNoLengthReason));
                return httplib::Server::HandlerResponse::Handled;
            }
            // Refused before the body is read: the connection closes rather than parse it as the next request.
            if (req.method == "POST" && !same_origin(req.get_header_value("Origin"), req.get_header_value("Host"), https)) {
                refuse(req, req.method + " " + req.path, "sent by a page from " + loggable(req.get_header_value("Origin")));
                res.set_header("Connection", "close");
                reply_json(res, 403, "{\"ok\":false,\"message\":\"a POST from another site's page is refused\"}");
                return httplib::Server::HandlerResponse::Handled;
            }
            const auto route = classify_web_route(req.method, req.path);
            if (access.allows(route, access.presents_token(req.get_header_value("Cookie"), req.get_header_value("Authorization")))) {
                return httplib::Server::HandlerResponse::Unhandled;
            }
            refuse(req, req.method + " " + req.path, "no pilot token");
            res.set_header("Connection", "close");
            reply_json(res, 401, "{\"ok\":false,\"message\":\"the pilot token is needed: sign in on the page, or send "
                                 "'Authorization: Bearer TOKEN'\"}");
            return httplib::Server::HandlerResponse::Handled;
        });
        svr.set_keep_alive_max_count(100000);  // the page posts 20 commands a second on one connection
        // Each open connection holds a worker (a page keeps its video, its events and a few
        // keep-alive connections): room for several pages at once.
        svr.new_task_queue = [] { return new httplib::ThreadPool(32); };
        for (const auto& asset : web_assets()) {
            svr.Get(std::string(asset.path), [&asset](const httplib::Request&, httplib::Response& res) {
                res.set_content(std::string(asset.body), std::string(asset.mime));
            });
        }
        svr.Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_redirect("/index.html"); });
        svr.Get("/api/session", [&](const httplib::Request& req, httplib::Response& res) {
            const bool in = access.presents_token(req.get_header_value("Cookie"), req.get_header_value("Authorization"));
            reply_json(res, 200, fmt::format("{{\"token_needed\":{},\"signed_in\":{},\"open_telemetry\":{}}}",
                                             access.token_needed(), in, access.open_telemetry()));
        });
        svr.Post("/api/login", [&](const httplib::Request& req, httplib::Response& res) {
            if (refuse_other_body(req, res)) {
                return;
            }
            if (!access.token_needed()) {
                return reply_json(res, 200, "{\"ok\":true,\"message\":\"no token needed here\"}");
            }
            if (!access.matches(req.get_param_value("token"))) {
                refuse(req, "a sign-in", "not the pilot token");
                return reply_json(res, 401, "{\"ok\":false,\"message\":\"not the pilot token\"}");
            }
            res.set_header("Set-Cookie", access.start_session(https));
            reply_json(res, 200, "{\"ok\":true,\"message\":\"signed in\"}");
        });
        // The same mapping as `tritonz teleop --gamepad`, in SDL's names (app.js translates them).
        svr.Get("/api/gamepad", [&mapping_json](const httplib::Request&, httplib::Response& res) { reply_json(res, 200, mapping_json); });

        // Multipart JPEG, as the paper's Flask server sent it: an <img> shows it as it is, and the
        // page reads each part's X-Seq and X-Capture-Ns to match detections and time the display.
        svr.Get("/video.mjpg", [&](const httplib::Request&, httplib::Response& res) {
            res.set_header("Cache-Control", "no-store");
            res.set_chunked_content_provider(
                fmt::format("multipart/x-mixed-replace; boundary={}", kBoundary),
                [&, last = std::uint64_t{0}](std::size_t, httplib::DataSink& sink) mutable {
                    while (!ctx.shutdown->requested() && sink.is_writable()) {
                        const auto f = video.wait_newer(last, std::chrono::milliseconds(200));
                        if (!f) {
                            continue;
                        }
                        last = f->receipt_ns;
                        const std::string head = fmt::format(
                            "--{}\r\nContent-Type: image/jpeg\r\nContent-Length: {}\r\nX-Seq: {}\r\nX-Capture-Ns: {}\r\n\r\n",
                            kBoundary, f->jpeg.size(), f->seq, f->capture_ns);
                        if (!sink.write(head.data(), head.size()) ||
                            !sink.write(reinterpret_cast<const char*>(f->jpeg.data()), f->jpeg.size()) ||
                            !sink.write("\r\n", 2)) {
                            return false;
                        }
                        return true;
                    }
                    return false;
                });
        });

        // Telemetry at 5 Hz and detections as they come, pushed as server-sent events.
        svr.Get("/events", [&](const httplib::Request&, httplib::Response& res) {
            res.set_header("Cache-Control", "no-store");
            res.set_chunked_content_provider(
                "text/event-stream",
                [&, last_det = std::uint32_t{0}, next_telemetry = std::chrono::steady_clock::time_point{}](
                    std::size_t, httplib::DataSink& sink) mutable {
                    if (ctx.shutdown->requested() || !sink.is_writable()) {
                        return false;
                    }
                    std::string out;
                    if (const auto d = video.detections(); d && d->hdr().seq() != last_det) {
                        last_det = d->hdr().seq();
                        out += "event: detections\ndata: " + to_json(*d) + "\n\n";
                    }
                    const auto now = std::chrono::steady_clock::now();
                    if (now >= next_telemetry) {
                        next_telemetry = now + std::chrono::milliseconds(200);
                        const auto snap = take(pilot.propulsion(), vehicle, health);
                        std::string doc = render_json(ctx.dds.vehicle, ctx.dds.domain, snap);
                        // The page's own ownership strength: a stronger writer in control outranks it.
                        doc.insert(doc.size() - 1, fmt::format(",\"page_strength\":{}", pilot.strength()));
                        out += "event: telemetry\ndata: " + doc + "\n\n";
                    }
                    if (!out.empty() && !sink.write(out.data(), out.size())) {
                        return false;
                    }
                    std::this_thread::sleep_for(std::chrono::milliseconds(50));
                    return true;
                });
        });

        // httplib answers a malformed request (a POST without a body or a Content-Length, as
        // `curl -X POST` sends it) with a bare 400: the page and scripts get the reason instead.
        svr.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
            if (!res.body.empty()) {
                return httplib::Server::HandlerResponse::Unhandled;  // ours, with its reason
            }
            const std::string why =
                res.status == 400 ? std::string(kNoLengthReason)
                : res.status == 404 ? "no such page: " + req.path
                                    : "HTTP " + std::to_string(res.status);
            reply_json(res, res.status, fmt::format("{{\"ok\":false,\"message\":\"{}\"}}", codec_detail::json_escape(why)));
            return httplib::Server::HandlerResponse::Handled;
        }));
        svr.Post("/api/drive", [&](const httplib::Request& req, httplib::Response& res) {
            if (refuse_other_body(req, res)) {
                return;
            }
            float surge = 0, sway = 0, heave = 0, yaw = 0, gain = 0.5f;
            for (const auto& [key, lo, hi, value] : {std::tuple{"surge", -1.0, 1.0, &surge}, std::tuple{"sway", -1.0, 1.0, &sway},
                                                     std::tuple{"heave", -1.0, 1.0, &heave}, std::tuple{"yaw", -1.0, 1.0, &yaw},
                                                     std::tuple{"gain", 0.0, 1.0, &gain}}) {
                if (const auto why = read_axis(req, key, lo, hi, *value)) {
                    return reply_json(res, 400, fmt::format("{{\"ok\":false,\"message\":\"{}\"}}", codec_detail::json_escape(*why)));
                }
            }
            msg::PilotCommand c;
            c.surge(surge);
            c.sway(sway);
            c.heave(heave);
            c.yaw(yaw);
            c.gain(gain);
            std::lock_guard lock(pilot_mutex);
            pilot.send(c);
            reply_json(res, 200, "{\"ok\":true}");
        });
        svr.Post("/api/gripper", [&](const httplib::Request& req, httplib::Response& res) {
            if (refuse_other_body(req, res)) {
                return;
            }
            const std::string action = req.get_param_value("action");
            const msg::GripperAction a = action == "open"    ? msg::GRIPPER_ACTION_OPEN
                                         : action == "close" ? msg::GRIPPER_ACTION_CLOSE
                                                             : msg::GRIPPER_ACTION_STOP;
            if (action != "open" && action != "close" && action != "stop") {
                return reply_json(res, 400, "{\"ok\":false,\"message\":\"action must be open, close or stop\"}");
            }
            std::lock_guard lock(pilot_mutex);
            gripper.send(a);
            reply_json(res, 200, "{\"ok\":true}");
        });
        const auto request = [&](bool arm) {
            return [&, arm](const httplib::Request& req, httplib::Response& res) {
                if (refuse_other_body(req, res)) {
                    return;
                }
                const auto r = arm ? pilot.arm(std::chrono::seconds(2), ctx.shutdown) : pilot.disarm(std::chrono::seconds(2), ctx.shutdown);
                reply_json(res, r.ok() ? 200 : 409, result_json(r));
            };
        };
        svr.Post("/api/arm", request(true));
        svr.Post("/api/disarm", request(false));
        svr.Post("/api/mode", [&](const httplib::Request& req, httplib::Response& res) {
            if (refuse_other_body(req, res)) {
                return;
            }
            const std::string name = req.get_param_value("mode");
            const auto mode = mode_from_name(name);
            if (!mode) {
                return reply_json(res, 400, "{\"ok\":false,\"message\":\"mode must be manual, depth-hold, heading-hold or stabilize\"}");
            }
            const auto r = pilot.set_mode(*mode, std::chrono::seconds(2), ctx.shutdown);
            reply_json(res, r.ok() ? 200 : 409, result_json(r));
        });

        // cpp-httplib sets SO_REUSEPORT, with which a second `tritonz web` on the same port
        // started without error and took half the requests: SO_REUSEADDR alone makes it refuse.
        svr.set_socket_options([](socket_t sock) {
            int yes = 1;
            setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
        });
        if (!svr.bind_to_port(o->bind, o->port)) {
            fail(ctx, fmt::format("cannot listen on {}:{} (in use, or not an address of this host)", o->bind, o->port));
            return;
        }
        std::thread server([&] { svr.listen_after_bind(); });
        std::cout << fmt::format("tritonz web: {}://{}:{}/ (vehicle '{}', domain {}{}); Ctrl-C to stop", https ? "https" : "http",
                                 o->bind, o->port, ctx.dds.vehicle, ctx.dds.domain,
                                 access.token_needed() ? (access.open_telemetry() ? ", controls need the pilot token"
                                                                                  : ", the pilot token needed")
                                                       : "")
                  << std::endl;
        SteadyClock clock;
        Heartbeat heartbeat(clock);
        SystemdNotifier notifier(heartbeat);
        notifier.ready("serving the pilot page on port " + std::to_string(o->port));
        while (!ctx.shutdown->wait_for(std::chrono::milliseconds(250))) {
            if (svr.is_running()) {
                heartbeat.beat();
            }
        }
        svr.stop();
        server.join();
    });
}

}  // namespace tritonz::cli
