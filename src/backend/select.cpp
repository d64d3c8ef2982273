#include "backend/select.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "backend/cpu_backend.hpp"
#include "backend/plugin_api.hpp"
#include "core/error.hpp"

namespace stinr {
namespace {

std::string exe_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  std::string p(buf, size_t(n));
  return p.substr(0, p.find_last_of('/'));
}

// The folder of libstinr_core.so itself (the Python module's case: the executable is python3).
std::string core_dir() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&exe_dir), &info) == 0 || !info.dli_fname) return ".";
  std::string p = info.dli_fname;
  const size_t slash = p.find_last_of('/');
  return slash == std::string::npos ? "." : p.substr(0, slash);
}

// Loads libstinr_vulkan.so once: STINR_VULKAN_PLUGIN, else next to the executable, else next to
// libstinr_core.so.
const VulkanPluginApi* plugin(std::string* why) {
  static std::once_flag once;
  static const VulkanPluginApi* api = nullptr;
  static std::string error;
  std::call_once(once, [] {
    const char* env = std::getenv("STINR_VULKAN_PLUGIN");
    std::string path = env && *env ? env : exe_dir() + "/libstinr_vulkan.so";
    if (!(env && *env) && access(path.c_str(), F_OK) != 0) path = core_dir() + "/libstinr_vulkan.so";
    void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      const char* e = dlerror();
      error = "cannot load the Vulkan backend " + path + ": " + (e ? e : "unknown error");
      return;
    }
    auto get = reinterpret_cast<const VulkanPluginApi* (*)()>(dlsym(h, "stinr_vulkan_plugin"));
    if (!get || !get() || get()->version != kVulkanPluginVersion) {
      error = path + " is not a compatible stinr Vulkan backend";
      return;
    }
    api = get();  // never unloaded: its objects live until exit
  });
  if (!api && why) *why = error;
  return api;
}

std::string resolve_spec(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* e = std::getenv("STINR_DEVICE"); e && *e) return e;
  return "auto";
}

bool env_validation() {
  const char* e = std::getenv("STINR_VALIDATION");
  return e && std::string(e) == "1";
}

void say_fallback_once(const std::string& reason) {
  static std::once_flag once;
  std::call_once(once, [&] { std::fprintf(stderr, "stinr: %s; running on the CPU backend\n", reason.c_str()); });
}

}  // namespace

int slurm_gpu_index(const std::vector<DeviceInfo>& devices, const std::string& listed) {
  std::vector<int> ids;
  std::string item;
  for (size_t i = 0; i <= listed.size(); ++i) {
    if (i < listed.size() && listed[i] != ',') {
      item += listed[i];
      continue;
    }
    if (item.empty() || item.find_first_not_of("0123456789") != std::string::npos || item.size() > 4) return -1;
    ids.push_back(std::stoi(item));
    item.clear();
  }
  std::vector<const DeviceInfo*> gpus;  // the node's GPUs in order, usable or not (Slurm counts them all)
  for (const DeviceInfo& d : devices)
    if (d.type == "discrete" || d.type == "integrated") gpus.push_back(&d);
  if (ids.empty() || gpus.size() <= ids.size() || ids[0] >= int(gpus.size())) return -1;
  const DeviceInfo& d = *gpus[size_t(ids[0])];
  return d.rejected_because.empty() ? d.index : -1;
}

namespace {

// --device auto in a Slurm task given GPUs: its own (slurm_gpu_index), said once on stderr.
void slurm_device(const VulkanPluginApi& api, VulkanOptions& vo) {
  const char* step = std::getenv("SLURM_STEP_GPUS");
  const char* job = std::getenv("SLURM_JOB_GPUS");
  const char* listed = step && *step ? step : job;
  if (!listed || !*listed) return;
  std::vector<DeviceInfo> devs;
  try {
    devs = api.enumerate(vo);
  } catch (const Error&) {
    return;
  }
  const int pick = slurm_gpu_index(devs, listed);
  if (pick < 0) return;
  vo.device = std::to_string(pick);
  std::string name;
  for (const DeviceInfo& d : devs)
    if (d.index == pick) name = d.name;
  std::fprintf(stderr, "stinr: Slurm gave this task GPU(s) %s (%s); the node shows every GPU, so auto takes Vulkan device %d, %s\n",
               listed, step && *step ? "SLURM_STEP_GPUS" : "SLURM_JOB_GPUS", pick, name.c_str());
}

}  // namespace

OpenedBackend open_backend(const BackendRequest& req) {
  const std::string spec = resolve_spec(req.device);
  OpenedBackend out;
  if (spec == "cpu") {
    out.backend = make_cpu_backend();
    return out;
  }
  VulkanOptions vo;
  vo.device = (spec == "auto" || spec == "vulkan") ? "" : spec;
  vo.validation = req.validation || env_validation();
  vo.robust = req.robust || env_validation();
  std::string why;
  const VulkanPluginApi* api = plugin(&why);
  if (api && spec == "auto") slurm_device(*api, vo);
  if (api && spec == "auto") {
    // One policy for every command: a software Vulkan device (lavapipe) runs the same cores as
    // the CPU backend, 6-10x slower for FISTA and 20-70x for the INR (docs/benchmarks.md), so
    // auto takes the CPU backend over it. --device vulkan still picks it.
    std::vector<DeviceInfo> devs;
    try {
      devs = api->enumerate(vo);
    } catch (const Error&) {
    }
    for (const DeviceInfo& d : devs)
      if (d.selected && d.type == "cpu") {
        out.devices = devs;
        out.fallback_reason = "the only Vulkan device, " + d.name +
                              ", runs on the CPU and is slower than the CPU backend (--device vulkan to use it)";
        say_fallback_once(out.fallback_reason);
        out.backend = make_cpu_backend();
        return out;
      }
  }
  if (api) {
    try {
      out.backend.reset(api->create(vo, &out.devices));
      return out;
    } catch (const Error& e) {
      why = e.what();
      if (spec != "auto") throw Error(e.kind(), why);
    }
  } else if (spec != "auto") {
    throw Error(ErrorKind::DeviceFailure, "Vulkan backend requested (--device " + spec + ") but " + why);
  }
  try {
    if (api) out.devices = api->enumerate(vo);
  } catch (const Error&) {
  }
  out.fallback_reason = why;
  say_fallback_once(why);
  out.backend = make_cpu_backend();
  return out;
}

std::vector<DeviceInfo> list_vulkan_devices(const std::string& device_spec, std::string* why) {
  const std::string spec = resolve_spec(device_spec);
  const VulkanPluginApi* api = plugin(why);
  if (!api) return {};
  VulkanOptions vo;
  vo.device = (spec == "auto" || spec == "vulkan" || spec == "cpu") ? "" : spec;
  try {
    return api->enumerate(vo);
  } catch (const Error& e) {
    if (why) *why = e.what();
    return {};
  }
}

long validation_errors(Backend& be) {
  if (be.kind() != BackendKind::Vulkan) return 0;
  const VulkanPluginApi* api = plugin(nullptr);
  return api ? api->validation_errors(&be) : 0;
}

}  // namespace stinr
