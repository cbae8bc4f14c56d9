// Fuzzes the dashboard's HTTP side: the input is everything one client sends on one connection (any
// number of pipelined requests, an upgrade to /ws and what follows it), served by the real HttpSession
// of a lockstep ServeSession's dashboard over an in-memory stream (dashboard_rig.hpp). Findings besides
// crashes: a connection the server never closes after the client has finished (a hang), and an exception
// escaping a handler (it would escape the serve process's io_context.run()).
#include <cstdint>

#include "dashboard_rig.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  hilbench::fuzz::silence_streams();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hilbench::fuzz::refused_cleanly_or_ran("http", [&] {
    hilbench::fuzz::DashboardRig rig("");
    (void)rig.serve(hilbench::fuzz::bytes(data, size));
  });
  return 0;
}
