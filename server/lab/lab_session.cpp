#include "lab_session.hpp"

#include <algorithm>
#include <filesystem>

#include "core/config_error.hpp"
#include "core/text.hpp"
#include "protocol/packet_codec.hpp"
#include "transport/host_port.hpp"

namespace hilbench {

namespace {
// A pty link's or a record's folder is made for it (lab/s01.tty with no lab/ yet).
void make_parent(const std::string& file) {
  if (file.empty()) return;
  const auto parent = std::filesystem::path(file).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
}

// "http://HOST:PORT/" for an endpoint "HOST:PORT", an IPv6 host in brackets as URLs need it.
std::string url_of(const std::string& endpoint) {
  const auto colon = endpoint.rfind(':');
  const std::string host = endpoint.substr(0, colon);
  return "http://" + (host.find(':') != std::string::npos ? "[" + host + "]" : host) + endpoint.substr(colon) + "/";
}
}  // namespace

LabSession::LabSession(boost::asio::io_context& io, LabSpec spec)
    : spec_(std::move(spec)),
      dispatcher_([this](const nlohmann::json& r, const std::string* t) { return authorize(r, t); },
                  !spec_.token.empty() || std::all_of(spec_.seats.begin(), spec_.seats.end(),
                                                      [](const SeatSpec& s) { return !s.serve.control_token.empty(); }),
                  [this](const nlohmann::json& request) { return control(request); }) {
  if (spec_.pacing == Pacing::batched) release_ = std::make_shared<ReleaseService>();
  seats_.reserve(spec_.seats.size());
  for (const SeatSpec& s : spec_.seats) {
    ServeOptions o = s.serve;
    o.shared_release = release_;
    // The grid links each seat to its own device page, so with a lab --http every seat gets a dashboard
    // of its own on the lab's host (a free port each) unless its file placed it; it streams (and costs)
    // only while someone has that page open.
    if (!spec_.http.empty() && o.http.empty()) o.http = parse_host_port(spec_.http, "http").host + ":0";
    make_parent(o.link);
    make_parent(o.record);
    try {
      seats_.push_back({s, std::make_unique<ServeSession>(io, o), ""});
    } catch (const ConfigError& e) {
      throw ConfigError(s.where + ": " + e.what());
    }
    if (o.clock == ClockMode::lockstep && seats_.back().session->protocol().command.fields().empty()) {
      throw ConfigError(s.where + ": clock lockstep: protocol '" + seats_.back().session->protocol().name +
                        "' takes no commands, so no host bytes can pace its loop");
    }
  }
  if (!spec_.control.empty()) control_ = std::make_unique<ControlServer>(io, spec_.control, dispatcher_);
  if (!spec_.http.empty()) {
    DashboardOptions d{spec_.http, spec_.token, "", spec_.http_rate_hz, "/lab.html"};
    // Without a teacher's token a non-loopback grid would be open to all: every seat's token is then
    // needed, and the grid is refused (check_lab) unless each seat has one; the grid itself asks for none.
    http_ = std::make_unique<DashboardServer>(io, d,
                                              DashboardHooks{[this] { return dashboard_info(); }, [this] { return dashboard_frame(); },
                                                             [this](nlohmann::json request) { return dispatcher_.respond(std::move(request)); }});
  }
}

LabSession::~LabSession() { stop(); }

std::vector<std::string> LabSession::start() {
  std::vector<std::string> lines;
  for (Seat& seat : seats_) {
    const std::string ready = seat.session->start();  // "ready WHERE (PLANT, BAUD baud)[ http ...]"
    seat.where = ready.substr(std::string("ready ").size());
    lines.push_back("seat " + seat.spec.name + " " + seat.where);
  }
  std::string ready = "ready lab " + std::to_string(seats_.size()) + " seats";
  if (control_) ready += " control " + control_->endpoint();
  if (http_) ready += " http " + http_->endpoint();
  lines.push_back(ready);
  return lines;
}

void LabSession::stop() {
  if (stopped_) return;
  stopped_ = true;
  if (control_) control_->stop();
  if (http_) http_->stop();
  for (Seat& seat : seats_) seat.session->stop();
}

nlohmann::json LabSession::stats_json() {
  nlohmann::json seats = nlohmann::json::object();
  for (Seat& seat : seats_) seats[seat.spec.name] = seat.session->stats_json();
  nlohmann::json lab = {{"seats", seats_.size()}, {"pacing", pacing_name(spec_.pacing)}};
  if (release_) lab["release_wakeups"] = release_->wakeups();
  if (control_) {
    lab["control_requests"] = dispatcher_.requests();
    lab["control_refused"] = dispatcher_.refused();
    lab["control_errors"] = dispatcher_.errors();
  }
  if (http_) lab["dashboard"] = http_->stats();
  return {{"seats", seats}, {"lab", lab}};
}

LabSession::Seat* LabSession::find(const std::string& name) {
  for (Seat& seat : seats_) {
    if (seat.spec.name == name) return &seat;
  }
  return nullptr;
}

ServeSession& LabSession::seat(const std::string& name) {
  Seat* s = find(name);
  if (s == nullptr) throw ConfigError("seat: unknown seat '" + name + "'");
  return *s->session;
}

std::string LabSession::authorize(const nlohmann::json& request, const std::string* token) const {
  const bool any_token = !spec_.token.empty() || std::any_of(seats_.begin(), seats_.end(), [](const Seat& s) {
    return !s.spec.serve.control_token.empty();
  });
  if (!any_token) return "";
  if (token != nullptr && !spec_.token.empty() && *token == spec_.token) return "";  // the teacher
  const auto seat = request.find("seat");
  if (seat == request.end() || !seat->is_string()) {
    return token == nullptr ? "refused: missing token" : "refused: this token opens one seat; say which (\"seat\")";
  }
  for (const Seat& s : seats_) {
    if (s.spec.name != seat->get<std::string>()) continue;
    if (s.spec.serve.control_token.empty()) return spec_.token.empty() ? "" : (token == nullptr ? "refused: missing token" : "refused: wrong token");
    if (token == nullptr) return "refused: missing token";
    return *token == s.spec.serve.control_token ? "" : "refused: this token does not open seat " + s.spec.name;
  }
  return "";  // an unknown seat: control() names it
}

nlohmann::json LabSession::control(nlohmann::json request) {
  if (!request.contains("seat")) {
    const std::string cmd = request.contains("cmd") && request.at("cmd").is_string() ? request.at("cmd").get<std::string>() : "";
    if (cmd == "seats") {
      nlohmann::json list = nlohmann::json::array();
      for (Seat& s : seats_) {
        list.push_back({{"seat", s.spec.name}, {"plant", s.spec.serve.plant}, {"where", s.where}, {"connected", s.session->host_connected()}});
      }
      return {{"seats", list}};
    }
    if (cmd == "stats") return stats_json();
    if (cmd == "reset_timing") {
      // Timing measured from now on (e.g. once a class has booted and settled).
      for (Seat& s : seats_) (void)s.session->control({{"cmd", "reset_timing"}});
      return {{"seats", seats_.size()}};
    }
    throw ConfigError("seat: missing key: a lab's requests name their seat ({\"seat\": \"" + (seats_.empty() ? "s01" : seats_.front().spec.name) +
                      "\", \"cmd\": ...}), or are the lab's own: seats, stats, reset_timing");
  }
  if (!request.at("seat").is_string()) throw ConfigError("seat: expected a seat's name (a string)");
  const std::string name = request.at("seat").get<std::string>();
  Seat* s = find(name);
  if (s == nullptr) {
    throw ConfigError("seat: unknown seat '" + name + "' (seats: " + join(seats_, [](const Seat& x) { return x.spec.name; }) + ")");
  }
  request.erase("seat");
  nlohmann::json reply = s->session->control(request);
  reply["seat"] = name;
  return reply;
}

nlohmann::json LabSession::dashboard_info() {
  nlohmann::json seats = nlohmann::json::array();
  for (Seat& s : seats_) {
    const nlohmann::json device = s.session->device().describe();
    nlohmann::json entry = {{"seat", s.spec.name}, {"plant", s.session->device().plant_name()}, {"where", s.where}, {"drawing", device.at("drawing")}};
    const std::string endpoint = s.session->http_endpoint();
    if (!endpoint.empty()) entry["dashboard"] = url_of(endpoint);
    seats.push_back(std::move(entry));
  }
  return {{"lab", true}, {"seats", seats}};
}

nlohmann::json LabSession::dashboard_frame() {
  nlohmann::json seats = nlohmann::json::array();
  for (Seat& s : seats_) {
    ServeSession& session = *s.session;
    const nlohmann::json frame = session.dashboard_frame();
    const nlohmann::json drawing = session.device().describe().at("drawing");
    nlohmann::json entry = {{"seat", s.spec.name}, {"connected", session.host_connected()}, {"t_s", frame.at("t_s")}};
    const auto& states = frame.at("states");
    const std::string angle = drawing.at("angle").get<std::string>();
    if (states.contains(angle)) entry["angle_rad"] = states.at(angle);
    const std::string arm = drawing.at("arm").get<std::string>();
    if (!arm.empty() && states.contains(arm)) entry["arm_rad"] = states.at(arm);
    // The last command's first field, as the host sent it (the AeroShield's percent).
    const std::vector<std::uint8_t> last = session.engine().last_command();
    const ProtocolSpec& protocol = session.protocol();
    if (!protocol.command.fields().empty() && last.size() == protocol.command.size()) {
      PacketBuffer command(protocol.command);
      command.assign(last);
      entry["command"] = command.get_number(0);
      entry["command_name"] = protocol.command.fields().front().name;
    }
    entry["counters"] = frame.at("counters");
    seats.push_back(std::move(entry));
  }
  return {{"seats", seats}};
}

}  // namespace hilbench
