// Batched in-place 2-D R2C/C2R FFT on VkFFT, recorded into the backend's current batch.
// VkFFT is built from the Debian header patched at configure time (cmake/PatchVkFFT.cmake).
#include <vkFFT.h>

#include "core/error.hpp"
#include "host/vk_backend.hpp"
#include "host/vk_check.hpp"
#include "core/fft_size.hpp"

namespace stinr::vk {
namespace {

class VkFftPlan final : public FftPlan {
 public:
  VkFftPlan(VulkanBackend& be, const FftShape& s) : be_(be), s_(s) {
    for (int n : {s.nx, s.ny})
      // VkFFT silently returns zeros on lavapipe for sizes with a prime factor above 13.
      if (largest_prime_factor(n) > 13)
        bad_input("FFT size " + std::to_string(n) + " has a prime factor above 13, which VkFFT cannot do "
                  "reliably; pad to a size from fft_size()");
    if (s.nx < 2 || s.nx % 2 || s.ny < 1 || s.batches < 1)
      bad_input("VkFFT plan: nx must be even and >= 2, ny and batches >= 1");
    // VkFFT needs a buffer at initialisation; one of the right size is bound now, the real one
    // is passed at launch, and the plan frees this one once initialised.
    init_buffer_ = be.alloc(s.floats());
    Context& c = be.context();
    device_ = c.device;
    physical_ = c.physical;
    queue_ = c.queue;
    pool_ = be.command_pool();
    fence_ = be.fence();
    buffer_ = static_cast<VulkanBuffer*>(init_buffer_.get())->buffer;
    buffer_bytes_ = s.floats() * 4;
    // Two apps: the forward one skips the zero padding outside the data window (VkFFT's
    // performZeropadding), the inverse one does not: with zero padding VkFFT's inverse was
    // wrong for some sizes on lavapipe (5e-4 relative at 150x200 with a 75x100 window, worse
    // for 2 batches), while every forward case matched the CPU FFT.
    try {
      init_app(fwd_, true);
      init_app(inv_, false);
    } catch (...) {  // the destructor does not run for a constructor that throws
      if (fwd_.initialised) deleteVkFFT(&fwd_.app);
      throw;
    }
    // Needed only to initialise: every first launch rebinds to the caller's buffer (run()),
    // so keeping it would double the plan's memory.
    init_buffer_.reset();
  }
  ~VkFftPlan() override {
    if (be_.context().lost.load()) return;  // its work may still run: destroy nothing
    try {
      be_.sync();
    } catch (...) {
    }
    for (App* a : {&fwd_, &inv_})
      if (a->initialised) deleteVkFFT(&a->app);
  }
  const FftShape& shape() const override { return s_; }
  void forward(const View& d) override { run(fwd_, d, -1, "fft2_r2c"); }
  void inverse(const View& d) override { run(inv_, d, 1, "fft2_c2r"); }

 private:
  struct App {
    VkFFTApplication app{};
    bool initialised = false;
    VkBuffer slots[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};
    int slot = 0;
    VkBuffer last = VK_NULL_HANDLE;
  };

  void init_app(App& a, bool forward) {
    VkFFTConfiguration cfg{};
    cfg.FFTdim = 2;
    cfg.size[0] = uint64_t(s_.nx);
    cfg.size[1] = uint64_t(s_.ny);
    cfg.numberBatches = uint64_t(s_.batches);
    cfg.performR2C = 1;
    if (forward) {
      cfg.makeForwardPlanOnly = 1;
      const int win[2] = {s_.window_w(), s_.window_h()}, full[2] = {s_.nx, s_.ny};
      for (int ax = 0; ax < 2; ++ax)
        if (win[ax] < full[ax]) {
          cfg.performZeropadding[ax] = 1;
          cfg.fft_zeropad_left[ax] = uint64_t(win[ax]);
          cfg.fft_zeropad_right[ax] = uint64_t(full[ax]);
        }
    } else {
      cfg.makeInversePlanOnly = 1;
    }
    cfg.device = &device_;
    cfg.physicalDevice = &physical_;
    cfg.queue = &queue_;
    cfg.commandPool = &pool_;
    cfg.fence = &fence_;
    cfg.buffer = &buffer_;
    cfg.bufferSize = &buffer_bytes_;
    be_.sync();  // VkFFT submits its own work on our queue and fence during initialisation
    const VkFFTResult r = initializeVkFFT(&a.app, cfg);
    if (r != VKFFT_SUCCESS)
      throw Error(ErrorKind::DeviceFailure, "initializeVkFFT failed with VkFFTResult " + std::to_string(int(r)) +
                                                " for " + std::to_string(s_.nx) + "x" + std::to_string(s_.ny) + "x" +
                                                std::to_string(s_.batches));
    a.initialised = true;
  }

  void run(App& a, const View& d, int direction, const char* name) {
    if (d.count < s_.floats()) bad_input(std::string(name) + ": view smaller than the FFT plan");
    // VkFFT 1.2.26 ignored launch-time buffer offsets on lavapipe (output = input), so plans
    // take views that start their buffer (backend.hpp, FftPlan).
    if (d.offset != 0) bad_input(std::string(name) + ": FFT views must start at offset 0 of their buffer");
    auto* vb = as_vulkan(d);
    // VkFFT rebinds its descriptor sets only when the VkBuffer* it is given differs from the
    // last one (it compares pointers, not handles), so a new buffer goes in the other slot.
    // Sets already recorded in this batch must not change under it: a new buffer first
    // submits the batch.
    if (vb->buffer != a.last) {
      be_.sync();
      a.slot ^= 1;
      a.slots[a.slot] = vb->buffer;
      a.last = vb->buffer;
    }
    be_.record_external(name, [&](VkCommandBuffer cmd) {
      be_.recorded(*vb);
      VkFFTLaunchParams lp{};
      lp.commandBuffer = &cmd;
      lp.buffer = &a.slots[a.slot];
      const VkFFTResult r = VkFFTAppend(&a.app, direction, &lp);
      if (r != VKFFT_SUCCESS)
        throw Error(ErrorKind::DeviceFailure, std::string("VkFFTAppend (") + name + ") failed with VkFFTResult " +
                                                  std::to_string(int(r)));
    });
  }

  VulkanBackend& be_;
  FftShape s_;
  BufferPtr init_buffer_;
  App fwd_, inv_;
  VkDevice device_;
  VkPhysicalDevice physical_;
  VkQueue queue_;
  VkCommandPool pool_;
  VkFence fence_;
  VkBuffer buffer_ = VK_NULL_HANDLE;
  uint64_t buffer_bytes_ = 0;
};

}  // namespace

std::unique_ptr<FftPlan> VulkanBackend::make_fft(const FftShape& s) { return std::make_unique<VkFftPlan>(*this, s); }

}  // namespace stinr::vk
