// Lab files: every mistake named with its own message before any seat starts (lab/lab_spec.hpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/config_error.hpp"
#include "lab/lab_spec.hpp"

namespace hilbench::test {
namespace {

std::string refusal(const nlohmann::json& lab) {
  try {
    (void)parse_lab(lab, "lab.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}

nlohmann::json two_seats() {
  return {{"seats", {{{"name", "s01"}, {"link", "lab/s01.tty"}}, {{"name", "s02"}, {"link", "lab/s02.tty"}}}}};
}

TEST(LabSpec, SeatsTakeTheDefaultsAndTheirOwnKeys) {
  nlohmann::json lab = two_seats();
  lab["defaults"] = {{"plant", "furuta-seed000"}, {"boot_ms", 300}, {"seed", 5}};
  lab["seats"][1]["plant"] = "aeroshield";
  lab["seats"][1]["baud"] = "auto";
  lab["seats"][1]["faults"] = {"tx_drop:p=0.1"};
  lab["token"] = "teacher";
  const LabSpec spec = parse_lab(lab, "lab.json");
  ASSERT_EQ(spec.seats.size(), 2u);
  EXPECT_EQ(spec.seats[0].serve.plant, "furuta-seed000");
  EXPECT_DOUBLE_EQ(spec.seats[0].serve.device.boot_ms, 300);
  EXPECT_EQ(spec.seats[0].serve.device.seed, 5u);
  EXPECT_EQ(spec.seats[1].serve.plant, "aeroshield");
  EXPECT_TRUE(spec.seats[1].serve.device.baud_auto);
  EXPECT_EQ(spec.seats[1].serve.device.faults, std::vector<std::string>{"tx_drop:p=0.1"});
  EXPECT_EQ(spec.seats[1].serve.teacher_token, "teacher");
  EXPECT_EQ(spec.pacing, Pacing::batched) << "a lab's default";
}

TEST(LabSpec, EachBadLabFileHasItsOwnMessage) {
  nlohmann::json dup_name = two_seats();
  dup_name["seats"][1]["name"] = "s01";
  EXPECT_EQ(refusal(dup_name), "lab.json: seats[1] (s01): name 's01' is also seat s01's");

  nlohmann::json dup_link = two_seats();
  dup_link["seats"][1]["link"] = "lab/s01.tty";
  EXPECT_EQ(refusal(dup_link), "lab.json: seats[1] (s02): link lab/s01.tty is also seat s01's");

  nlohmann::json dup_port = two_seats();
  dup_port["seats"][0].erase("link");
  dup_port["seats"][1].erase("link");
  dup_port["seats"][0]["tcp"] = "127.0.0.1:7701";
  dup_port["seats"][1]["tcp"] = "127.0.0.1:7701";
  EXPECT_EQ(refusal(dup_port), "lab.json: seats[1] (s02): port 7701 is also seat s01's");

  nlohmann::json port_of_lab = two_seats();
  port_of_lab["seats"][0].erase("link");
  port_of_lab["seats"][0]["tcp"] = "127.0.0.1:7702";
  port_of_lab["control"] = "127.0.0.1:7702";
  EXPECT_EQ(refusal(port_of_lab), "lab.json: control: port 7702 is also seat s01's");

  nlohmann::json unknown_plant = two_seats();
  unknown_plant["seats"][1]["plant"] = "aeroshied";
  EXPECT_NE(refusal(unknown_plant).find("lab.json: seats[1] (s02): plant: unknown plant 'aeroshied'"), std::string::npos)
      << refusal(unknown_plant);

  nlohmann::json unknown_seat_key = two_seats();
  unknown_seat_key["seats"][0]["bootms"] = 10;
  EXPECT_NE(refusal(unknown_seat_key).find("lab.json: seats[0] (s01).bootms: unknown key"), std::string::npos) << refusal(unknown_seat_key);

  nlohmann::json unknown_key = two_seats();
  unknown_key["seat"] = nlohmann::json::array();
  EXPECT_NE(refusal(unknown_key).find("lab.json: seat: unknown key"), std::string::npos) << refusal(unknown_key);

  nlohmann::json two_transports = two_seats();
  two_transports["seats"][0]["tcp"] = "127.0.0.1:0";
  EXPECT_EQ(refusal(two_transports), "lab.json: seats[0] (s01): link, attach, tcp and rfc2217 are alternatives; give one");

  nlohmann::json bad_name = two_seats();
  bad_name["seats"][0]["name"] = "a/b";
  EXPECT_NE(refusal(bad_name).find("a seat's name is one word"), std::string::npos) << refusal(bad_name);

  nlohmann::json no_seats = {{"seats", nlohmann::json::array()}};
  EXPECT_EQ(refusal(no_seats), "lab.json: seats: expected a non-empty array of seats");

  nlohmann::json default_link = two_seats();
  default_link["defaults"] = {{"link", "x.tty"}};
  EXPECT_NE(refusal(default_link).find("lab.json: defaults.link: unknown key"), std::string::npos) << refusal(default_link);

  nlohmann::json bad_pacing = two_seats();
  bad_pacing["pacing"] = "fast";
  EXPECT_NE(refusal(bad_pacing).find("expected precise or batched, got 'fast'"), std::string::npos) << refusal(bad_pacing);
}

TEST(LabSpec, ANonLoopbackBindWithoutTokensIsRefused) {
  nlohmann::json lab = two_seats();
  lab["control"] = "0.0.0.0:0";
  EXPECT_NE(refusal(lab).find("lab.json: control: 0.0.0.0:0: binding to a non-loopback address needs tokens"), std::string::npos) << refusal(lab);
  lab["seats"][0]["token"] = "a";
  EXPECT_NE(refusal(lab).find("needs tokens"), std::string::npos) << "one seat without a token is still open to all";
  lab["seats"][1]["token"] = "b";
  EXPECT_EQ(refusal(lab), "(accepted)") << "every seat has its own token";
  lab["seats"][1].erase("token");
  lab["token"] = "teacher";
  EXPECT_EQ(refusal(lab), "(accepted)") << "the teacher's token";

  nlohmann::json seat_tcp = two_seats();
  seat_tcp["seats"][0].erase("link");
  seat_tcp["seats"][0]["tcp"] = "0.0.0.0:0";
  EXPECT_NE(refusal(seat_tcp).find("a non-loopback address needs a token"), std::string::npos) << refusal(seat_tcp);
}

TEST(LabSpec, TheShortFormNamesSeatsAndNumbersTheirLinksPortsAndSeeds) {
  ShortLab s;
  s.seats = 12;
  s.seed = 100;
  s.link_dir = "class";
  LabSpec spec = parse_lab(short_lab_json(s), "hilbench lab");
  ASSERT_EQ(spec.seats.size(), 12u);
  EXPECT_EQ(spec.seats[0].name, "s01");
  EXPECT_EQ(spec.seats[11].name, "s12");
  EXPECT_EQ(spec.seats[11].serve.link, "class/s12.tty");
  EXPECT_EQ(spec.seats[11].serve.device.seed, 111u);
  s.tcp_base = "127.0.0.1:7800";
  spec = parse_lab(short_lab_json(s), "hilbench lab");
  EXPECT_EQ(spec.seats[3].serve.tcp, "127.0.0.1:7803");
  s.tcp_base = "127.0.0.1:65530";
  EXPECT_THROW((void)short_lab_json(s), ConfigError);
  s.seats = 0;
  EXPECT_THROW((void)short_lab_json(s), ConfigError);
}

TEST(LabSpec, TheShippedLabFilesParse) {
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(HILBENCH_SOURCE_DIR) / "fixtures" / "labs")) {
    const LabSpec spec = read_lab_file(entry.path());
    EXPECT_FALSE(spec.seats.empty()) << entry.path();
  }
}

}  // namespace
}  // namespace hilbench::test
