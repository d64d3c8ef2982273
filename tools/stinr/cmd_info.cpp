// stinr info [--json] [--device D]: which backend and device stinr would use, and why.
#include <cstdio>

#include "backend/select.hpp"
#include "commands.hpp"
#include "core/json.hpp"
#include "core/threads.hpp"

namespace stinr::cli {

void add_info(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("info", "Show the backend, every Vulkan device and why it was (not) chosen");
  auto json = std::make_shared<bool>(false);
  auto device = std::make_shared<std::string>();
  cmd->add_flag("--json", *json, "Machine-readable output");
  cmd->add_option("--device", *device, "auto | cpu | vulkan | device index | name substring (default: $STINR_DEVICE or auto)");
  cmd->callback([=, &exit_code] {
    OpenedBackend ob = open_backend({*device});
    std::string why;
    if (ob.devices.empty()) ob.devices = list_vulkan_devices(*device, &why);
    Json j = Json::object();
    j.set("backend", ob.backend->kind_name());
    j.set("device", ob.backend->device_name());
    Json devs = Json::array();
    for (const auto& d : ob.devices) {
      Json e = Json::object();
      e.set("name", d.name).set("type", d.type).set("selected", d.selected && ob.backend->kind() == BackendKind::Vulkan);
      if (!d.rejected_because.empty()) e.set("rejected_because", d.rejected_because);
      if (!d.float_controls.empty()) e.set("float_controls", d.float_controls);
      devs.push(e);
    }
    j.set("devices", devs);
    j.set("cpu_threads", cpu_threads());
    if (!ob.fallback_reason.empty()) j.set("fallback_reason", ob.fallback_reason);
    if (*json) {
      std::printf("%s\n", j.dump().c_str());
    } else {
      std::printf("backend: %s\ndevice:  %s\ncpu threads: %d\n", ob.backend->kind_name().c_str(),
                  ob.backend->device_name().c_str(), cpu_threads());
      if (!ob.fallback_reason.empty()) std::printf("why cpu: %s\n", ob.fallback_reason.c_str());
      std::printf("vulkan devices:%s\n", ob.devices.empty() ? " none" : "");
      for (const auto& d : ob.devices)
        std::printf("  [%d] %s (%s)%s%s\n", d.index, d.name.c_str(), d.type.c_str(),
                    d.selected && ob.backend->kind() == BackendKind::Vulkan ? "  <- selected" : "",
                    d.rejected_because.empty() ? "" : ("  -- " + d.rejected_because).c_str());
      for (const auto& d : ob.devices)
        if (!d.float_controls.empty()) std::printf("  [%d] float controls: %s\n", d.index, d.float_controls.c_str());
    }
    exit_code = 0;
  });
}

}  // namespace stinr::cli
