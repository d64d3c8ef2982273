#include "recon/tv_gradient.hpp"

#include <cmath>
#include <vector>

#include "core/error.hpp"
#include "core/format.hpp"

namespace stinr {

TvGradient::TvGradient(Backend& be, Shape shape, float time_weight) : be_(be), s_(shape), mu_t_(time_weight) {
  if (!(time_weight >= 0) || !std::isfinite(time_weight)) bad_input("TV gradient: the temporal weight must be finite and >= 0");
  const std::vector<float> zeros(3 * s_.count(), 0.f);
  zeros_ = be_.alloc(zeros.size());
  be_.upload(*zeros_, zeros.data());
}

std::string TvGradient::name() const { return "tv_gradient (mu_t " + num(mu_t_) + ")"; }

void TvGradient::apply_impl(const View& x, const View& y) {
  const FgpStDualParams d{uint32_t(s_.frames), uint32_t(s_.channels), uint32_t(s_.height), uint32_t(s_.width), kFgpNoProjection,
                          1.f, 1.f, mu_t_};
  be_.fgp_st_dual(d, *zeros_, x, y);
}

void TvGradient::adjoint_impl(const View& y, const View& x) {
  const FgpStPrimalParams p{uint32_t(s_.frames), uint32_t(s_.channels), uint32_t(s_.height), uint32_t(s_.width), 0, -1.f, mu_t_};
  be_.fgp_st_primal(p, View(*zeros_, 0, s_.count()), y, x);
}

}  // namespace stinr
