#pragma once
// A running lab: one ServeSession per seat, all on one io_context (the I/O thread) and, with batched
// pacing, one release thread for all of them; one control channel addressing seats by name
// ({"seat": "s07", "cmd": ...}; the teacher's token opens every seat, a seat's token only its own);
// one dashboard grid of every seat (the lab's --http), each seat linking to its own device page.
#include <memory>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

#include "control/control_dispatch.hpp"
#include "control/control_server.hpp"
#include "http/dashboard_server.hpp"
#include "lab_spec.hpp"
#include "realtime/release_service.hpp"
#include "serve/serve_session.hpp"

namespace hilbench {

class LabSession {
 public:
  // Builds every seat (its device, its transport: the pty links appear) before any starts; a seat
  // that cannot be built is a ConfigError naming it, and the seats built so far are taken down.
  LabSession(boost::asio::io_context& io, LabSpec spec);
  ~LabSession();
  LabSession(const LabSession&) = delete;
  LabSession& operator=(const LabSession&) = delete;

  // Starts every seat; returns "seat NAME WHERE (PLANT, BAUD baud)" per seat, then the ready line.
  std::vector<std::string> start();
  // Stops every seat (each record completed) and the lab's servers.
  void stop();
  // {"seats": {NAME: serve's stopped counters}, "lab": {...}}.
  [[nodiscard]] nlohmann::json stats_json();
  // One request past the envelope: a seat's ({"seat": NAME, ...}) or the lab's own ("seats", "stats").
  [[nodiscard]] nlohmann::json control(nlohmann::json request);

  [[nodiscard]] std::size_t seat_count() const { return seats_.size(); }
  [[nodiscard]] ServeSession& seat(const std::string& name);
  [[nodiscard]] std::string control_endpoint() const { return control_ ? control_->endpoint() : ""; }
  [[nodiscard]] std::string http_endpoint() const { return http_ ? http_->endpoint() : ""; }

 private:
  struct Seat {
    SeatSpec spec;
    std::unique_ptr<ServeSession> session;
    std::string where;  // the link or address, once started
  };
  [[nodiscard]] Seat* find(const std::string& name);
  [[nodiscard]] std::string authorize(const nlohmann::json& request, const std::string* token) const;
  [[nodiscard]] nlohmann::json dashboard_info();
  [[nodiscard]] nlohmann::json dashboard_frame();

  LabSpec spec_;
  std::shared_ptr<ReleaseService> release_;  // batched pacing; outlives the seats (declared before them)
  std::vector<Seat> seats_;
  ControlDispatcher dispatcher_;
  std::unique_ptr<ControlServer> control_;
  std::unique_ptr<DashboardServer> http_;
  bool stopped_ = false;
};

}  // namespace hilbench
